// The canonical printer: one syntax (v2-style, `;`-terminated, braces on every receive case,
// motion calls with parentheses, no m_ prefixes) that parse_program reads back to an equal AST.
#pragma once

#include <string>

#include "pgcd/frontend/ast.h"

namespace pgcd::frontend {

std::string print_program(const Program& program);
std::string print_stmt(const Stmt& stmt, int indent = 0);  // with its label, ends with a newline
std::string print_expr(const Expr& expr);                   // fully precedence-correct, minimal parentheses

// A one-line summary of a statement for traces: `send(B, ok, 1)`, `receive(Idle)`, `x = x + 1`,
// `if (x > 0)`, `Fold()`. Never contains a newline.
std::string statement_summary(const Stmt& stmt);

// Shortest decimal text that reads back as exactly `value` (printer and JSON use it).
std::string format_number(double value);

}  // namespace pgcd::frontend
