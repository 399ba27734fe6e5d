// Tokens of the PGCD program syntax (private to the frontend).
#pragma once

#include <string>

#include "pgcd/frontend/source.h"

namespace pgcd::frontend {

enum class TokenKind {
  End,
  Ident,   // also keywords: the parser decides by context (see syntax.h)
  Number,
  String,
  LParen, RParen, LBrace, RBrace,
  Comma, Semi, Colon, Dot,
  Arrow,   // =>
  Assign,  // =
  Plus, Minus, Star, Slash, Percent, StarStar,
  Lt, Le, Gt, Ge, EqEq, Ne,
  AndAnd, OrOr, Bang,
};

struct Token {
  TokenKind kind = TokenKind::End;
  SourcePos begin;
  SourcePos end;
  std::string text;     // Ident: the name; Number: the spelling; String: the unescaped value
  double number = 0.0;  // Number
};

// How a token is named in "expected X, found Y" messages: "identifier 'x'", "';'", "end of file".
std::string describe(const Token& token);

// The spelling of a punctuation kind, e.g. "=>" (empty for End, Ident, Number, String).
const char* punctuation_spelling(TokenKind kind);

}  // namespace pgcd::frontend
