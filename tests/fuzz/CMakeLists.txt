# The parser fuzzer needs clang's libFuzzer (installed by scripts/install-deps.sh); the script builds it
# straight from the frontend sources. Required, so that the fuzz test can never silently disappear.
find_program(PGCD_CLANGXX clang++ REQUIRED)
add_test(NAME parser_fuzz_60s
  COMMAND ${CMAKE_COMMAND} -E env CLANGXX=${PGCD_CLANGXX}
          ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh parser-fuzz ${CMAKE_CURRENT_SOURCE_DIR}/parser_fuzzer.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/pgcd.dict 8192 60 ${CMAKE_CURRENT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus "*")
set_tests_properties(parser_fuzz_60s PROPERTIES LABELS fuzz TIMEOUT 300)
