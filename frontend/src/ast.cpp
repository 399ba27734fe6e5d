#include "pgcd/frontend/ast.h"

#include <bit>
#include <cstdint>

namespace pgcd::frontend {
namespace {

template <typename Node>
bool equal_ptr(const std::unique_ptr<Node>& a, const std::unique_ptr<Node>& b) {
  if (!a || !b) return !a && !b;
  return ast_equal(*a, *b);
}

template <typename Node>
bool equal_list(const std::vector<std::unique_ptr<Node>>& a, const std::vector<std::unique_ptr<Node>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!equal_ptr(a[i], b[i])) return false;
  }
  return true;
}

bool equal_case(const ReceiveCase& a, const ReceiveCase& b) {
  return a.message == b.message && a.params == b.params && equal_ptr(a.body, b.body);
}

}  // namespace

// Every field is compared whatever the kind: the parser leaves the fields a kind does not use at
// their defaults, so this is both simple and strict.
bool ast_equal(const Expr& a, const Expr& b) {
  // Bitwise, so that 0 and -0 differ and a NaN equals itself: the printer must reproduce the exact double.
  return a.kind == b.kind && std::bit_cast<std::uint64_t>(a.number) == std::bit_cast<std::uint64_t>(b.number) &&
         a.boolean == b.boolean && a.text == b.text && a.unary_op == b.unary_op && a.binary_op == b.binary_op &&
         equal_list(a.args, b.args);
}

bool ast_equal(const Stmt& a, const Stmt& b) {
  if (a.kind != b.kind || a.label != b.label || a.name != b.name || a.message != b.message ||
      a.sender != b.sender || a.ids != b.ids || !equal_list(a.args, b.args) || a.cases.size() != b.cases.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    if (!equal_case(a.cases[i], b.cases[i])) return false;
  }
  return equal_ptr(a.target, b.target) && equal_ptr(a.value, b.value) && equal_ptr(a.cond, b.cond) &&
         equal_ptr(a.body, b.body) && equal_ptr(a.else_body, b.else_body) && equal_list(a.stmts, b.stmts);
}

bool ast_equal(const Program& a, const Program& b) { return equal_list(a.body, b.body); }

bool is_point_literal(const Expr& e) { return e.kind == ExprKind::Call && (e.text == "Pnt" || e.text == "Vec"); }

const char* spelling(UnaryOp op) {
  switch (op) {
    case UnaryOp::Neg: return "-";
    case UnaryOp::Not: return "!";
  }
  return "?";
}

const char* spelling(BinaryOp op) {
  switch (op) {
    case BinaryOp::Add: return "+";
    case BinaryOp::Sub: return "-";
    case BinaryOp::Mul: return "*";
    case BinaryOp::Div: return "/";
    case BinaryOp::Mod: return "%";
    case BinaryOp::Pow: return "**";
    case BinaryOp::Lt: return "<";
    case BinaryOp::Le: return "<=";
    case BinaryOp::Gt: return ">";
    case BinaryOp::Ge: return ">=";
    case BinaryOp::Eq: return "==";
    case BinaryOp::Ne: return "!=";
    case BinaryOp::And: return "&&";
    case BinaryOp::Or: return "||";
  }
  return "?";
}

}  // namespace pgcd::frontend
