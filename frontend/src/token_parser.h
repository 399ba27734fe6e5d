// The recursive-descent machinery shared by the program parser and the model parser (private to the
// frontend): a token cursor, error reporting with recovery, the nesting limit, and the expression
// grammar. Both languages use exactly this expression grammar, so a formula reads the same in a
// program and in a model.
//
// Expression precedence, lowest first (conventional C-like, and deliberately NOT v1's, see the fact
// sheet §6 item 11):
//   ||   &&   < <= > >= == != (one level, left-assoc)   + -   * / %   unary - !   ** (right-assoc)
//
// Errors: SyntaxError is thrown after the diagnostic is reported; a derived parser catches it at its
// resynchronisation points. ParseAbort ends the whole parse (nesting limit, too many errors). Neither
// may escape the derived parser's entry point.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/diagnostics.h"
#include "token.h"

namespace pgcd::frontend {

inline constexpr std::size_t kMaxParseErrors = 50;

class TokenParser {
 public:
  TokenParser(SourceFilePtr file, std::vector<Token> tokens, Diagnostics& diags, std::size_t errors_so_far);

 protected:
  struct SyntaxError {};
  struct ParseAbort {};

  // An expression with the height of its tree, so that long left-associative chains (which are built
  // in a loop, not by recursion) are bounded too: every later walk of the tree recurses.
  struct Parsed {
    ExprPtr expr;
    int height = 1;
  };

  // ------------------------------------------------------------ tokens
  const Token& peek(std::size_t ahead = 0) const;
  bool at(TokenKind kind) const { return peek().kind == kind; }
  bool at_word(std::string_view word) const { return at(TokenKind::Ident) && peek().text == word; }
  const Token& advance();
  bool accept(TokenKind kind);
  bool accept_word(std::string_view word);
  const Token& expect(TokenKind kind, std::string_view where);
  const Token& expect_ident(std::string_view what);
  void expect_word(std::string_view word, std::string_view where);

  // ------------------------------------------------------------ errors
  void error(SourcePos pos, std::string message);
  [[noreturn]] void fail(std::string message);
  [[noreturn]] void abort_nesting(const char* what);

  // Counts one level of recursion; past kMaxNesting the parse ends before the stack is at risk.
  class NestingGuard {
   public:
    NestingGuard(TokenParser& parser, int& depth, const char* what);
    ~NestingGuard() { --depth_; }
    NestingGuard(const NestingGuard&) = delete;
    NestingGuard& operator=(const NestingGuard&) = delete;

   private:
    int& depth_;
  };

  // ------------------------------------------------------------ expressions
  Parsed parse_expression();
  ExprPtr make_expr(ExprKind kind, SourcePos begin);
  Parsed make_field(Parsed object, const Token& field);

  SourceFilePtr file_;
  std::vector<Token> tokens_;
  Diagnostics& diags_;
  std::size_t errors_;
  std::size_t index_ = 0;
  SourcePos last_end_{1, 1};
  int expression_depth_ = 0;

 private:
  Parsed checked(ExprPtr expr, int height);
  Parsed make_binary(BinaryOp op, Parsed left, Parsed right);
  Parsed parse_or();
  Parsed parse_and();
  Parsed parse_comparison();
  Parsed parse_additive();
  Parsed parse_multiplicative();
  Parsed parse_unary();
  Parsed parse_power();
  Parsed parse_postfix();
  Parsed parse_primary();
  Parsed parse_dict();
};

}  // namespace pgcd::frontend
