# Text -> AST, with diagnostics. Knows nothing of the checker or the geometry.
add_library(pgcd_frontend
  src/source.cpp
  src/diagnostics.cpp
  src/ast.cpp
  src/lexer.cpp
  src/parser.cpp
  src/printer.cpp
  src/token_parser.cpp
  src/model_ast.cpp
  src/model_builtins.cpp
  src/model_parser.cpp
  src/model_loader.cpp
  src/model_printer.cpp
  src/model_check.cpp
  src/program_names.cpp
  src/model_constants.cpp
  src/motion_duration.cpp
  src/internal_error.cpp
  src/model_value_check.cpp
  src/program_binding_check.cpp
)
target_include_directories(pgcd_frontend PUBLIC include PRIVATE src)
