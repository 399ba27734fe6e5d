# Tests of the runtime library (pgcd-run): concrete shapes, motion behaviours, the simulator and its monitor.
file(GLOB PGCD_RUNTIME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(runtime_tests ${PGCD_RUNTIME_TESTS})
target_compile_definitions(runtime_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
target_link_libraries(runtime_tests PRIVATE pgcd_runtime pgcd_frontend pgcd_cli pgcd_run_cli nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(runtime_tests DISCOVERY_TIMEOUT 60)
