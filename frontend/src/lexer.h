// The lexer: source text -> tokens, reporting lexical errors as diagnostics.
#pragma once

#include <cstddef>
#include <vector>

#include "pgcd/frontend/diagnostics.h"
#include "token.h"

namespace pgcd::frontend {

// Lexes the whole file. The result always ends with an End token. Lexical errors (invalid
// characters, unterminated strings and comments, bad numbers) are reported to `diags` and the
// offending text is skipped or repaired, so the parser still sees a plausible token stream.
// Stops early, with an error, after `max_errors` errors.
std::vector<Token> lex(const SourceFilePtr& file, Diagnostics& diags, std::size_t max_errors);

}  // namespace pgcd::frontend
