// The canonical printer of model files: one declaration per line (blocks indented by two spaces),
// expressions through print_expr and inline programs through print_stmt, so that parse_model_file
// reads the output back to the same declarations (the printer is a fixed point on its own output).
#pragma once

#include <string>

#include "pgcd/frontend/model_ast.h"

namespace pgcd::frontend {

std::string print_model_file(const ModelFile& file);

}  // namespace pgcd::frontend
