# Tests of the model language (parser, checks, printer), of the models in models/ and of the frame
# evaluation in geometry/.
add_executable(model_tests
  model_files_test.cpp
  model_parser_test.cpp
  model_check_test.cpp
  model_values_test.cpp
  program_binding_test.cpp
  model_printer_test.cpp
  frames_test.cpp
  show_test.cpp
  model_cli_test.cpp
  repairs_test.cpp
  trajectory_test.cpp
)
target_compile_definitions(model_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
target_link_libraries(model_tests PRIVATE pgcd_frontend pgcd_geometry pgcd_cli GTest::gtest_main)
gtest_discover_tests(model_tests)

# The model fuzzer needs clang's libFuzzer (installed by scripts/install-deps.sh); the shared script of
# tests/fuzz builds it straight from the frontend sources, seeded with every model of models/.
find_program(PGCD_CLANGXX clang++ REQUIRED)
add_test(NAME model_fuzz_60s
  COMMAND ${CMAKE_COMMAND} -E env CLANGXX=${PGCD_CLANGXX}
          ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzzer.sh model-fuzz ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/model_fuzzer.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/model.dict 16384 60 ${CMAKE_CURRENT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/models "*.pgcdm")
set_tests_properties(model_fuzz_60s PROPERTIES LABELS fuzz TIMEOUT 300)
