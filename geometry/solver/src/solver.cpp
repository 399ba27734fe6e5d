// HC4-revise contractor and branch-and-prune search.
#include "pgcd/solver/solver.h"

#include <algorithm>
#include <cfenv>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <stdexcept>
#include <unordered_map>

#include "ceres_search.h"
#include "sub_dag.h"
#include "trig_inverse.h"

namespace pgcd::solver {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Forward evaluation of the terms of `dag` (by local index) with a "may be undefined" flag per term.
void forward(const Context& ctx, const SubDag& dag, const Box& box, std::vector<Interval>& v, std::vector<char>* undef) {
  const std::size_t size = dag.terms.size();
  v.resize(size);
  if (undef != nullptr) undef->assign(size, 0);
  const Interval none = Interval::empty();
  for (std::size_t i = 0; i < size; ++i) {
    const TermNode& n = ctx.term(dag.terms[i]);
    const std::int32_t la = dag.a[i], lb = dag.b[i];
    if (n.op == Op::Var) {
      v[i] = box[static_cast<std::size_t>(n.n)];
    } else {
      v[i] = apply(n, la >= 0 ? v[static_cast<std::size_t>(la)] : none, lb >= 0 ? v[static_cast<std::size_t>(lb)] : none);
    }
    if (undef == nullptr) continue;
    const Interval& a = la >= 0 ? v[static_cast<std::size_t>(la)] : none;
    const Interval& b = lb >= 0 ? v[static_cast<std::size_t>(lb)] : none;
    char u = v[i].is_empty() ? 1 : 0;
    if (la >= 0) u |= (*undef)[static_cast<std::size_t>(la)];
    if (lb >= 0) u |= (*undef)[static_cast<std::size_t>(lb)];
    switch (n.op) {
      case Op::Sqrt: u |= a.lo < 0 ? 1 : 0; break;
      case Op::Div: u |= b.contains(0.0) ? 1 : 0; break;
      case Op::Pow: u |= (n.n < 0 && a.contains(0.0)) ? 1 : 0; break;
      case Op::Tan: u |= std::isinf(v[i].lo) ? 1 : 0; break;  // a pole may lie in the argument
      case Op::Atan2: u |= (a.contains(0.0) && b.contains(0.0)) ? 1 : 0; break;
      default: break;
    }
    (*undef)[i] = u;
  }
}

Truth atom_truth(const Interval& z, Rel rel, bool maybe_undefined, double eps, bool* exact) {
  if (z.is_empty()) return Truth::False;
  Truth t = Truth::Unknown;
  switch (rel) {
    case Rel::Lt: t = z.hi < 0 ? Truth::True : (z.lo >= 0 ? Truth::False : Truth::Unknown); break;
    case Rel::Le: t = z.hi <= 0 ? Truth::True : (z.lo > 0 ? Truth::False : Truth::Unknown); break;
    case Rel::Eq:
      if (!z.contains(0.0)) {
        t = Truth::False;
      } else if (z.lo >= -eps && z.hi <= eps) {
        t = Truth::True;
        if (exact != nullptr && !(z.lo == 0 && z.hi == 0)) *exact = false;
      }
      break;
    case Rel::Ne:
      t = !z.contains(0.0) ? Truth::True : ((z.lo == 0 && z.hi == 0) ? Truth::False : Truth::Unknown);
      break;
  }
  if (t == Truth::True && maybe_undefined) return Truth::Unknown;
  return t;
}

Truth eval_formula(const Context& ctx, const SubDag& dag, FormulaId f, const std::vector<Interval>& v,
                   const std::vector<char>& undef, double eps, bool* exact) {
  const FormulaNode& n = ctx.formula(f);
  switch (n.kind) {
    case FKind::True: return Truth::True;
    case FKind::False: return Truth::False;
    case FKind::Atom: {
      const std::int32_t l = dag.local(n.term);
      if (l < 0) return Truth::Unknown;  // not a term of this evaluation's formula
      return atom_truth(v[static_cast<std::size_t>(l)], n.rel, undef[static_cast<std::size_t>(l)] != 0, eps, exact);
    }
    case FKind::And: {
      Truth r = Truth::True;
      for (FormulaId c : n.children) {
        const Truth t = eval_formula(ctx, dag, c, v, undef, eps, exact);
        if (t == Truth::False) return Truth::False;
        if (t == Truth::Unknown) r = Truth::Unknown;
      }
      return r;
    }
    case FKind::Or: {
      Truth r = Truth::False;
      for (FormulaId c : n.children) {
        bool child_exact = true;
        const Truth t = eval_formula(ctx, dag, c, v, undef, eps, &child_exact);
        if (t == Truth::True) {
          if (exact != nullptr && !child_exact) *exact = false;
          return Truth::True;
        }
        if (t == Truth::Unknown) r = Truth::Unknown;
      }
      return r;
    }
  }
  return Truth::Unknown;
}

}  // namespace

// The part of a Contractor that depends on the formula alone: its terms and the cones of its atoms.
struct PreparedFormula {
  FormulaId root = -1;
  SubDag dag;
  std::unordered_map<FormulaId, std::vector<std::int32_t>> cones;  // every atom of root
};

namespace {

// The local terms an atom reads, descending (parents before children). `mark` has one entry per local
// term, all 0, and is left so: a walk over the atom's own terms, not over the whole formula's (an atom of
// a fleet's hypothesis reads a few of its thousands of terms).
std::vector<std::int32_t> cone_of(const Context& ctx, const SubDag& dag, FormulaId f, std::vector<char>& mark) {
  std::vector<std::int32_t> c;
  const std::int32_t root = dag.local(ctx.formula(f).term);
  if (root < 0) return c;
  std::vector<std::int32_t> stack{root};
  mark[static_cast<std::size_t>(root)] = 1;
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    c.push_back(i);
    for (const std::int32_t child : {dag.a[static_cast<std::size_t>(i)], dag.b[static_cast<std::size_t>(i)]}) {
      if (child >= 0 && !mark[static_cast<std::size_t>(child)]) {
        mark[static_cast<std::size_t>(child)] = 1;
        stack.push_back(child);
      }
    }
  }
  for (const std::int32_t i : c) mark[static_cast<std::size_t>(i)] = 0;
  std::sort(c.begin(), c.end(), std::greater<>());
  return c;
}

class Contractor {
 public:
  Contractor(const Context& ctx, FormulaId root) : ctx_(ctx), own_(sub_dag_of_formula(ctx, root)), dag_(own_) {
    v_.resize(dag_.terms.size());
  }
  // With the terms and cones of a prepared formula (not copied: `prepared` must outlive this).
  Contractor(const Context& ctx, const PreparedFormula& prepared)
      : ctx_(ctx), dag_(prepared.dag), prepared_cones_(&prepared.cones) {
    v_.resize(dag_.terms.size());
  }

  // Narrows box to a superset of the points of box that satisfy f; returns false when none does.
  bool contract(FormulaId f, Box& box) {
    const FormulaNode& n = ctx_.formula(f);
    switch (n.kind) {
      case FKind::True: return true;
      case FKind::False: return false;
      case FKind::Atom: return revise(f, box);
      case FKind::And:
        for (FormulaId c : n.children) {
          if (!contract(c, box)) return false;
        }
        return true;
      case FKind::Or: {
        Box joined(box.size(), Interval::empty());
        bool any = false;
        for (FormulaId c : n.children) {
          Box copy = box;
          if (!contract(c, copy)) continue;
          any = true;
          for (std::size_t i = 0; i < box.size(); ++i) joined[i] = hull(joined[i], copy[i]);
        }
        if (!any) return false;
        box = std::move(joined);
        return true;
      }
    }
    return true;
  }

  std::size_t revisions = 0;
  // The terms of the formula the contractor was built for (evaluations of it on a box reuse it).
  [[nodiscard]] const SubDag& dag() const { return dag_; }

 private:
  // The local terms an atom reads, descending (parents before children).
  const std::vector<std::int32_t>& cone(FormulaId f) {
    if (prepared_cones_ != nullptr) {
      const auto it = prepared_cones_->find(f);
      if (it != prepared_cones_->end()) return it->second;
    }
    std::vector<std::int32_t>& c = cones_[f];
    if (c.empty()) {
      if (mark_.size() != dag_.terms.size()) mark_.assign(dag_.terms.size(), 0);
      c = cone_of(ctx_, dag_, f, mark_);
    }
    return c;
  }

  Interval& v(std::int32_t l) { return v_[static_cast<std::size_t>(l)]; }

  // z within the relation's set: narrowing z changes nothing, and the backward pass would only send
  // back the values the forward pass computed (skipping it narrows less, never wrongly).
  static bool entailed(const Interval& z, Rel rel) {
    switch (rel) {
      case Rel::Le: return z.hi <= 0;
      case Rel::Lt: return z.hi < 0;
      case Rel::Eq: return z.lo == 0 && z.hi == 0;
      case Rel::Ne: return z.lo > 0 || z.hi < 0;
    }
    return false;
  }

  // HC4-revise of one atom: forward evaluation, narrowing of the root, backward projection.
  bool revise(FormulaId f, Box& box) {
    ++revisions;
    const FormulaNode& atom = ctx_.formula(f);
    const std::vector<std::int32_t>& order = cone(f);
    if (order.empty()) return true;  // not in the formula this contractor was built for: no narrowing
    // Forward, in ascending order (children first).
    const Interval none = Interval::empty();
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const std::size_t l = static_cast<std::size_t>(*it);
      const TermNode& n = ctx_.term(dag_.terms[l]);
      if (n.op == Op::Var) {
        v_[l] = box[static_cast<std::size_t>(n.n)];
      } else {
        v_[l] = apply(n, dag_.a[l] >= 0 ? v(dag_.a[l]) : none, dag_.b[l] >= 0 ? v(dag_.b[l]) : none);
      }
    }
    Interval& z = v(dag_.local(atom.term));
    if (entailed(z, atom.rel)) return true;
    switch (atom.rel) {
      case Rel::Lt:
        if (!z.is_empty() && z.lo >= 0) return false;
        z = intersect(z, {-kInf, 0.0});
        break;
      case Rel::Le: z = intersect(z, {-kInf, 0.0}); break;
      case Rel::Eq: z = intersect(z, {0.0, 0.0}); break;
      case Rel::Ne:
        if (z.lo == 0 && z.hi == 0) return false;
        break;
    }
    if (z.is_empty()) return false;
    for (const std::int32_t l : order) {
      if (!project(l, box)) return false;
    }
    return true;
  }

  bool narrow(std::int32_t l, const Interval& by) {
    Interval& x = v(l);
    x = intersect(x, by);
    return !x.is_empty();
  }

  // Backward projection of local term l onto its operands (its own value is final: parents come first).
  bool project(std::int32_t l, Box& box) {
    const std::size_t i = static_cast<std::size_t>(l);
    const TermNode& n = ctx_.term(dag_.terms[i]);
    const Interval z = v_[i];
    if (z.is_empty()) return false;
    const std::int32_t la = dag_.a[i], lb = dag_.b[i];
    const Interval a = la >= 0 ? v(la) : Interval::empty();
    const Interval b = lb >= 0 ? v(lb) : Interval::empty();
    switch (n.op) {
      case Op::Const: return z.contains(n.value);
      case Op::Var: {
        Interval& x = box[static_cast<std::size_t>(n.n)];
        x = intersect(x, z);
        return !x.is_empty();
      }
      case Op::Neg: return narrow(la, -z);
      case Op::Add: return narrow(la, z - b) && narrow(lb, z - v(la));
      case Op::Sub: return narrow(la, z + b) && narrow(lb, v(la) - z);
      case Op::Mul:
        if (!b.contains(0.0) && !narrow(la, z / b)) return false;
        if (!v(la).contains(0.0) && !narrow(lb, z / v(la))) return false;
        return true;
      case Op::Div:
        // z = a / b at defined points (b != 0): a = z b, and b = a / z when z excludes 0.
        if (!narrow(la, z * b)) return false;
        if (!z.contains(0.0) && !narrow(lb, v(la) / z)) return false;
        return true;
      case Op::Pow:
        if (n.n >= 1) return narrow(la, pow_inverse(z, a, n.n));
        if (n.n < 0 && !z.contains(0.0)) {
          return narrow(la, pow_inverse(Interval::point(1.0) / z, a, -n.n));
        }
        return true;
      case Op::Sqrt: {
        const Interval zp = intersect(z, {0.0, kInf});
        if (zp.is_empty()) return false;
        return narrow(la, intersect(sqr(zp), {0.0, kInf}));
      }
      case Op::Abs: {
        const Interval zp = intersect(z, {0.0, kInf});
        if (zp.is_empty()) return false;
        Interval x = intersect(a, {-zp.hi, zp.hi});
        if (x.is_empty()) return false;
        if (zp.lo > 0) {  // remove (-zp.lo, zp.lo)
          const Interval pos = intersect(x, {zp.lo, kInf});
          const Interval negp = intersect(x, {-kInf, -zp.lo});
          x = hull(pos, negp);
        }
        return narrow(la, x);
      }
      case Op::Min:
        if (!narrow(la, {z.lo, kInf}) || !narrow(lb, {z.lo, kInf})) return false;
        if (v(lb).lo > z.hi && !narrow(la, z)) return false;
        if (v(la).lo > z.hi && !narrow(lb, z)) return false;
        return true;
      case Op::Max:
        if (!narrow(la, {-kInf, z.hi}) || !narrow(lb, {-kInf, z.hi})) return false;
        if (v(lb).hi < z.lo && !narrow(la, z)) return false;
        if (v(la).hi < z.lo && !narrow(lb, z)) return false;
        return true;
      case Op::Sin: return narrow(la, detail::sin_preimage(z, a));
      case Op::Cos: return narrow(la, detail::cos_preimage(z, a));
      case Op::Tan: return narrow(la, detail::tan_preimage(z, a));
      case Op::Atan2: {
        Interval y = a;
        Interval x = b;
        if (!detail::atan2_preimage(z, y, x)) return false;
        return narrow(la, y) && narrow(lb, x);
      }
    }
    return true;
  }

  const Context& ctx_;
  SubDag own_;          // built here, unless a prepared formula's is read
  const SubDag& dag_;   // own_ or the prepared formula's
  const std::unordered_map<FormulaId, std::vector<std::int32_t>>* prepared_cones_ = nullptr;
  std::unordered_map<FormulaId, std::vector<std::int32_t>> cones_;
  std::vector<char> mark_;  // cone_of's scratch, one entry per local term
  std::vector<Interval> v_;  // per local term
};

double scale(const Interval& x) {
  const double m = std::max(std::fabs(x.lo), std::fabs(x.hi));
  return 1.0 + (std::isfinite(m) ? m : 0.0);
}

void check_rounding_mode() {
  if (std::fegetround() != FE_TONEAREST) {
    throw std::runtime_error("pgcd::solver needs the round-to-nearest rounding mode");
  }
}

// Rounds of HC4-revise until no variable shrinks below fixpoint_ratio of its width; false = refuted.
bool fixpoint(Contractor& contractor, FormulaId f, Box& box, const Options& options) {
  for (int round = 0; round < options.max_fixpoint_rounds; ++round) {
    const Box before = box;
    if (!contractor.contract(f, box)) return false;
    bool progress = false;
    for (std::size_t i = 0; i < box.size(); ++i) {
      if (box[i].width() < options.fixpoint_ratio * before[i].width()) progress = true;
    }
    if (!progress) break;
  }
  return true;
}

// The variable to bisect: widest relative to its magnitude; returns false when none can be split.
bool split_variable(const Box& box, double min_width, std::size_t& best, double& m) {
  best = 0;
  double best_w = -1;
  for (std::size_t i = 0; i < box.size(); ++i) {
    const double w = box[i].width() / scale(box[i]);
    if (w > best_w) {
      best_w = w;
      best = i;
    }
  }
  if (box.empty() || best_w <= min_width) return false;
  m = box[best].mid();
  return box[best].lo < m && m < box[best].hi;
}

// Bound narrowing with a point p of the box (the local search's, or the midpoint). For a top-level conjunct t <= 0 (or < 0),
// t(p) enclosed on the degenerate box gives a certified upper bound U of min_box t, and the enclosure of
// t on the box a certified lower bound L (t = 0 alike with |t|). Among the conjuncts that p violates
// (U > 0) the one with the widest gap U - L is where the intervals overestimate most: returns the
// variables (flags by index) its term depends on, or all zeros.
std::vector<char> widest_gap_variables(const Context& ctx, const SubDag& dag, FormulaId f, const Box& box,
                                       const std::vector<double>& p) {
  std::vector<FormulaId> atoms;
  std::vector<FormulaId> todo{f};
  while (!todo.empty()) {
    const FormulaId g = todo.back();
    todo.pop_back();
    const FormulaNode& n = ctx.formula(g);
    if (n.kind == FKind::And) todo.insert(todo.end(), n.children.begin(), n.children.end());
    if (n.kind == FKind::Atom && n.rel != Rel::Ne) atoms.push_back(g);
  }
  std::vector<char> vars(box.size(), 0);
  if (atoms.empty()) return vars;
  Box point;
  for (double x : p) point.push_back(Interval::point(x));
  std::vector<Interval> on_box;
  std::vector<Interval> at_point;
  forward(ctx, dag, box, on_box, nullptr);
  forward(ctx, dag, point, at_point, nullptr);
  std::int32_t worst = -1;
  double worst_gap = 0;
  for (FormulaId g : atoms) {
    const FormulaNode& n = ctx.formula(g);
    const std::int32_t l = dag.local(n.term);
    if (l < 0) continue;
    Interval lo = on_box[static_cast<std::size_t>(l)];
    Interval up = at_point[static_cast<std::size_t>(l)];
    if (n.rel == Rel::Eq) {
      lo = abs(lo);
      up = abs(up);
    }
    if (lo.is_empty() || up.is_empty() || !(up.hi > 0)) continue;  // undefined, or satisfied at p
    const double gap = up.hi - lo.lo;
    if (std::isfinite(gap) && gap > worst_gap) {
      worst_gap = gap;
      worst = l;
    }
  }
  if (worst < 0) return vars;
  std::vector<char> in(dag.terms.size(), 0);
  in[static_cast<std::size_t>(worst)] = 1;
  for (std::size_t i = static_cast<std::size_t>(worst) + 1; i-- > 0;) {
    if (!in[i]) continue;
    const TermNode& n = ctx.term(dag.terms[i]);
    if (n.op == Op::Var) vars[static_cast<std::size_t>(n.n)] = 1;
    if (dag.a[i] >= 0) in[static_cast<std::size_t>(dag.a[i])] = 1;
    if (dag.b[i] >= 0) in[static_cast<std::size_t>(dag.b[i])] = 1;
  }
  return vars;
}

Truth evaluate_on(const Context& ctx, const SubDag& dag, FormulaId f, const Box& box, double eps) {
  std::vector<Interval> v;
  std::vector<char> undef;
  forward(ctx, dag, box, v, &undef);
  return eval_formula(ctx, dag, f, v, undef, eps, nullptr);
}

}  // namespace

Truth evaluate(const Context& ctx, FormulaId f, const Box& box, double eps) {
  return evaluate_on(ctx, sub_dag_of_formula(ctx, f), f, box, eps);
}

namespace {

bool check_witness_on(const Context& ctx, const SubDag& dag, FormulaId f, const std::vector<double>& point, double eps,
                      bool* exact) {
  Box box;
  for (double x : point) {
    if (!std::isfinite(x)) return false;
    box.push_back(Interval::point(x));
  }
  if (box.size() != ctx.variables().size()) return false;
  std::vector<Interval> v;
  std::vector<char> undef;
  forward(ctx, dag, box, v, &undef);
  bool ex = true;
  const bool ok = eval_formula(ctx, dag, f, v, undef, eps, &ex) == Truth::True;
  if (exact != nullptr) *exact = ex;
  return ok;
}

}  // namespace

bool check_witness(const Context& ctx, FormulaId f, const std::vector<double>& point, double eps, bool* exact) {
  return check_witness_on(ctx, sub_dag_of_formula(ctx, f), f, point, eps, exact);
}

bool contract(const Context& ctx, FormulaId f, Box& box, const Options& options) {
  check_rounding_mode();
  if (box.size() != ctx.variables().size()) throw std::invalid_argument("box size mismatch");
  for (const Interval& d : box) {
    if (d.is_empty()) return false;
  }
  Contractor contractor(ctx, f);
  if (!fixpoint(contractor, f, box, options)) return false;
  return evaluate_on(ctx, contractor.dag(), f, box, 0.0) != Truth::False;
}

std::shared_ptr<const PreparedFormula> prepare_formula(const Context& ctx, FormulaId f) {
  auto p = std::make_shared<PreparedFormula>();
  p->root = f;
  p->dag = sub_dag_of_formula(ctx, f);
  std::vector<FormulaId> stack{f};
  std::vector<char> mark(p->dag.terms.size(), 0);
  while (!stack.empty()) {
    const FormulaId g = stack.back();
    stack.pop_back();
    const FormulaNode& n = ctx.formula(g);
    if (n.kind == FKind::Atom) {
      if (!p->cones.count(g)) p->cones.emplace(g, cone_of(ctx, p->dag, g, mark));
    } else {
      for (const FormulaId c : n.children) stack.push_back(c);
    }
  }
  return p;
}

bool contract(const Context& ctx, const PreparedFormula& prepared, Box& box, const Options& options) {
  check_rounding_mode();
  if (box.size() != ctx.variables().size()) throw std::invalid_argument("box size mismatch");
  for (const Interval& d : box) {
    if (d.is_empty()) return false;
  }
  Contractor contractor(ctx, prepared);
  if (!fixpoint(contractor, prepared.root, box, options)) return false;
  return evaluate_on(ctx, contractor.dag(), prepared.root, box, 0.0) != Truth::False;
}

std::vector<Box> pave(const Context& ctx, FormulaId f, const Box& box, std::size_t max_boxes,
                      double min_width, const Options& options) {
  check_rounding_mode();
  if (box.size() != ctx.variables().size()) throw std::invalid_argument("box size mismatch");
  std::vector<Box> done;
  for (const Interval& d : box) {
    if (d.is_empty()) return done;
  }
  Contractor contractor(ctx, f);
  std::deque<Box> queue{box};  // breadth-first: the cover refines evenly
  while (!queue.empty()) {
    if (done.size() + queue.size() >= std::max<std::size_t>(max_boxes, 1)) break;
    Box b = std::move(queue.front());
    queue.pop_front();
    if (!fixpoint(contractor, f, b, options)) continue;
    const Truth t = evaluate_on(ctx, contractor.dag(), f, b, 0.0);
    if (t == Truth::False) continue;
    std::size_t var = 0;
    double m = 0;
    if (t == Truth::True || !split_variable(b, min_width, var, m)) {
      done.push_back(std::move(b));
      continue;
    }
    Box left = b;
    left[var].hi = m;
    b[var].lo = m;
    queue.push_back(std::move(left));
    queue.push_back(std::move(b));
  }
  for (Box& b : queue) done.push_back(std::move(b));  // not yet contracted: still a cover
  return done;
}

Result solve(const Context& ctx, FormulaId f, const Box& domain, const Options& options) {
  check_rounding_mode();
  if (domain.size() != ctx.variables().size()) throw std::invalid_argument("domain size mismatch");
  const auto start = std::chrono::steady_clock::now();
  Result result;
  Contractor contractor(ctx, f);
  struct Item {
    Box box;
    int depth;
  };
  std::vector<Item> stack{{domain, 0}};
  std::vector<Box> undecided;
  auto finish = [&](Verdict v) {
    result.verdict = v;
    result.stats.contractions = contractor.revisions;
    result.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  for (const Interval& d : domain) {
    if (d.is_empty()) return finish(Verdict::Unsat);
  }
  detail::LocalSearchOptions search;
  search.max_iterations = options.ceres_max_iterations;
  const int stride = std::max(options.ceres_depth_stride, 1);

  while (!stack.empty()) {
    if (result.stats.boxes >= options.max_boxes) break;
    if (options.deadline && result.stats.boxes % 32 == 0 && std::chrono::steady_clock::now() >= *options.deadline) break;
    Item item = std::move(stack.back());
    stack.pop_back();
    Box& box = item.box;
    ++result.stats.boxes;

    if (!fixpoint(contractor, f, box, options) || evaluate_on(ctx, contractor.dag(), f, box, 0.0) == Truth::False) {
      ++result.stats.pruned;
      continue;
    }
    // Candidate witness: the box's midpoint, re-checked on its degenerate box.
    std::vector<double> mid;
    for (const Interval& x : box) mid.push_back(x.mid());
    bool exact = true;
    if (check_witness_on(ctx, contractor.dag(), f, mid, options.eps, &exact)) {
      result.witness = {mid, exact};
      return finish(Verdict::Sat);
    }
    // Candidate witness from a local search on the surviving box (e.g. points on an equality's manifold
    // that midpoints never hit); the same re-check decides.
    std::vector<double> stuck;  // where a local search ended without a witness
    if (options.local_search && result.stats.ceres_runs < options.max_ceres_runs &&
        item.depth % stride == 0) {
      ++result.stats.ceres_runs;
      if (const auto found = detail::local_search(ctx, f, box, search)) {
        if (check_witness_on(ctx, contractor.dag(), f, found->point, options.eps, &exact)) {
          ++result.stats.ceres_witnesses;
          result.witness = {found->point, exact};
          return finish(Verdict::Sat);
        }
        stuck = found->point;
      }
    }
    std::size_t best = 0;
    double m = 0;
    if (!split_variable(box, options.min_width, best, m)) {
      undecided.push_back(std::move(box));
      continue;
    }
    if (options.gap_guided_split) {
      // The local search's point gives the tighter upper bound; elsewhere the (re-checked) midpoint.
      const std::vector<char> vars = widest_gap_variables(ctx, contractor.dag(), f, box, stuck.empty() ? mid : stuck);
      std::size_t guided = best;
      double guided_w = -1;
      for (std::size_t i = 0; i < vars.size(); ++i) {
        const double w = box[i].width() / scale(box[i]);
        if (vars[i] && w > options.min_width && w > guided_w) {
          guided = i;
          guided_w = w;
        }
      }
      const double gm = box[guided].mid();
      if (guided != best && box[guided].lo < gm && gm < box[guided].hi) {
        best = guided;
        m = gm;
        ++result.stats.guided_splits;
      }
    }
    ++result.stats.bisections;
    Box left = box;
    left[best].hi = m;
    box[best].lo = m;
    stack.push_back({std::move(box), item.depth + 1});
    stack.push_back({std::move(left), item.depth + 1});
  }
  for (Item& it : stack) undecided.push_back(std::move(it.box));
  if (undecided.empty()) return finish(Verdict::Unsat);
  result.undecided = undecided.size();
  for (std::size_t i = 0; i < undecided.size() && i < options.max_reported_boxes; ++i) {
    result.boxes.push_back(undecided[i]);
  }
  return finish(Verdict::Unknown);
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Unsat: return "unsat";
    case Verdict::Sat: return "sat";
    case Verdict::Unknown: return "unknown";
  }
  return "?";
}

}  // namespace pgcd::solver
