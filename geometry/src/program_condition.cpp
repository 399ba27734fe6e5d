#include "program_condition.h"

#include <cmath>

#include "pgcd/frontend/program_names.h"

namespace pgcd::geometry {

using frontend::BinaryOp;
using frontend::Expr;
using frontend::ExprKind;

namespace {

struct Unsupported {};

class ConditionBuilder {
 public:
  explicit ConditionBuilder(SymbolicModel& model) : model_(model), ctx_(model.context()) {}

  solver::TermId term(const Expr& e) {
    switch (e.kind) {
      case ExprKind::Number: return ctx_.constant(e.number);
      case ExprKind::Ident: return physical(e.text);
      case ExprKind::Unary:
        if (e.unary_op == frontend::UnaryOp::Neg) return ctx_.neg(term(*e.args[0]));
        throw Unsupported{};
      case ExprKind::Binary: {
        const solver::TermId a = term(*e.args[0]);
        switch (e.binary_op) {
          case BinaryOp::Add: return ctx_.add(a, term(*e.args[1]));
          case BinaryOp::Sub: return ctx_.sub(a, term(*e.args[1]));
          case BinaryOp::Mul: return ctx_.mul(a, term(*e.args[1]));
          case BinaryOp::Div: return ctx_.div(a, term(*e.args[1]));
          case BinaryOp::Pow: {
            const Expr& n = *e.args[1];
            if (n.kind == ExprKind::Number && n.number == std::floor(n.number) && std::fabs(n.number) <= 64) {
              return ctx_.pow(a, static_cast<int>(n.number));
            }
            throw Unsupported{};
          }
          default: throw Unsupported{};
        }
      }
      case ExprKind::Call: {
        const std::string& f = e.text;
        auto arg = [&](std::size_t i) {
          if (i >= e.args.size()) throw Unsupported{};
          return term(*e.args[i]);
        };
        if (f == "sqrt" && e.args.size() == 1) return ctx_.sqrt(arg(0));
        if (f == "sin" && e.args.size() == 1) return ctx_.sin(arg(0));
        if (f == "cos" && e.args.size() == 1) return ctx_.cos(arg(0));
        if (f == "tan" && e.args.size() == 1) return ctx_.tan(arg(0));
        if (f == "abs" && e.args.size() == 1) return ctx_.abs(arg(0));
        if (f == "atan2" && e.args.size() == 2) return ctx_.atan2(arg(0), arg(1));
        throw Unsupported{};
      }
      default: throw Unsupported{};
    }
  }

  solver::FormulaId formula(const Expr& e) {
    if (e.kind == ExprKind::Bool) return e.boolean ? ctx_.truth() : ctx_.falsity();
    if (e.kind == ExprKind::Unary && e.unary_op == frontend::UnaryOp::Not) return ctx_.negate(formula(*e.args[0]));
    if (e.kind != ExprKind::Binary) {
      // A number used as a condition is true when nonzero (SEMANTICS §3).
      return ctx_.ne(term(e), ctx_.constant(0.0));
    }
    switch (e.binary_op) {
      case BinaryOp::And: return ctx_.conj(formula(*e.args[0]), formula(*e.args[1]));
      case BinaryOp::Or: return ctx_.disj(formula(*e.args[0]), formula(*e.args[1]));
      case BinaryOp::Lt: return ctx_.lt(term(*e.args[0]), term(*e.args[1]));
      case BinaryOp::Le: return ctx_.le(term(*e.args[0]), term(*e.args[1]));
      case BinaryOp::Gt: return ctx_.gt(term(*e.args[0]), term(*e.args[1]));
      case BinaryOp::Ge: return ctx_.ge(term(*e.args[0]), term(*e.args[1]));
      case BinaryOp::Eq: return ctx_.eq(term(*e.args[0]), term(*e.args[1]));
      case BinaryOp::Ne: return ctx_.ne(term(*e.args[0]), term(*e.args[1]));
      default: return ctx_.ne(term(e), ctx_.constant(0.0));
    }
  }

 private:
  // `P_v`: process P's state variable v (an input has no term here: the condition is then not used).
  solver::TermId physical(const std::string& name) {
    const auto p = frontend::physical_name(model_.info(), name);
    if (!p || p->input) throw Unsupported{};
    return model_.variable(p->process, p->var);
  }

  SymbolicModel& model_;
  solver::Context& ctx_;
};

}  // namespace

std::optional<solver::FormulaId> program_condition(SymbolicModel& model, const Expr& cond, bool value) {
  try {
    ConditionBuilder b(model);
    const solver::FormulaId f = b.formula(cond);
    return value ? f : model.context().negate(f);
  } catch (const Unsupported&) {
    return std::nullopt;
  }
}

}  // namespace pgcd::geometry
