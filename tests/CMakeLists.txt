# GoogleTest suites, one folder per library, registered with ctest through gtest_discover_tests.
set(PGCD_SOURCE_ROOT "${PROJECT_SOURCE_DIR}")
foreach(suite frontend checker model differential fuzz solver geometry runtime)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt")
    add_subdirectory(${suite})
  endif()
endforeach()
add_subdirectory(oracle)

# The libraries' direction: no file includes a header of a library it must not use.
add_test(NAME include_direction COMMAND bash ${PROJECT_SOURCE_DIR}/tests/architecture/include_direction.sh ${PROJECT_SOURCE_DIR})
