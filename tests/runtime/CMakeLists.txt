# Tests of the runtime library (pgcd-run): concrete shapes, motion behaviours, the simulator and its monitor.
file(GLOB PGCD_RUNTIME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(runtime_tests ${PGCD_RUNTIME_TESTS})
target_compile_definitions(runtime_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(runtime_tests PRIVATE pgcd_runtime pgcd_frontend pgcd_cli pgcd_run_cli nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60)

# The ROS backend against a real master (label ros): pgcd-run as a user runs it, in its own OS processes.
if(PGCD_WITH_ROS)
  add_executable(ros_tests ros/ros_backend_test.cpp)
  target_compile_definitions(ros_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}" PGCD_RUN_BINARY="$<TARGET_FILE:pgcd-run>")
  target_include_directories(ros_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
  target_link_libraries(ros_tests PRIVATE pgcd_runtime nlohmann_json::nlohmann_json GTest::gtest)
  add_dependencies(ros_tests pgcd-run)
  gtest_discover_tests(ros_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros RUN_SERIAL TRUE TIMEOUT 300)
endif()
