// Loading a whole model: the main file, its imports (transitively, relative to the importing file,
// each file once) and the programs its processes run (relative to the main file).
#pragma once

#include <optional>
#include <string>

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_ast.h"

namespace pgcd::frontend {

// Reads and parses `path` and everything it imports. Errors (unreadable files, syntax errors, import
// cycles, system declarations in an imported file, unreadable or invalid programs) go to `diags`;
// the result is nullopt when there was any. Semantic checks are model_check.h's job.
std::optional<Model> load_model(const std::string& path, Diagnostics& diags);

// The same for a main file already in memory (tests, tools); imports and program paths are resolved
// relative to the directory of `main->path`.
std::optional<Model> load_model_source(SourceFilePtr main, Diagnostics& diags);

}  // namespace pgcd::frontend
