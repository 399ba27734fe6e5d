// The model-file parser (docs/model-language.md). It reuses the program lexer and the program
// expression grammar; inline programs are parsed by the program parser. Recovery resynchronises at
// the next member or declaration, so several errors are reported per file; nesting is bounded as in
// programs (kMaxNesting). Never throws.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_ast.h"

namespace pgcd::frontend {

// Parses one model file (imports are recorded, not followed). Returns nullopt, with at least one
// error in `diags`, when the file has a syntax error (in an inline program too).
std::optional<ModelFile> parse_model_file(SourceFilePtr file, Diagnostics& diags);

// Convenience for tests and tools: parses `text` as if read from `path`.
std::optional<ModelFile> parse_model_text(std::string_view text, std::string path, Diagnostics& diags);

}  // namespace pgcd::frontend
