# Tests of the communication checker (checker/) and of the pgcd-mc command line (cli/).
add_executable(checker_tests
  value_test.cpp
  payload_frames_test.cpp
  state_test.cpp
  state_tree_test.cpp
  data_analysis_test.cpp
  paper_models_test.cpp
  hand_made_test.cpp
  cli_test.cpp
  por_test.cpp
  local_chains_test.cpp
  scale_test.cpp
  original_syntax_test.cpp
  durations_test.cpp
  exact_time_test.cpp
  semantics_test.cpp
  # The random program sets of the differential oracle (its generator only, not its SPIN runner).
  ${PGCD_SOURCE_ROOT}/tests/differential/program_generator.cpp
)
# Unit tests of the explorer's parts reach the private headers on purpose: they are not public API.
target_include_directories(checker_tests PRIVATE ${PGCD_SOURCE_ROOT}/checker/src ${PGCD_SOURCE_ROOT}/tests/differential)
target_compile_definitions(checker_tests PRIVATE
  PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}"
  PGCD_MC_BINARY="$<TARGET_FILE:pgcd-mc>")
target_link_libraries(checker_tests PRIVATE pgcd_checker pgcd_cli nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(checker_tests pgcd-mc)
gtest_discover_tests(checker_tests)
