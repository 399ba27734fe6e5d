# The differential oracle: check_communication against SPIN on emit_promela's encoding, on random
# program sets and on the paper's programs. Needs `spin` and a C compiler on PATH (CI installs SPIN).
add_library(pgcd_differential STATIC
  differential_case.cpp
  program_generator.cpp
  spin_runner.cpp
)
target_include_directories(pgcd_differential PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgcd_differential PUBLIC pgcd_checker pgcd_frontend Threads::Threads)

add_executable(differential_tests spin_differential_test.cpp)
target_compile_definitions(differential_tests PRIVATE PGCD_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
target_link_libraries(differential_tests PRIVATE pgcd_differential pgcd_checker pgcd_frontend GTest::gtest_main)
gtest_discover_tests(differential_tests PROPERTIES LABELS spin TIMEOUT 600)
