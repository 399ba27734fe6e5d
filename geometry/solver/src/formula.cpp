// Hash-consed term DAG, constant folding and NNF formula construction.
#include "pgcd/solver/formula.h"

#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pgcd::solver {

std::size_t Context::NodeHash::operator()(const TermNode& n) const {
  std::size_t h = std::hash<int>{}(static_cast<int>(n.op));
  auto mix = [&h](std::size_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  mix(std::hash<int>{}(n.a));
  mix(std::hash<int>{}(n.b));
  mix(std::hash<int>{}(n.n));
  mix(std::hash<double>{}(n.value));
  return h;
}

TermId Context::intern(const TermNode& n) {
  if (auto it = index_.find(n); it != index_.end()) return it->second;
  const auto id = static_cast<TermId>(terms_.size());
  terms_.push_back(n);
  index_.emplace(n, id);
  return id;
}

bool Context::is_const(TermId t, double& v) const {
  const TermNode& n = term(t);
  if (n.op != Op::Const) return false;
  v = n.value;
  return true;
}

TermId Context::var(const std::string& name, Interval domain) {
  if (domain.is_empty()) throw std::invalid_argument("empty domain for variable " + name);
  for (std::size_t i = 0; i < vars_.size(); ++i) {
    if (vars_[i].name == name) throw std::invalid_argument("variable declared twice: " + name);
  }
  TermNode n;
  n.op = Op::Var;
  n.n = static_cast<int>(vars_.size());
  vars_.push_back({name, domain});
  return intern(n);
}

TermId Context::constant(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("non-finite constant");
  TermNode n;
  n.op = Op::Const;
  n.value = v == 0 ? 0.0 : v;  // one zero
  return intern(n);
}

// Folds an operator on constants when its outward-rounded value is a single double (then it is exact),
// and a few identities that keep definedness (x + 0, x * 1, --x, x^1).
TermId Context::fold(TermNode n) {
  double ca = 0;
  double cb = 0;
  const bool ka = n.a >= 0 && is_const(n.a, ca);
  const bool kb = n.b >= 0 && is_const(n.b, cb);
  const bool binary = n.b >= 0;
  if (ka && (!binary || kb)) {
    const Interval r = apply(n, Interval::point(ca), Interval::point(cb));
    if (!r.is_empty() && r.is_point() && std::isfinite(r.lo)) return constant(r.lo);
  }
  switch (n.op) {
    case Op::Add:
      if (kb && cb == 0) return n.a;
      if (ka && ca == 0) return n.b;
      break;
    case Op::Sub:
      if (kb && cb == 0) return n.a;
      if (ka && ca == 0) return neg(n.b);
      break;
    case Op::Mul:
      if (kb && cb == 1) return n.a;
      if (ka && ca == 1) return n.b;
      break;
    case Op::Div:
      if (kb && cb == 1) return n.a;
      break;
    case Op::Neg:
      if (term(n.a).op == Op::Neg) return term(n.a).a;
      break;
    case Op::Pow:
      if (n.n == 1) return n.a;
      break;
    default:
      break;
  }
  // Commutative operators: canonical operand order for sharing.
  if ((n.op == Op::Add || n.op == Op::Mul || n.op == Op::Min || n.op == Op::Max) && n.a > n.b) {
    std::swap(n.a, n.b);
  }
  return intern(n);
}

namespace {
TermNode unary(Op op, TermId a) {
  TermNode n;
  n.op = op;
  n.a = a;
  return n;
}
TermNode binary(Op op, TermId a, TermId b) {
  TermNode n;
  n.op = op;
  n.a = a;
  n.b = b;
  return n;
}
}  // namespace

TermId Context::neg(TermId a) { return fold(unary(Op::Neg, a)); }
TermId Context::add(TermId a, TermId b) { return fold(binary(Op::Add, a, b)); }
TermId Context::sub(TermId a, TermId b) { return fold(binary(Op::Sub, a, b)); }
TermId Context::mul(TermId a, TermId b) { return fold(binary(Op::Mul, a, b)); }
TermId Context::div(TermId a, TermId b) { return fold(binary(Op::Div, a, b)); }
TermId Context::pow(TermId a, int n) {
  TermNode t = unary(Op::Pow, a);
  t.n = n;
  return fold(t);
}
TermId Context::sqrt(TermId a) { return fold(unary(Op::Sqrt, a)); }
TermId Context::sin(TermId a) { return fold(unary(Op::Sin, a)); }
TermId Context::cos(TermId a) { return fold(unary(Op::Cos, a)); }
TermId Context::tan(TermId a) { return fold(unary(Op::Tan, a)); }
TermId Context::atan2(TermId y, TermId x) { return fold(binary(Op::Atan2, y, x)); }
TermId Context::abs(TermId a) { return fold(unary(Op::Abs, a)); }
TermId Context::min(TermId a, TermId b) { return fold(binary(Op::Min, a, b)); }
TermId Context::max(TermId a, TermId b) { return fold(binary(Op::Max, a, b)); }

FormulaId Context::push(FormulaNode n) {
  formulas_.push_back(std::move(n));
  return static_cast<FormulaId>(formulas_.size() - 1);
}

FormulaId Context::truth() {
  if (true_ < 0) {
    FormulaNode n;
    n.kind = FKind::True;
    true_ = push(n);
  }
  return true_;
}
FormulaId Context::falsity() {
  if (false_ < 0) {
    FormulaNode n;
    n.kind = FKind::False;
    false_ = push(n);
  }
  return false_;
}

FormulaId Context::make_atom(TermId t, Rel rel) {
  double c = 0;
  if (is_const(t, c)) {  // an exact double: decide now
    bool v = false;
    switch (rel) {
      case Rel::Lt: v = c < 0; break;
      case Rel::Le: v = c <= 0; break;
      case Rel::Eq: v = c == 0; break;
      case Rel::Ne: v = c != 0; break;
    }
    return v ? truth() : falsity();
  }
  FormulaNode n;
  n.kind = FKind::Atom;
  n.term = t;
  n.rel = rel;
  return push(n);
}

FormulaId Context::lt(TermId a, TermId b) { return make_atom(sub(a, b), Rel::Lt); }
FormulaId Context::le(TermId a, TermId b) { return make_atom(sub(a, b), Rel::Le); }
FormulaId Context::eq(TermId a, TermId b) { return make_atom(sub(a, b), Rel::Eq); }
FormulaId Context::ne(TermId a, TermId b) { return make_atom(sub(a, b), Rel::Ne); }

FormulaId Context::conj(std::vector<FormulaId> fs) {
  FormulaNode n;
  n.kind = FKind::And;
  for (FormulaId f : fs) {
    const FormulaNode& c = formula(f);
    if (c.kind == FKind::True) continue;
    if (c.kind == FKind::False) return falsity();
    if (c.kind == FKind::And) {
      n.children.insert(n.children.end(), c.children.begin(), c.children.end());
    } else {
      n.children.push_back(f);
    }
  }
  if (n.children.empty()) return truth();
  if (n.children.size() == 1) return n.children.front();
  return push(std::move(n));
}

FormulaId Context::disj(std::vector<FormulaId> fs) {
  FormulaNode n;
  n.kind = FKind::Or;
  for (FormulaId f : fs) {
    const FormulaNode& c = formula(f);
    if (c.kind == FKind::False) continue;
    if (c.kind == FKind::True) return truth();
    if (c.kind == FKind::Or) {
      n.children.insert(n.children.end(), c.children.begin(), c.children.end());
    } else {
      n.children.push_back(f);
    }
  }
  if (n.children.empty()) return falsity();
  if (n.children.size() == 1) return n.children.front();
  return push(std::move(n));
}

FormulaId Context::negate(FormulaId f) {
  const FormulaNode n = formula(f);  // copy: push() may reallocate
  switch (n.kind) {
    case FKind::True: return falsity();
    case FKind::False: return truth();
    case FKind::Atom:
      switch (n.rel) {
        case Rel::Lt: return make_atom(neg(n.term), Rel::Le);  // t >= 0
        case Rel::Le: return make_atom(neg(n.term), Rel::Lt);  // t > 0
        case Rel::Eq: return make_atom(n.term, Rel::Ne);
        case Rel::Ne: return make_atom(n.term, Rel::Eq);
      }
      break;
    case FKind::And:
    case FKind::Or: {
      std::vector<FormulaId> cs;
      for (FormulaId c : n.children) cs.push_back(negate(c));
      return n.kind == FKind::And ? disj(std::move(cs)) : conj(std::move(cs));
    }
  }
  return f;
}

FormulaId Context::relax_equalities(FormulaId f, double eps) {
  const FormulaNode n = formula(f);
  switch (n.kind) {
    case FKind::True:
    case FKind::False: return f;
    case FKind::Atom:
      if (n.rel == Rel::Eq) return make_atom(sub(abs(n.term), constant(eps)), Rel::Le);
      if (n.rel == Rel::Ne) return make_atom(sub(constant(eps), abs(n.term)), Rel::Lt);
      return f;
    case FKind::And:
    case FKind::Or: {
      std::vector<FormulaId> cs;
      for (FormulaId c : n.children) cs.push_back(relax_equalities(c, eps));
      return n.kind == FKind::And ? conj(std::move(cs)) : disj(std::move(cs));
    }
  }
  return f;
}

FormulaId Context::vc(FormulaId hyp, FormulaId goal, double eps) {
  const FormulaId negated = negate(relax_equalities(goal, eps));
  return conj(hyp, simplify_under(negated, hyp));
}

namespace {
// `f` with every atom `a` replaced by `fn(a, node)`, the And/Or structure kept (the atom-wise rewrites:
// loosening, unit propagation, the lax reading).
template <class Fn>
FormulaId map_atoms(Context& ctx, FormulaId f, Fn&& fn) {
  const FormulaNode n = ctx.formula(f);  // copy: building may reallocate
  switch (n.kind) {
    case FKind::True:
    case FKind::False: return f;
    case FKind::Atom: return fn(f, n);
    case FKind::And:
    case FKind::Or: {
      std::vector<FormulaId> cs;
      for (const FormulaId c : n.children) cs.push_back(map_atoms(ctx, c, fn));
      return n.kind == FKind::And ? ctx.conj(std::move(cs)) : ctx.disj(std::move(cs));
    }
  }
  return f;
}
}  // namespace

FormulaId Context::loosen(FormulaId f, double eps) {
  return map_atoms(*this, f, [&](FormulaId atom, const FormulaNode& n) {
    switch (n.rel) {
      case Rel::Le: return make_atom(sub(n.term, constant(eps)), Rel::Le);
      case Rel::Lt: return make_atom(sub(n.term, constant(eps)), Rel::Lt);
      case Rel::Eq: return make_atom(sub(abs(n.term), constant(eps)), Rel::Le);
      case Rel::Ne: return atom;
    }
    return atom;
  });
}

FormulaId Context::simplify_under(FormulaId f, FormulaId facts) {
  // The literals `facts` asserts at its top level, by (term, relation): terms are interned, so the same
  // atom built twice has the same key, and its complement is what negate() builds.
  std::set<std::pair<TermId, Rel>> known, refuted;
  auto note = [&](FormulaId lit) {
    const FormulaNode n = formula(lit);
    if (n.kind != FKind::Atom) return;
    known.emplace(n.term, n.rel);
    const FormulaNode c = formula(negate(lit));
    if (c.kind == FKind::Atom) refuted.emplace(c.term, c.rel);
  };
  const FormulaNode top = formula(facts);
  if (top.kind == FKind::And) {
    for (const FormulaId c : top.children) note(c);
  } else {
    note(facts);
  }
  if (known.empty()) return f;
  return map_atoms(*this, f, [&](FormulaId atom, const FormulaNode& n) {
    if (known.count({n.term, n.rel})) return truth();
    if (refuted.count({n.term, n.rel})) return falsity();
    return atom;
  });
}

namespace {
// The partial operations' conditions over a DAG of terms, memoised: frames share their subterms heavily.
class DefinednessBuilder {
 public:
  DefinednessBuilder(Context& ctx, std::unordered_map<TermId, FormulaId>& memo) : ctx_(ctx), memo_(memo) {}
  FormulaId term(TermId x) {
    if (const auto it = memo_.find(x); it != memo_.end()) return it->second;
    const TermNode n = ctx_.term(x);
    std::vector<FormulaId> fs;
    if (n.op != Op::Const && n.op != Op::Var) {
      if (n.a >= 0) fs.push_back(term(n.a));
      if (n.b >= 0) fs.push_back(term(n.b));
    }
    switch (n.op) {
      case Op::Sqrt: fs.push_back(ctx_.ge(n.a, ctx_.constant(0))); break;
      case Op::Div: fs.push_back(ctx_.ne(n.b, ctx_.constant(0))); break;
      case Op::Pow:
        if (n.n < 0) fs.push_back(ctx_.ne(n.a, ctx_.constant(0)));
        break;
      case Op::Atan2: fs.push_back(ctx_.disj(ctx_.ne(n.a, ctx_.constant(0)), ctx_.ne(n.b, ctx_.constant(0)))); break;
      case Op::Tan: fs.push_back(ctx_.ne(ctx_.cos(n.a), ctx_.constant(0))); break;
      default: break;
    }
    const FormulaId d = ctx_.conj(std::move(fs));
    memo_.emplace(x, d);
    return d;
  }
  FormulaId formula(FormulaId f) {
    const FormulaNode n = ctx_.formula(f);
    switch (n.kind) {
      case FKind::True:
      case FKind::False: return ctx_.truth();
      case FKind::Atom: return term(n.term);
      case FKind::And:
      case FKind::Or: {
        std::vector<FormulaId> cs;
        for (const FormulaId c : n.children) cs.push_back(formula(c));
        return ctx_.conj(std::move(cs));
      }
    }
    return ctx_.truth();
  }

 private:
  Context& ctx_;
  std::unordered_map<TermId, FormulaId>& memo_;
};
}  // namespace

FormulaId Context::defined_term(TermId t) { return DefinednessBuilder(*this, definedness_).term(t); }
FormulaId Context::defined(FormulaId f) { return DefinednessBuilder(*this, definedness_).formula(f); }

FormulaId Context::lax(FormulaId f) {
  DefinednessBuilder defs(*this, definedness_);
  return map_atoms(*this, f, [&](FormulaId atom, const FormulaNode& n) {
    const FormulaId d = defs.term(n.term);
    return formula(d).kind == FKind::True ? atom : disj(atom, negate(d));  // defined and true, or undefined
  });
}

std::vector<Interval> Context::domain() const {
  std::vector<Interval> d;
  d.reserve(vars_.size());
  for (const Variable& v : vars_) d.push_back(v.domain);
  return d;
}

Interval apply(const TermNode& n, const Interval& a, const Interval& b) {
  switch (n.op) {
    case Op::Const: return Interval::point(n.value);
    case Op::Var: return a;
    case Op::Neg: return -a;
    case Op::Add: return a + b;
    case Op::Sub: return a - b;
    case Op::Mul: return a * b;
    case Op::Div: return a / b;
    case Op::Pow: return pow(a, n.n);
    case Op::Sqrt: return sqrt(a);
    case Op::Sin: return sin(a);
    case Op::Cos: return cos(a);
    case Op::Tan: return tan(a);
    case Op::Atan2: return atan2(a, b);
    case Op::Abs: return abs(a);
    case Op::Min: return min(a, b);
    case Op::Max: return max(a, b);
  }
  return Interval::entire();
}

void Context::evaluate(const std::vector<Interval>& box, std::vector<Interval>& values) const {
  values.resize(terms_.size());
  const Interval none = Interval::empty();
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const TermNode& n = terms_[i];
    if (n.op == Op::Var) {
      values[i] = box[static_cast<std::size_t>(n.n)];
      continue;
    }
    const Interval& a = n.a >= 0 ? values[static_cast<std::size_t>(n.a)] : none;
    const Interval& b = n.b >= 0 ? values[static_cast<std::size_t>(n.b)] : none;
    values[i] = apply(n, a, b);
  }
}

namespace {
const char* op_name(Op op) {
  switch (op) {
    case Op::Neg: return "-";
    case Op::Add: return "+";
    case Op::Sub: return "-";
    case Op::Mul: return "*";
    case Op::Div: return "/";
    case Op::Sqrt: return "sqrt";
    case Op::Sin: return "sin";
    case Op::Cos: return "cos";
    case Op::Tan: return "tan";
    case Op::Atan2: return "atan2";
    case Op::Abs: return "abs";
    case Op::Min: return "min";
    case Op::Max: return "max";
    default: return "?";
  }
}
}  // namespace

std::string Context::show(TermId t) const {
  const TermNode& n = term(t);
  std::ostringstream out;
  out.precision(17);
  switch (n.op) {
    case Op::Const: out << n.value; break;
    case Op::Var: out << vars_[static_cast<std::size_t>(n.n)].name; break;
    case Op::Neg: out << "(-" << show(n.a) << ")"; break;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div: out << "(" << show(n.a) << " " << op_name(n.op) << " " << show(n.b) << ")"; break;
    case Op::Pow: out << show(n.a) << "^" << n.n; break;
    case Op::Atan2:
    case Op::Min:
    case Op::Max: out << op_name(n.op) << "(" << show(n.a) << ", " << show(n.b) << ")"; break;
    default: out << op_name(n.op) << "(" << show(n.a) << ")"; break;
  }
  return out.str();
}

std::string Context::show_formula(FormulaId f) const {
  const FormulaNode& n = formula(f);
  switch (n.kind) {
    case FKind::True: return "true";
    case FKind::False: return "false";
    case FKind::Atom: {
      static const char* rels[] = {" < 0", " <= 0", " = 0", " != 0"};
      return show(n.term) + rels[static_cast<int>(n.rel)];
    }
    case FKind::And:
    case FKind::Or: {
      std::string s = "(";
      for (std::size_t i = 0; i < n.children.size(); ++i) {
        if (i) s += n.kind == FKind::And ? " and " : " or ";
        s += show_formula(n.children[i]);
      }
      return s + ")";
    }
  }
  return "?";
}

}  // namespace pgcd::solver
