// SMT-LIB2 printer of formulas.
#include "pgcd/solver/smt2.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pgcd::solver {

std::string exact_decimal(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("exact_decimal of a non-finite double");
  if (v == 0) return "0.0";
  int e = 0;
  const double m = std::frexp(std::fabs(v), &e);  // |v| = m 2^e
  auto mant = static_cast<unsigned long long>(std::ldexp(m, 53));
  e -= 53;
  while (e < 0 && mant % 2 == 0) {
    mant /= 2;
    ++e;
  }
  // Little-endian decimal digits of mant * 2^e (e >= 0) or mant * 5^-e (then the point moves -e places).
  std::vector<int> digits;
  for (unsigned long long t = mant; t > 0; t /= 10) digits.push_back(static_cast<int>(t % 10));
  const int factor = e >= 0 ? 2 : 5;
  for (int i = 0; i < std::abs(e); ++i) {
    int carry = 0;
    for (int& d : digits) {
      const int x = d * factor + carry;
      d = x % 10;
      carry = x / 10;
    }
    while (carry > 0) {
      digits.push_back(carry % 10);
      carry /= 10;
    }
  }
  const std::size_t frac = e >= 0 ? 0 : static_cast<std::size_t>(-e);
  while (digits.size() <= frac) digits.push_back(0);
  std::string s = v < 0 ? "-" : "";
  for (std::size_t i = digits.size(); i-- > frac;) s += static_cast<char>('0' + digits[i]);
  s += '.';
  if (frac == 0) s += '0';
  for (std::size_t i = frac; i-- > 0;) s += static_cast<char>('0' + digits[i]);
  return s;
}

namespace {

// String concatenation by appending (g++ 12's -Wrestrict misfires on "literal" + std::string).
template <class... A>
std::string cat(const A&... parts) {
  std::string s;
  (s.append(parts), ...);
  return s;
}

std::string num(double v) {
  const std::string d = exact_decimal(std::fabs(v));
  return v < 0 ? cat("(- ", d, ")") : d;
}

void collect(const Context& ctx, FormulaId f, std::vector<char>& used) {
  const FormulaNode& n = ctx.formula(f);
  if (n.kind == FKind::Atom) {
    used[static_cast<std::size_t>(n.term)] = 1;
    return;
  }
  for (FormulaId c : n.children) collect(ctx, c, used);
}

std::string formula_text(const Context& ctx, FormulaId f) {
  const FormulaNode& n = ctx.formula(f);
  switch (n.kind) {
    case FKind::True: return "true";
    case FKind::False: return "false";
    case FKind::Atom: {
      const std::string t = cat("t", std::to_string(n.term));
      switch (n.rel) {
        case Rel::Lt: return cat("(< ", t, " 0.0)");
        case Rel::Le: return cat("(<= ", t, " 0.0)");
        case Rel::Eq: return cat("(= ", t, " 0.0)");
        case Rel::Ne: return cat("(not (= ", t, " 0.0))");
      }
      break;
    }
    case FKind::And:
    case FKind::Or: {
      std::string s = n.kind == FKind::And ? "(and" : "(or";
      for (FormulaId c : n.children) s = cat(s, " ", formula_text(ctx, c));
      return cat(s, ")");
    }
  }
  return "true";
}

}  // namespace

std::string to_smt2(const Context& ctx, FormulaId f, const Box& domain) {
  std::ostringstream out;
  out << "(set-logic QF_NRA)\n";
  const auto& vars = ctx.variables();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    out << "(declare-fun " << vars[i].name << " () Real)\n";
    const Interval& d = i < domain.size() ? domain[i] : vars[i].domain;
    if (std::isfinite(d.lo)) out << "(assert (<= " << num(d.lo) << " " << vars[i].name << "))\n";
    if (std::isfinite(d.hi)) out << "(assert (<= " << vars[i].name << " " << num(d.hi) << "))\n";
  }
  // The cone of the formula's atoms, children before parents.
  std::vector<char> used(ctx.term_count(), 0);
  collect(ctx, f, used);
  for (std::size_t i = ctx.term_count(); i-- > 0;) {
    if (!used[i]) continue;
    const TermNode& n = ctx.term(static_cast<TermId>(i));
    if (n.a >= 0) used[static_cast<std::size_t>(n.a)] = 1;
    if (n.b >= 0) used[static_cast<std::size_t>(n.b)] = 1;
  }
  auto ref = [](TermId t) { return cat("t", std::to_string(t)); };
  for (std::size_t i = 0; i < ctx.term_count(); ++i) {
    if (!used[i]) continue;
    const TermNode& n = ctx.term(static_cast<TermId>(i));
    std::string e;
    switch (n.op) {
      case Op::Const: e = num(n.value); break;
      case Op::Var: e = vars[static_cast<std::size_t>(n.n)].name; break;
      case Op::Neg: e = cat("(- ", ref(n.a), ")"); break;
      case Op::Add: e = cat("(+ ", ref(n.a), " ", ref(n.b), ")"); break;
      case Op::Sub: e = cat("(- ", ref(n.a), " ", ref(n.b), ")"); break;
      case Op::Mul: e = cat("(* ", ref(n.a), " ", ref(n.b), ")"); break;
      case Op::Div: e = cat("(/ ", ref(n.a), " ", ref(n.b), ")"); break;
      case Op::Pow: {
        const int k = std::abs(n.n);
        std::string p = "1.0";
        if (k == 1) p = ref(n.a);
        if (k > 1) {
          p = "(*";
          for (int j = 0; j < k; ++j) p = cat(p, " ", ref(n.a));
          p = cat(p, ")");
        }
        e = n.n < 0 ? cat("(/ 1.0 ", p, ")") : p;
        break;
      }
      case Op::Sqrt: e = cat("(sqrt ", ref(n.a), ")"); break;
      case Op::Sin: e = cat("(sin ", ref(n.a), ")"); break;
      case Op::Cos: e = cat("(cos ", ref(n.a), ")"); break;
      case Op::Tan: e = cat("(tan ", ref(n.a), ")"); break;
      case Op::Atan2: e = cat("(atan2 ", ref(n.a), " ", ref(n.b), ")"); break;
      case Op::Abs: e = cat("(abs ", ref(n.a), ")"); break;
      case Op::Min: e = cat("(min ", ref(n.a), " ", ref(n.b), ")"); break;
      case Op::Max: e = cat("(max ", ref(n.a), " ", ref(n.b), ")"); break;
    }
    out << "(define-fun " << ref(static_cast<TermId>(i)) << " () Real " << e << ")\n";
  }
  out << "(assert " << formula_text(ctx, f) << ")\n(check-sat)\n(exit)\n";
  return out.str();
}

}  // namespace pgcd::solver
