#include "token_parser.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "pgcd/frontend/parser.h"

namespace pgcd::frontend {

TokenParser::TokenParser(SourceFilePtr file, std::vector<Token> tokens, Diagnostics& diags,
                         std::size_t errors_so_far)
    : file_(std::move(file)), tokens_(std::move(tokens)), diags_(diags), errors_(errors_so_far) {}

// ---------------------------------------------------------------- tokens

const Token& TokenParser::peek(std::size_t ahead) const {
  return tokens_[std::min(index_ + ahead, tokens_.size() - 1)];
}

const Token& TokenParser::advance() {
  const Token& token = tokens_[index_];
  if (index_ + 1 < tokens_.size()) ++index_;
  last_end_ = token.end;
  return token;
}

bool TokenParser::accept(TokenKind kind) {
  if (!at(kind)) return false;
  advance();
  return true;
}

bool TokenParser::accept_word(std::string_view word) {
  if (!at_word(word)) return false;
  advance();
  return true;
}

const Token& TokenParser::expect(TokenKind kind, std::string_view where) {
  if (!at(kind)) {
    std::string message = std::string("expected '") + punctuation_spelling(kind) + "'";
    if (!where.empty()) message += std::string(" ") + std::string(where);
    fail(message + ", found " + describe(peek()));
  }
  return advance();
}

const Token& TokenParser::expect_ident(std::string_view what) {
  if (!at(TokenKind::Ident)) fail("expected " + std::string(what) + ", found " + describe(peek()));
  return advance();
}

void TokenParser::expect_word(std::string_view word, std::string_view where) {
  if (!at_word(word)) {
    // Built with append: GCC 12 reports a false -Wrestrict for `"literal" + std::string(...)` here.
    std::string message = "expected '";
    message.append(word).append("'");
    if (!where.empty()) message.append(" ").append(where);
    fail(message + ", found " + describe(peek()));
  }
  advance();
}

// ---------------------------------------------------------------- errors

void TokenParser::error(SourcePos pos, std::string message) {
  diags_.error(file_, pos, std::move(message));
  if (++errors_ >= kMaxParseErrors) {
    diags_.error(file_, pos, "too many errors, stopping");
    throw ParseAbort{};
  }
}

void TokenParser::fail(std::string message) {
  error(peek().begin, std::move(message));
  throw SyntaxError{};
}

void TokenParser::abort_nesting(const char* what) {
  diags_.error(file_, peek().begin,
               std::string(what) + " nested too deeply (more than " + std::to_string(kMaxNesting) + " levels)");
  throw ParseAbort{};
}

TokenParser::NestingGuard::NestingGuard(TokenParser& parser, int& depth, const char* what) : depth_(depth) {
  if (++depth_ > kMaxNesting) {
    --depth_;
    parser.abort_nesting(what);
  }
}

// ---------------------------------------------------------------- expressions

ExprPtr TokenParser::make_expr(ExprKind kind, SourcePos begin) {
  auto expr = std::make_unique<Expr>();
  expr->kind = kind;
  expr->range.begin = begin;
  expr->range.end = last_end_;
  return expr;
}

TokenParser::Parsed TokenParser::checked(ExprPtr expr, int height) {
  if (height > kMaxNesting) abort_nesting("expression");
  return {std::move(expr), height};
}

TokenParser::Parsed TokenParser::make_binary(BinaryOp op, Parsed left, Parsed right) {
  ExprPtr expr = make_expr(ExprKind::Binary, left.expr->range.begin);
  expr->range.end = right.expr->range.end;
  expr->binary_op = op;
  const int height = 1 + std::max(left.height, right.height);
  expr->args.push_back(std::move(left.expr));
  expr->args.push_back(std::move(right.expr));
  return checked(std::move(expr), height);
}

TokenParser::Parsed TokenParser::make_field(Parsed object, const Token& field) {
  ExprPtr expr = make_expr(ExprKind::Field, object.expr->range.begin);
  expr->range.end = field.end;
  expr->text = field.text;
  const int height = object.height + 1;
  expr->args.push_back(std::move(object.expr));
  return checked(std::move(expr), height);
}

TokenParser::Parsed TokenParser::parse_expression() {
  NestingGuard guard(*this, expression_depth_, "expression");
  return parse_or();
}

TokenParser::Parsed TokenParser::parse_or() {
  Parsed left = parse_and();
  while (accept(TokenKind::OrOr)) left = make_binary(BinaryOp::Or, std::move(left), parse_and());
  return left;
}

TokenParser::Parsed TokenParser::parse_and() {
  Parsed left = parse_comparison();
  while (accept(TokenKind::AndAnd)) left = make_binary(BinaryOp::And, std::move(left), parse_comparison());
  return left;
}

namespace {
std::optional<BinaryOp> comparison_op(TokenKind kind) {
  switch (kind) {
    case TokenKind::Lt: return BinaryOp::Lt;
    case TokenKind::Le: return BinaryOp::Le;
    case TokenKind::Gt: return BinaryOp::Gt;
    case TokenKind::Ge: return BinaryOp::Ge;
    case TokenKind::EqEq: return BinaryOp::Eq;
    case TokenKind::Ne: return BinaryOp::Ne;
    default: return std::nullopt;
  }
}
}  // namespace

TokenParser::Parsed TokenParser::parse_comparison() {
  Parsed left = parse_additive();
  while (const auto op = comparison_op(peek().kind)) {
    advance();
    left = make_binary(*op, std::move(left), parse_additive());
  }
  return left;
}

TokenParser::Parsed TokenParser::parse_additive() {
  Parsed left = parse_multiplicative();
  while (at(TokenKind::Plus) || at(TokenKind::Minus)) {
    const BinaryOp op = advance().kind == TokenKind::Plus ? BinaryOp::Add : BinaryOp::Sub;
    left = make_binary(op, std::move(left), parse_multiplicative());
  }
  return left;
}

TokenParser::Parsed TokenParser::parse_multiplicative() {
  Parsed left = parse_unary();
  while (at(TokenKind::Star) || at(TokenKind::Slash) || at(TokenKind::Percent)) {
    const TokenKind kind = advance().kind;
    const BinaryOp op = kind == TokenKind::Star ? BinaryOp::Mul : kind == TokenKind::Slash ? BinaryOp::Div : BinaryOp::Mod;
    left = make_binary(op, std::move(left), parse_unary());
  }
  return left;
}

TokenParser::Parsed TokenParser::parse_unary() {
  if (at(TokenKind::Minus) || at(TokenKind::Bang)) {
    const Token& op = advance();
    const UnaryOp unary_op = op.kind == TokenKind::Minus ? UnaryOp::Neg : UnaryOp::Not;
    const SourcePos begin = op.begin;
    NestingGuard guard(*this, expression_depth_, "expression");
    Parsed operand = parse_unary();
    ExprPtr expr = make_expr(ExprKind::Unary, begin);
    expr->unary_op = unary_op;
    const int height = operand.height + 1;
    expr->args.push_back(std::move(operand.expr));
    return checked(std::move(expr), height);
  }
  return parse_power();
}

// ** binds tighter than a unary operator on its left (-2**2 == -(2**2)) and takes a unary operand on
// its right (2 ** -1); it is right-associative (2**3**2 == 2**9).
TokenParser::Parsed TokenParser::parse_power() {
  Parsed base = parse_postfix();
  if (!accept(TokenKind::StarStar)) return base;
  NestingGuard guard(*this, expression_depth_, "expression");
  return make_binary(BinaryOp::Pow, std::move(base), parse_unary());
}

TokenParser::Parsed TokenParser::parse_postfix() {
  Parsed expr = parse_primary();
  while (accept(TokenKind::Dot)) {
    const Token& field = expect_ident("a field name");
    expr = make_field(std::move(expr), field);
  }
  return expr;
}

TokenParser::Parsed TokenParser::parse_primary() {
  const Token& token = peek();
  const SourcePos begin = token.begin;
  switch (token.kind) {
    case TokenKind::Number: {
      advance();
      ExprPtr expr = make_expr(ExprKind::Number, begin);
      expr->number = token.number;
      return {std::move(expr), 1};
    }
    case TokenKind::String: {
      advance();
      ExprPtr expr = make_expr(ExprKind::String, begin);
      expr->text = token.text;
      return {std::move(expr), 1};
    }
    case TokenKind::LParen: {
      advance();
      Parsed inner = parse_expression();
      expect(TokenKind::RParen, "to close the parenthesis");
      return inner;
    }
    case TokenKind::LBrace: return parse_dict();
    case TokenKind::Ident: break;
    default: fail("expected expression, found " + describe(token));
  }
  advance();
  if (token.text == "true" || token.text == "false") {
    ExprPtr expr = make_expr(ExprKind::Bool, begin);
    expr->boolean = token.text == "true";
    return {std::move(expr), 1};
  }
  if (!accept(TokenKind::LParen)) {
    ExprPtr expr = make_expr(ExprKind::Ident, begin);
    expr->text = token.text;
    return {std::move(expr), 1};
  }
  ExprPtr call = make_expr(ExprKind::Call, begin);
  call->text = token.text;
  int height = 1;
  while (!at(TokenKind::RParen)) {  // a trailing comma is allowed, as in the original parsers: `Pnt(1, 2, 3,)`
    Parsed arg = parse_expression();
    height = std::max(height, arg.height + 1);
    call->args.push_back(std::move(arg.expr));
    if (!accept(TokenKind::Comma)) break;
  }
  expect(TokenKind::RParen, "after the arguments");
  call->range.end = last_end_;
  return checked(std::move(call), height);
}

// The pre-v0 dict literal {"x": 1, "y": 0.5} becomes Dict("x", 1, "y", 0.5); a bare identifier key
// means the same as its string.
TokenParser::Parsed TokenParser::parse_dict() {
  const SourcePos begin = advance().begin;
  ExprPtr dict = make_expr(ExprKind::Call, begin);
  dict->text = "Dict";
  int height = 1;
  while (!at(TokenKind::RBrace)) {
    if (!at(TokenKind::String) && !at(TokenKind::Ident)) fail("expected a dict key, found " + describe(peek()));
    const Token& key_token = advance();
    ExprPtr key = make_expr(ExprKind::String, key_token.begin);
    key->text = key_token.text;
    expect(TokenKind::Colon, "after the dict key");
    Parsed value = parse_expression();
    height = std::max(height, value.height + 1);
    dict->args.push_back(std::move(key));
    dict->args.push_back(std::move(value.expr));
    if (!accept(TokenKind::Comma)) break;
  }
  expect(TokenKind::RBrace, "at the end of the dict");
  dict->range.end = last_end_;
  return checked(std::move(dict), height);
}

}  // namespace pgcd::frontend
