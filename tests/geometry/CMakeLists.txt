# Tests of the symbolic model, the polytope enclosures and separation, the verification conditions and
# `pgcd-mc --collisions` (issues 6 and 7). Every *_test.cpp of this folder belongs to the suite.
file(GLOB PGCD_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(PGCD_GEOMETRY_TESTS)
  add_executable(geometry_tests ${PGCD_GEOMETRY_TESTS})
  target_compile_definitions(geometry_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
  target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/model)
  target_link_libraries(geometry_tests PRIVATE pgcd_frontend pgcd_geometry pgcd_cli GTest::gtest_main)
  gtest_discover_tests(geometry_tests DISCOVERY_TIMEOUT 60)
endif()
