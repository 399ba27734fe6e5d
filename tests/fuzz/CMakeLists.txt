# The parser fuzzer needs clang's libFuzzer; the script builds it straight from the frontend sources.
find_program(PGCD_CLANGXX clang++)
if(PGCD_CLANGXX)
  add_test(NAME parser_fuzz_60s
    COMMAND ${CMAKE_COMMAND} -E env CLANGXX=${PGCD_CLANGXX}
            ${CMAKE_CURRENT_SOURCE_DIR}/run_parser_fuzzer.sh 60 ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(parser_fuzz_60s PROPERTIES LABELS fuzz TIMEOUT 300)
endif()
