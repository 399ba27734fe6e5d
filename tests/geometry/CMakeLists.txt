# Tests of the symbolic model, the polytope enclosures and separation, the verification conditions and
# `pgcd-mc --collisions`.
#   geometry_tests   - every *_test.cpp here except the two below: fast, also run under the sanitizers;
#   collisions_tests - collisions_test.cpp and sampling_test.cpp: every experiment end to end and the
#                      sampling cross-check of every proved VC; ctest label `collisions` (minutes in
#                      Release: the sanitizer build runs only a small part of it, see scripts/test.sh).
set(PGCD_COLLISION_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/collisions_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sampling_test.cpp)
file(GLOB PGCD_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM PGCD_GEOMETRY_TESTS ${PGCD_COLLISION_TESTS})

function(pgcd_geometry_suite name)
  add_executable(${name} ${ARGN})
  target_compile_definitions(${name} PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/model)
  target_link_libraries(${name} PRIVATE pgcd_frontend pgcd_geometry pgcd_cli GTest::gtest_main)
endfunction()

pgcd_geometry_suite(geometry_tests ${PGCD_GEOMETRY_TESTS})
target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)  # cone_of_influence_test
target_link_libraries(geometry_tests PRIVATE nlohmann_json::nlohmann_json)  # error_location_test reads the JSON
gtest_discover_tests(geometry_tests DISCOVERY_TIMEOUT 60)

set(PGCD_PRESENT_COLLISION_TESTS)
foreach(f ${PGCD_COLLISION_TESTS})
  if(EXISTS ${f})
    list(APPEND PGCD_PRESENT_COLLISION_TESTS ${f})
  endif()
endforeach()
pgcd_geometry_suite(collisions_tests ${PGCD_PRESENT_COLLISION_TESTS})
target_link_libraries(collisions_tests PRIVATE nlohmann_json::nlohmann_json)
gtest_discover_tests(collisions_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS collisions TIMEOUT 1200)
