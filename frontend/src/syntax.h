// Facts about the concrete syntax shared by the parser and the printer (private to the frontend).
#pragma once

#include <string>
#include <string_view>

namespace pgcd::frontend::syntax {

// Words that start a statement. They are reserved only at the head of a statement (a motion or a
// variable cannot be called `if`), and are plain identifiers elsewhere (`case skip() =>` is fine).
// `checkpoint` (the failure-recovery dialect) is reserved only for motions: `checkpoint = 1;` is still
// an assignment, and a motion primitive named `checkpoint` is called `m_checkpoint(...)`.
inline bool is_statement_keyword(std::string_view word) {
  return word == "if" || word == "else" || word == "while" || word == "receive" || word == "send" ||
         word == "skip" || word == "exit" || word == "print" || word == "case" || word == "checkpoint";
}

// The kind prefixes of the v0 dialect and of Fetch (`m_Fold`, `id_cart`, `msg_OK`).
inline constexpr std::string_view kMotionPrefix = "m_";
inline constexpr std::string_view kProcessPrefix = "id_";
inline constexpr std::string_view kMessagePrefix = "msg_";

// Strips `prefix` as often as it occurs, as long as an identifier remains: `m_m_Fold` -> `Fold`,
// `m_` -> `m_`, `m_2x` -> `m_2x` (`2x` is no identifier). The result is a fixed point, so printing
// the stripped name and parsing it again gives the same name.
inline std::string strip_prefix(std::string_view name, std::string_view prefix) {
  auto starts_identifier = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  while (name.size() > prefix.size() && name.substr(0, prefix.size()) == prefix &&
         starts_identifier(name[prefix.size()])) {
    name.remove_prefix(prefix.size());
  }
  return std::string(name);
}

}  // namespace pgcd::frontend::syntax

#include "pgcd/frontend/ast.h"

namespace pgcd::frontend::syntax {

// Binding strength, weakest first; must agree with the parser's grammar (parser.cpp).
enum Precedence : int {
  kOr = 1,
  kAnd = 2,
  kComparison = 3,
  kAdditive = 4,
  kMultiplicative = 5,
  kUnary = 6,
  kPower = 7,
  kPostfix = 8,  // calls, field access, literals, names
};

inline int precedence(BinaryOp op) {
  switch (op) {
    case BinaryOp::Or: return kOr;
    case BinaryOp::And: return kAnd;
    case BinaryOp::Lt:
    case BinaryOp::Le:
    case BinaryOp::Gt:
    case BinaryOp::Ge:
    case BinaryOp::Eq:
    case BinaryOp::Ne: return kComparison;
    case BinaryOp::Add:
    case BinaryOp::Sub: return kAdditive;
    case BinaryOp::Mul:
    case BinaryOp::Div:
    case BinaryOp::Mod: return kMultiplicative;
    case BinaryOp::Pow: return kPower;
  }
  return kPostfix;
}

}  // namespace pgcd::frontend::syntax
