// The PGCD program parser: accepts the v0 ("rosl"), v1 (ICCPS) and v2 (HEAD) dialects of the fact
// sheet §8 unchanged. Recovery resynchronises at statement boundaries so several errors are reported
// per file. Nesting deeper than kMaxNesting is an error, never a stack overflow.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/diagnostics.h"

namespace pgcd::frontend {

// The deepest nesting accepted: of statements (blocks, if/while bodies, receive cases), of expression
// recursion (parentheses, call arguments, unary operators, **) and of expression trees (so a sum of
// more than kMaxNesting terms is rejected too: every later walk of the tree recurses).
inline constexpr int kMaxNesting = 200;

// Parses `file`. Returns the program when there was no error; otherwise nullopt, with at least one
// error in `diags`. Warnings may be added in both cases.
std::optional<Program> parse_program(SourceFilePtr file, Diagnostics& diags);

// Convenience for tests and tools: parses `text` as if read from `path`.
std::optional<Program> parse_program_text(std::string_view text, std::string path, Diagnostics& diags);

}  // namespace pgcd::frontend
