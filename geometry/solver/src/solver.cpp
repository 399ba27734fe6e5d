// HC4-revise contractor and branch-and-prune search.
#include "pgcd/solver/solver.h"

#include <algorithm>
#include <cfenv>
#include <chrono>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "ceres_search.h"
#include "trig_inverse.h"

namespace pgcd::solver {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t idx(TermId t) { return static_cast<std::size_t>(t); }

// Forward evaluation with a "may be undefined" flag per term.
void forward(const Context& ctx, const Box& box, std::vector<Interval>& v, std::vector<char>* undef) {
  ctx.evaluate(box, v);
  if (undef == nullptr) return;
  undef->assign(ctx.term_count(), 0);
  for (std::size_t i = 0; i < ctx.term_count(); ++i) {
    const TermNode& n = ctx.term(static_cast<TermId>(i));
    char u = v[i].is_empty() ? 1 : 0;
    if (n.a >= 0) u |= (*undef)[idx(n.a)];
    if (n.b >= 0) u |= (*undef)[idx(n.b)];
    switch (n.op) {
      case Op::Sqrt: u |= v[idx(n.a)].lo < 0 ? 1 : 0; break;
      case Op::Div: u |= v[idx(n.b)].contains(0.0) ? 1 : 0; break;
      case Op::Pow: u |= (n.n < 0 && v[idx(n.a)].contains(0.0)) ? 1 : 0; break;
      case Op::Tan: u |= std::isinf(v[i].lo) ? 1 : 0; break;  // a pole may lie in the argument
      case Op::Atan2: u |= (v[idx(n.a)].contains(0.0) && v[idx(n.b)].contains(0.0)) ? 1 : 0; break;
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

Truth eval_formula(const Context& ctx, FormulaId f, const std::vector<Interval>& v,
                   const std::vector<char>& undef, double eps, bool* exact) {
  const FormulaNode& n = ctx.formula(f);
  switch (n.kind) {
    case FKind::True: return Truth::True;
    case FKind::False: return Truth::False;
    case FKind::Atom: return atom_truth(v[idx(n.term)], n.rel, undef[idx(n.term)] != 0, eps, exact);
    case FKind::And: {
      Truth r = Truth::True;
      for (FormulaId c : n.children) {
        const Truth t = eval_formula(ctx, c, v, undef, eps, exact);
        if (t == Truth::False) return Truth::False;
        if (t == Truth::Unknown) r = Truth::Unknown;
      }
      return r;
    }
    case FKind::Or: {
      Truth r = Truth::False;
      for (FormulaId c : n.children) {
        bool child_exact = true;
        const Truth t = eval_formula(ctx, c, v, undef, eps, &child_exact);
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

class Contractor {
 public:
  Contractor(const Context& ctx, FormulaId root) : ctx_(ctx) {
    collect_atoms(root);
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

 private:
  void collect_atoms(FormulaId f) {
    const FormulaNode& n = ctx_.formula(f);
    if (n.kind == FKind::Atom) {
      atoms_.push_back(f);
      return;
    }
    for (FormulaId c : n.children) collect_atoms(c);
  }

  const std::vector<TermId>& cone(FormulaId f) {
    if (idx(f) >= cones_.size()) cones_.resize(idx(f) + 1);
    std::vector<TermId>& c = cones_[idx(f)];
    if (!c.empty()) return c;
    std::vector<char> in(ctx_.term_count(), 0);
    in[idx(ctx_.formula(f).term)] = 1;
    for (std::size_t i = ctx_.term_count(); i-- > 0;) {
      if (!in[i]) continue;
      c.push_back(static_cast<TermId>(i));
      const TermNode& n = ctx_.term(static_cast<TermId>(i));
      if (n.a >= 0) in[idx(n.a)] = 1;
      if (n.b >= 0) in[idx(n.b)] = 1;
    }
    return c;  // descending ids: parents before children
  }

  // HC4-revise of one atom: forward evaluation, narrowing of the root, backward projection.
  bool revise(FormulaId f, Box& box) {
    ++revisions;
    const FormulaNode& atom = ctx_.formula(f);
    const std::vector<TermId>& order = cone(f);
    v_.resize(ctx_.term_count());
    // Forward, in ascending order (children first).
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const TermNode& n = ctx_.term(*it);
      if (n.op == Op::Var) {
        v_[idx(*it)] = box[static_cast<std::size_t>(n.n)];
      } else {
        const Interval none = Interval::empty();
        v_[idx(*it)] = apply(n, n.a >= 0 ? v_[idx(n.a)] : none, n.b >= 0 ? v_[idx(n.b)] : none);
      }
    }
    Interval& z = v_[idx(atom.term)];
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
    for (TermId t : order) {
      if (!project(t, box)) return false;
    }
    return true;
  }

  bool narrow(TermId t, const Interval& by) {
    Interval& x = v_[idx(t)];
    x = intersect(x, by);
    return !x.is_empty();
  }

  // Backward projection of node t onto its operands (its own value is final: parents come first).
  bool project(TermId t, Box& box) {
    const TermNode& n = ctx_.term(t);
    const Interval z = v_[idx(t)];
    if (z.is_empty()) return false;
    const Interval a = n.a >= 0 ? v_[idx(n.a)] : Interval::empty();
    const Interval b = n.b >= 0 ? v_[idx(n.b)] : Interval::empty();
    switch (n.op) {
      case Op::Const: return z.contains(n.value);
      case Op::Var: {
        Interval& x = box[static_cast<std::size_t>(n.n)];
        x = intersect(x, z);
        return !x.is_empty();
      }
      case Op::Neg: return narrow(n.a, -z);
      case Op::Add: return narrow(n.a, z - b) && narrow(n.b, z - v_[idx(n.a)]);
      case Op::Sub: return narrow(n.a, z + b) && narrow(n.b, v_[idx(n.a)] - z);
      case Op::Mul:
        if (!b.contains(0.0) && !narrow(n.a, z / b)) return false;
        if (!v_[idx(n.a)].contains(0.0) && !narrow(n.b, z / v_[idx(n.a)])) return false;
        return true;
      case Op::Div:
        // z = a / b at defined points (b != 0): a = z b, and b = a / z when z excludes 0.
        if (!narrow(n.a, z * b)) return false;
        if (!z.contains(0.0) && !narrow(n.b, v_[idx(n.a)] / z)) return false;
        return true;
      case Op::Pow:
        if (n.n >= 1) return narrow(n.a, pow_inverse(z, a, n.n));
        if (n.n < 0 && !z.contains(0.0)) {
          return narrow(n.a, pow_inverse(Interval::point(1.0) / z, a, -n.n));
        }
        return true;
      case Op::Sqrt: {
        const Interval zp = intersect(z, {0.0, kInf});
        if (zp.is_empty()) return false;
        return narrow(n.a, intersect(sqr(zp), {0.0, kInf}));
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
        return narrow(n.a, x);
      }
      case Op::Min:
        if (!narrow(n.a, {z.lo, kInf}) || !narrow(n.b, {z.lo, kInf})) return false;
        if (v_[idx(n.b)].lo > z.hi && !narrow(n.a, z)) return false;
        if (v_[idx(n.a)].lo > z.hi && !narrow(n.b, z)) return false;
        return true;
      case Op::Max:
        if (!narrow(n.a, {-kInf, z.hi}) || !narrow(n.b, {-kInf, z.hi})) return false;
        if (v_[idx(n.b)].hi < z.lo && !narrow(n.a, z)) return false;
        if (v_[idx(n.a)].hi < z.lo && !narrow(n.b, z)) return false;
        return true;
      case Op::Sin: return narrow(n.a, detail::sin_preimage(z, a));
      case Op::Cos: return narrow(n.a, detail::cos_preimage(z, a));
      case Op::Tan: return narrow(n.a, detail::tan_preimage(z, a));
      case Op::Atan2: {
        Interval y = a;
        Interval x = b;
        if (!detail::atan2_preimage(z, y, x)) return false;
        return narrow(n.a, y) && narrow(n.b, x);
      }
    }
    return true;
  }

  const Context& ctx_;
  std::vector<FormulaId> atoms_;
  std::vector<std::vector<TermId>> cones_;
  std::vector<Interval> v_;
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
std::vector<char> widest_gap_variables(const Context& ctx, FormulaId f, const Box& box,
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
  ctx.evaluate(box, on_box);
  ctx.evaluate(point, at_point);
  TermId worst = -1;
  double worst_gap = 0;
  for (FormulaId g : atoms) {
    const FormulaNode& n = ctx.formula(g);
    Interval lo = on_box[idx(n.term)];
    Interval up = at_point[idx(n.term)];
    if (n.rel == Rel::Eq) {
      lo = abs(lo);
      up = abs(up);
    }
    if (lo.is_empty() || up.is_empty() || !(up.hi > 0)) continue;  // undefined, or satisfied at p
    const double gap = up.hi - lo.lo;
    if (std::isfinite(gap) && gap > worst_gap) {
      worst_gap = gap;
      worst = n.term;
    }
  }
  if (worst < 0) return vars;
  std::vector<char> in(ctx.term_count(), 0);
  in[idx(worst)] = 1;
  for (std::size_t i = idx(worst) + 1; i-- > 0;) {
    if (!in[i]) continue;
    const TermNode& n = ctx.term(static_cast<TermId>(i));
    if (n.op == Op::Var) vars[static_cast<std::size_t>(n.n)] = 1;
    if (n.a >= 0) in[idx(n.a)] = 1;
    if (n.b >= 0) in[idx(n.b)] = 1;
  }
  return vars;
}

}  // namespace

Truth evaluate(const Context& ctx, FormulaId f, const Box& box, double eps) {
  std::vector<Interval> v;
  std::vector<char> undef;
  forward(ctx, box, v, &undef);
  return eval_formula(ctx, f, v, undef, eps, nullptr);
}

bool check_witness(const Context& ctx, FormulaId f, const std::vector<double>& point, double eps,
                   bool* exact) {
  Box box;
  for (double x : point) {
    if (!std::isfinite(x)) return false;
    box.push_back(Interval::point(x));
  }
  if (box.size() != ctx.variables().size()) return false;
  std::vector<Interval> v;
  std::vector<char> undef;
  forward(ctx, box, v, &undef);
  bool ex = true;
  const bool ok = eval_formula(ctx, f, v, undef, eps, &ex) == Truth::True;
  if (exact != nullptr) *exact = ex;
  return ok;
}

bool contract(const Context& ctx, FormulaId f, Box& box, const Options& options) {
  check_rounding_mode();
  if (box.size() != ctx.variables().size()) throw std::invalid_argument("box size mismatch");
  for (const Interval& d : box) {
    if (d.is_empty()) return false;
  }
  Contractor contractor(ctx, f);
  if (!fixpoint(contractor, f, box, options)) return false;
  return evaluate(ctx, f, box, 0.0) != Truth::False;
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
    const Truth t = evaluate(ctx, f, b, 0.0);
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

    if (!fixpoint(contractor, f, box, options) || evaluate(ctx, f, box, 0.0) == Truth::False) {
      ++result.stats.pruned;
      continue;
    }
    // Candidate witness: the box's midpoint, re-checked on its degenerate box.
    std::vector<double> mid;
    for (const Interval& x : box) mid.push_back(x.mid());
    bool exact = true;
    if (check_witness(ctx, f, mid, options.eps, &exact)) {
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
        if (check_witness(ctx, f, found->point, options.eps, &exact)) {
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
      const std::vector<char> vars = widest_gap_variables(ctx, f, box, stuck.empty() ? mid : stuck);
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
