# Unit tests of the program frontend (lexer, parser, diagnostics, printer) and the corpus round trip.
add_executable(frontend_tests
  lexer_test.cpp
  parser_test.cpp
  paper_programs_test.cpp
  diagnostics_test.cpp
  printer_test.cpp
  original_syntax_test.cpp
)
# The lexer test reaches the private lexer header on purpose: tokens are not public API.
target_include_directories(frontend_tests PRIVATE ${PGCD_SOURCE_ROOT}/frontend/src)
target_compile_definitions(frontend_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
target_link_libraries(frontend_tests PRIVATE pgcd_frontend GTest::gtest_main)
gtest_discover_tests(frontend_tests)
