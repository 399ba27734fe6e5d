# Text -> AST, with diagnostics. Knows nothing of the checker or the geometry.
add_library(pgcd_frontend
  src/source.cpp
  src/diagnostics.cpp
  src/ast.cpp
  src/lexer.cpp
  src/parser.cpp
  src/printer.cpp
)
target_include_directories(pgcd_frontend PUBLIC include PRIVATE src)
