#include "pgcd/geometry/vc_discharge.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <tuple>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "analysis.h"
#include "pgcd/geometry/separation.h"
#include "pgcd/solver/solver.h"
#include "substitution.h"

namespace pgcd::geometry {

using solver::Box;
using solver::FormulaId;
using solver::Interval;

const char* to_string(VcVerdict v) {
  switch (v) {
    case VcVerdict::Proved: return "proved";
    case VcVerdict::Refuted: return "refuted";
    case VcVerdict::Unknown: return "unknown";
  }
  return "?";
}

namespace {

// What each VC asks the solver, built before the parallel part (building formulas grows the context).
struct Query {
  FormulaId formula = -1;          // Implication: hyp ∧ ¬goal; Satisfiable: hyp; footprints: a witness
  FormulaId proof = -1;            // footprints: unsat proves the VC (touching: weaker than `formula`)
  std::vector<int> variables;      // the variables the query or the shapes read
  std::vector<int> shape_vars;     // footprint VCs: the state variables the two shapes read
  std::vector<int> point_vars;     // footprint VCs: p.x, p.y, p.z
  // Footprint VCs: what the box search assumes, the conjuncts of the hypothesis linked to the shapes'
  // variables through shared variables (a cone of influence). The rest constrains only variables the
  // shapes cannot see; assuming less, a proof on the boxes holds for the VC. Witnesses are searched under
  // the whole hypothesis (`formula`), so a refutation is always a state of the VC.
  FormulaId box_hypothesis = -1;
  // Implication VCs: `formula` asks with only the hypothesis conjuncts linked to the goal (a cone of
  // influence): unsat proves the VC, since the whole hypothesis implies them. Anything else is asked again
  // with the whole hypothesis (discharge's second round), so that a witness is a state of the VC.
  bool partial = false;
};

SymPoint shifted(solver::Context& ctx, const SymPoint& p, int axis, double by) {
  SymPoint q = p;
  q.c[static_cast<std::size_t>(axis)] = ctx.add(p.c[static_cast<std::size_t>(axis)], ctx.constant(by));
  return q;
}

void merge(std::vector<int>& into, const std::vector<int>& more) {
  into.insert(into.end(), more.begin(), more.end());
  std::sort(into.begin(), into.end());
  into.erase(std::unique(into.begin(), into.end()), into.end());
}

// "The closed cube of half-side s > eps around p lies inside one convex piece of `shape`" (so p lies
// deeper than eps in it): the eight corners inside one piece of the union, which holds their hull where
// the piece is convex. A ring is convex but for its hole: the cube (circumradius s sqrt 3 < 1.75 s) also
// keeps p at 1.75 s beyond the inner radius. Sectors and hulls give no formula. nullopt: no piece can.
std::optional<FormulaId> deep_inside(VcSet& set, const SymPoint& p, const SymShape& shape, double eps) {
  solver::Context& ctx = *set.ctx;
  const double s = eps + std::max(eps * 0x1p-20, 1e-300);  // > eps as doubles
  const std::vector<const SymShape*> pieces = union_parts(shape);
  std::vector<FormulaId> any;
  for (const SymShape* piece : pieces) {
    if (piece->kind == frontend::ShapeKind::Sector || piece->kind == frontend::ShapeKind::Hull) continue;
    std::vector<FormulaId> all;
    bool ok = true;
    for (int m = 0; m < 8 && ok; ++m) {
      SymPoint c = p;
      for (int axis = 0; axis < 3; ++axis) c = shifted(ctx, c, axis, (m >> axis) & 1 ? s : -s);
      const auto in = set.model->inside(c, *piece);
      if (!in) ok = false;
      else all.push_back(*in);
    }
    if (ok && piece->kind == frontend::ShapeKind::Ring) {
      if (piece->scalars.empty()) continue;
      SymShape away = *piece;
      away.scalars[0] = ctx.add(piece->scalars[0], ctx.constant(1.75 * s));
      const auto in = set.model->inside(p, away);
      if (!in) ok = false;
      else all.push_back(*in);
    }
    if (ok) any.push_back(ctx.conj(all));
  }
  if (any.empty()) return std::nullopt;
  return ctx.disj(any);
}

// A footprint VC's point and shape variables and its box hypothesis (nothing for other VCs). Serial: it
// builds formulas.
Query prepare_shapes(VcSet& set, ConeOfInfluence& cone, const Vc& vc) {
  solver::Context& ctx = *set.ctx;
  Query q;
  if (!vc.error.empty()) return q;  // not built: unknown (discharge)
  if (vc_shape(vc.kind) != VcShape::Disjoint && vc_shape(vc.kind) != VcShape::Contained) return q;
  for (const solver::TermId t : vc.point.c) q.point_vars.push_back(ctx.term(t).n);
  const std::vector<int> a_vars = shape_variables(ctx, *vc.a), b_vars = shape_variables(ctx, *vc.b);
  merge(q.shape_vars, a_vars);
  merge(q.shape_vars, b_vars);
  q.box_hypothesis = cone.formula(ctx, vc.hypothesis, q.shape_vars);
  return q;
}

// The rest of the query, after prepare_shapes: the formulas and the variables they read. Serial.
void prepare_formulas(VcSet& set, FormulaVariables& variables, ConeOfInfluence& cone, const Vc& vc, double eps, Query& q,
                      bool whole = false) {
  solver::Context& ctx = *set.ctx;
  if (!vc.error.empty()) return;
  q.partial = false;
  const bool footprint = vc_shape(vc.kind) == VcShape::Disjoint || vc_shape(vc.kind) == VcShape::Contained;
  std::vector<FormulaId> parts;  // footprint VCs: what formula and proof conjoin besides the hypothesis
  switch (vc_shape(vc.kind)) {
    case VcShape::Implication: {
      // A combination's hypothesis holds every process's conjuncts; a goal reads one or two processes.
      const FormulaId linked = whole ? vc.hypothesis : cone.formula(ctx, vc.hypothesis, variables(vc.goal));
      q.partial = linked != vc.hypothesis;
      q.formula = ctx.vc(linked, vc.goal, eps);
      break;
    }
    case VcShape::Satisfiable: q.formula = ctx.loosen(vc.hypothesis, eps); break;  // within eps (SEMANTICS §5)
    case VcShape::Disjoint:
    case VcShape::Contained: {
      if (vc.in_a < 0 || vc.in_b < 0) break;
      parts = {vc.in_a, vc.in_b};
      if (vc_shape(vc.kind) == VcShape::Contained) {
        q.formula = ctx.conj({vc.hypothesis, vc.in_a, ctx.negate(vc.in_b)});
      } else if (!vc.touching) {
        q.formula = ctx.conj({vc.hypothesis, vc.in_a, vc.in_b});
      } else {
        // Touching footprints collide only where a point lies deeper than eps inside both (SEMANTICS
        // §5). Proof side: no point whose six neighbours at distance eps along the axes lie in both
        // (each in some piece); a point deeper than eps has its whole ball of radius eps, octahedron
        // included, in both, so this is weaker and its unsat proves the VC. Witness side: a cube of
        // half-side s > eps around the point inside one convex piece of each footprint (the cube holds
        // the ball of radius s), which is stronger.
        std::vector<FormulaId> fs{vc.hypothesis, vc.in_a, vc.in_b};
        for (int axis = 0; axis < 3; ++axis) {
          for (const double d : {-eps, eps}) {
            const SymPoint s = shifted(ctx, vc.point, axis, d);
            const auto a = set.model->inside(s, *vc.a);
            const auto b = set.model->inside(s, *vc.b);
            if (a && b) {
              fs.push_back(*a);
              fs.push_back(*b);
              parts.push_back(*a);
              parts.push_back(*b);
            }
          }
        }
        q.proof = ctx.conj(fs);
        const auto deep_a = deep_inside(set, vc.point, *vc.a, eps);
        const auto deep_b = deep_inside(set, vc.point, *vc.b, eps);
        if (deep_a && deep_b) {
          q.formula = ctx.conj({vc.hypothesis, vc.in_a, vc.in_b, *deep_a, *deep_b});
          parts.push_back(*deep_a);
          parts.push_back(*deep_b);
        }
      }
      if (q.proof < 0) q.proof = q.formula;
      break;
    }
  }
  if (footprint) {
    // The footprint formulas are conjunctions of the hypothesis and `parts` only (conj() adds no child
    // of its own, negate() keeps an atom's term): their variables from the parts, each known to the memo,
    // not from the flattened conjunction of every process's invariants that each VC builds anew. A
    // variable missed here would be fixed at one value by domain_of_variables: keep `parts` complete.
    for (const FormulaId part : parts) merge(q.variables, variables(part));
  } else {
    q.variables.clear();
    if (q.formula >= 0) q.variables = variables(q.formula);
    if (q.proof >= 0 && q.proof != q.formula) merge(q.variables, variables(q.proof));
  }
  if (!q.partial) merge(q.variables, variables(vc.hypothesis));
  merge(q.variables, q.shape_vars);
}

VcWitness witness_of(const solver::Context& ctx, const Query& q, const std::vector<double>& point) {
  VcWitness w;
  w.values = point;
  for (const int v : q.variables) {
    if (std::find(q.point_vars.begin(), q.point_vars.end(), v) != q.point_vars.end()) continue;
    w.state.emplace_back(ctx.variables()[static_cast<std::size_t>(v)].name, point[static_cast<std::size_t>(v)]);
  }
  if (q.point_vars.size() == 3) {
    w.point = Point3{point[static_cast<std::size_t>(q.point_vars[0])], point[static_cast<std::size_t>(q.point_vars[1])],
                     point[static_cast<std::size_t>(q.point_vars[2])]};
  }
  return w;
}

struct Bounds {
  Point3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  Point3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity()};
  void add(const Point3& p) {
    for (int i = 0; i < 3; ++i) {
      lo[static_cast<std::size_t>(i)] = std::min(lo[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(i)]);
      hi[static_cast<std::size_t>(i)] = std::max(hi[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(i)]);
    }
  }
};

Bounds bounds_of(const std::vector<ConvexPiece>& pieces) {
  Bounds b;
  for (const ConvexPiece& piece : pieces) {
    for (const Point3& p : piece.points) b.add(p);
  }
  return b;
}

class Decider {
 public:
  Decider(const VcSet& set, const DischargeOptions& options, SymFrame identity,
          std::optional<std::chrono::steady_clock::time_point> deadline)
      : ctx_(*set.ctx), options_(options), identity_(identity), deadline_(deadline) {}

  VcResult decide(const Vc& vc, const Query& q) const {
    const auto t0 = std::chrono::steady_clock::now();
    VcResult r;
    switch (vc_shape(vc.kind)) {
      case VcShape::Implication: r = implication(q); break;
      case VcShape::Satisfiable: r = satisfiable(q); break;
      case VcShape::Disjoint:
      case VcShape::Contained: r = footprint(vc, q); break;
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  // The time limit has passed (never without one).
  bool out_of_time() const { return deadline_ && std::chrono::steady_clock::now() >= *deadline_; }

 private:
  solver::Options solver_options() const {
    solver::Options o;
    o.max_boxes = options_.solver_boxes;
    o.eps = options_.eps;
    o.deadline = deadline_;
    return o;
  }

  VcResult implication(const Query& q) const {
    VcResult r;
    const solver::Result s = solver::solve(ctx_, q.formula, domain_of_variables(ctx_, q.variables), solver_options());
    r.boxes = s.stats.boxes;
    switch (s.verdict) {
      case solver::Verdict::Unsat:
        r.verdict = VcVerdict::Proved;
        r.how = "the negation is unsatisfiable (branch and prune, " + std::to_string(s.stats.boxes) + " boxes" +
                (q.partial ? ", under the hypothesis conjuncts that share variables with the goal)" : ")");
        break;
      case solver::Verdict::Sat:
        r.verdict = VcVerdict::Refuted;
        r.how = "a state satisfies the hypotheses and violates the goal (re-checked with interval arithmetic)";
        r.witness = witness_of(ctx_, q, s.witness.point);
        break;
      case solver::Verdict::Unknown:
        r.how = "undecided after " + std::to_string(s.stats.boxes) + " boxes (" + std::to_string(s.undecided) + " left)";
        break;
    }
    return r;
  }

  VcResult satisfiable(const Query& q) const {
    VcResult r;
    const solver::Result s = solver::solve(ctx_, q.formula, domain_of_variables(ctx_, q.variables), solver_options());
    r.boxes = s.stats.boxes;
    switch (s.verdict) {
      case solver::Verdict::Sat:
        r.verdict = VcVerdict::Proved;
        r.how = "satisfied within eps by a state re-checked with interval arithmetic";
        r.witness = witness_of(ctx_, q, s.witness.point);
        break;
      case solver::Verdict::Unsat:
        r.verdict = VcVerdict::Refuted;
        r.how = "the hypotheses contradict each other (proved unsatisfiable)";
        break;
      case solver::Verdict::Unknown:
        r.how = "undecided after " + std::to_string(s.stats.boxes) + " boxes";
        break;
    }
    return r;
  }

  // Whether the footprints are decided on `box`: separated (Disjoint) or a inside b (Contained).
  // nullopt: an enclosure could not be computed (a term undefined on the box).
  // The enclosures of both footprints over a box, kept by decided_on for split_variable.
  struct Enclosures {
    std::optional<std::vector<ConvexPiece>> a, b;
  };

  // `keep` (collisions): where the enclosures were computed but not separated, they are moved there.
  std::optional<bool> decided_on(const Vc& vc, const Box& box, std::string* error, Enclosures* keep = nullptr) const {
    if (vc_shape(vc.kind) == VcShape::Contained) return contained_on(*vc.a, *vc.b, box, error);
    auto a = outer_enclosure(ctx_, *vc.a, box, options_.enclosure, error);
    if (!a) return std::nullopt;
    auto b = outer_enclosure(ctx_, *vc.b, box, options_.enclosure, error);
    if (!b) return std::nullopt;
    auto undecided = [&] {
      if (keep != nullptr) {
        keep->a = std::move(a);
        keep->b = std::move(b);
      }
      return false;
    };
    if (!vc.touching) {
      // Against a ring, about its axis first (enclosure.h): a cart's heading and a turntable drop out.
      if (const auto about = about_ring_axis(vc, box)) {
        const bool apart = std::all_of(about->begin(), about->end(), [](const RingFramePieces& r) {
          for (const ConvexPiece& pa : r.part) {
            for (const ConvexPiece& pb : r.ring) {
              if (!separated(pa.points, pb.points, 0.0)) return false;
            }
          }
          return true;
        });
        if (apart) return true;
      }
      for (const ConvexPiece& pa : *a) {
        for (const ConvexPiece& pb : *b) {
          if (!separated(pa.points, pb.points, 0.0)) return undecided();
        }
      }
      return true;
    }
    // Touching (SEMANTICS §5): no point may lie deeper than eps inside both footprints, i.e. no ball of
    // radius > eps fits in their intersection. Every pair of pieces that is not disjoint must lie on the
    // two sides of a plane up to an overlap w_ij; the intersection is then covered by slabs of widths
    // w_ij, and a ball covered by slabs has a diameter of at most their total width (Bang's plank
    // theorem). So the overlaps may add up to 2 eps over all pairs, never eps per pair: a union's pieces
    // are not eroded one by one. One touching pair may overlap by 2 eps; k pairs by 2 eps / k each.
    const double budget = 2 * options_.eps;
    std::vector<std::pair<const ConvexPiece*, const ConvexPiece*>> touching;
    for (const ConvexPiece& pa : *a) {
      for (const ConvexPiece& pb : *b) {
        switch (classify(pa.points, pb.points, budget)) {
          case Separation::Disjoint: break;
          case Separation::Touching: touching.emplace_back(&pa, &pb); break;
          case Separation::Overlapping: return undecided();
        }
      }
    }
    if (touching.size() <= 1) return true;
    // Several: those at a positive exact distance need no share of the budget.
    std::vector<std::pair<const ConvexPiece*, const ConvexPiece*>> close;
    for (const auto& [pa, pb] : touching) {
      if (separate(pa->points, pb->points, 0.0).verdict != Separation::Disjoint) close.emplace_back(pa, pb);
    }
    if (close.size() <= 1) return true;
    const double share = budget / static_cast<double>(close.size()) * (1 - 1e-12);
    for (const auto& [pa, pb] : close) {
      if (!separated(pa->points, pb->points, share)) return undecided();
    }
    return true;
  }

  // The pieces of a collision VC's footprints about the axis of a ring, when one of them is a ring
  // (pieces_about_ring_axis); nullopt otherwise.
  std::optional<std::vector<RingFramePieces>> about_ring_axis(const Vc& vc, const Box& box) const {
    if (vc_shape(vc.kind) != VcShape::Disjoint) return std::nullopt;
    if (vc.b->kind == frontend::ShapeKind::Ring) return pieces_about_ring_axis(ctx_, *vc.a, *vc.b, box, options_.enclosure);
    if (vc.a->kind == frontend::ShapeKind::Ring) return pieces_about_ring_axis(ctx_, *vc.b, *vc.a, box, options_.enclosure);
    return std::nullopt;
  }

  // How undecided a box is about the ring's axis: the extents of the pieces there (what a split can make
  // small: the variables of the factors that turn about z barely enter them, so they are not split for
  // nothing); nullopt where that comparison does not apply.
  std::optional<double> extent_about_ring_axis(const Vc& vc, const Box& box) const {
    const auto about = about_ring_axis(vc, box);
    if (!about) return std::nullopt;
    double total = 0;
    for (const RingFramePieces& r : *about) {
      for (const auto* pieces : {&r.part, &r.ring}) {
        const Bounds b = bounds_of(*pieces);
        for (std::size_t i = 0; i < 3; ++i) total += b.hi[i] - b.lo[i];
      }
    }
    return total;
  }

  static bool same_frame(const SymFrame& a, const SymFrame& b) { return a.r == b.r && a.t == b.t; }

  // a inside b, part by part. A part of a written in the same frame as a part of b (the same terms) is
  // compared in that frame, where neither moves: containment there is containment in the world at every
  // state, and the enclosure loses nothing to the motion. Other parts are compared in the world.
  std::optional<bool> contained_on(const SymShape& a, const SymShape& b, const Box& box, std::string* error) const {
    const std::vector<const SymShape*> a_parts = union_parts(a), b_parts = union_parts(b);
    for (const SymShape* ap : a_parts) {
      bool inside = false;
      // A ball or ring of b first, in ap's own frame (enclosure.h): the rotations of ap's frame do not
      // blow up.
      for (const SymShape* bp : b_parts) {
        if (bp->kind == frontend::ShapeKind::Sphere) {
          inside = inside_ball_in_own_frame(ctx_, *ap, *bp, box, options_.enclosure).value_or(false);
        } else if (bp->kind == frontend::ShapeKind::Ring) {
          inside = inside_ring_in_own_frame(ctx_, *ap, *bp, box, options_.enclosure).value_or(false);
        }
        if (inside) break;
      }
      if (!inside && ap->kind != frontend::ShapeKind::Hull) {
        for (const SymShape* bp : b_parts) {
          if (bp->kind == frontend::ShapeKind::Hull || !same_frame(ap->frame, bp->frame)) continue;
          SymShape al = *ap, bl = *bp;
          al.frame = identity_;
          bl.frame = identity_;
          const auto in = enclosure_inside(ctx_, al, bl, box, options_.enclosure, error);
          if (!in) return std::nullopt;
          inside = *in;
          if (inside) break;
        }
      }
      if (!inside) {
        const auto in = enclosure_inside(ctx_, *ap, b, box, options_.enclosure, error);
        if (!in) return std::nullopt;
        inside = *in;
      }
      if (!inside) return false;
    }
    return true;
  }

  static bool splittable(const Interval& x) { return x.width() > 1e-9 * (1 + std::fabs(x.mid())); }

  // The widest variable among those the shapes read (nullopt when none can be split further).
  static std::optional<int> widest(const Box& box, const std::vector<int>& vars) {
    std::optional<int> best;
    double width = 0;
    for (const int v : vars) {
      const Interval& x = box[static_cast<std::size_t>(v)];
      if (splittable(x) && x.width() > width) {
        width = x.width();
        best = v;
      }
    }
    return best;
  }

  // How far the enclosures of a and b overlap along n (negative: separated along n).
  static double overlap_along(const std::vector<ConvexPiece>& a, const std::vector<ConvexPiece>& b, const Point3& n) {
    auto range = [&](const std::vector<ConvexPiece>& pieces) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const ConvexPiece& piece : pieces) {
        for (const Point3& p : piece.points) {
          const double d = n[0] * p[0] + n[1] * p[1] + n[2] * p[2];
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      }
      return std::pair{lo, hi};
    };
    const auto [alo, ahi] = range(a);
    const auto [blo, bhi] = range(b);
    return std::min(ahi - blo, bhi - alo);
  }

  // A measure of how undecided `box` is, to be made small by splitting: for collisions the overlap of
  // the enclosures along the direction that almost separates them (found once per box), for
  // containment the extent of the inner shape's enclosure. +inf when an enclosure fails.
  double undecidedness(const Vc& vc, const Box& box, const std::optional<Point3>& direction) const {
    return undecidedness(vc, box, direction, nullptr, nullptr);
  }

  // As above; `same_a` / `same_b` (when not null) are the enclosures of a / b on `box` already: the
  // caller knows that `box` differs from the box they were computed on only in variables the shape does
  // not read (the enclosure, a function of the shape's terms, is then the same).
  double undecidedness(const Vc& vc, const Box& box, const std::optional<Point3>& direction,
                       const std::vector<ConvexPiece>* same_a, const std::vector<ConvexPiece>* same_b) const {
    std::string ignored;
    if (vc_shape(vc.kind) == VcShape::Contained) {
      if (const auto excess = ball_excess(*vc.a, *vc.b, box)) return *excess;
    }
    if (vc_shape(vc.kind) == VcShape::Contained || !direction) {
      const auto bb = shape_bounds(ctx_, *vc.a, box, options_.enclosure, &ignored);
      if (!bb) return std::numeric_limits<double>::infinity();
      return ((*bb)[1][0] - (*bb)[0][0]) + ((*bb)[1][1] - (*bb)[0][1]) + ((*bb)[1][2] - (*bb)[0][2]);
    }
    std::optional<std::vector<ConvexPiece>> own_a, own_b;
    if (same_a == nullptr) {
      own_a = outer_points(ctx_, *vc.a, box, options_.enclosure, &ignored);
      if (!own_a) return std::numeric_limits<double>::infinity();
      same_a = &*own_a;
    }
    if (same_b == nullptr) {
      own_b = outer_points(ctx_, *vc.b, box, options_.enclosure, &ignored);
      if (!own_b) return std::numeric_limits<double>::infinity();
      same_b = &*own_b;
    }
    const std::vector<ConvexPiece>& a = *same_a;
    const std::vector<ConvexPiece>& b = *same_b;
    // The direction that separates best after the split counts, not the one chosen before it.
    double best = overlap_along(a, b, *direction);
    for (const Point3& n : separating_candidates(a, b)) best = std::min(best, overlap_along(a, b, n));
    return best;
  }

  // Containment in balls and rings compared in the inner parts' own frames (contained_on): the largest
  // excess over a's parts, each measured against its best ball or ring of b; nullopt when some part of a
  // has none (the world extent measures it then). A part that is inside counts -inf.
  std::optional<double> ball_excess(const SymShape& a, const SymShape& b, const Box& box) const {
    const std::vector<const SymShape*> a_parts = union_parts(a), b_parts = union_parts(b);
    double worst = -std::numeric_limits<double>::infinity();
    for (const SymShape* ap : a_parts) {
      std::optional<double> best;
      for (const SymShape* bp : b_parts) {
        std::optional<double> e;
        if (bp->kind == frontend::ShapeKind::Sphere) e = ball_excess_in_own_frame(ctx_, *ap, *bp, box, options_.enclosure);
        if (bp->kind == frontend::ShapeKind::Ring) e = ring_excess_in_own_frame(ctx_, *ap, *bp, box, options_.enclosure);
        if (e) best = best ? std::min(*best, *e) : *e;
      }
      if (!best) return std::nullopt;
      worst = std::max(worst, *best);
    }
    return worst;
  }

  // The coordinate axes and the direction between the centres of the two enclosures' bounding boxes.
  static std::vector<Point3> separating_candidates(const std::vector<ConvexPiece>& a, const std::vector<ConvexPiece>& b) {
    const Bounds ba = bounds_of(a), bb = bounds_of(b);
    std::vector<Point3> dirs{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    Point3 d{};
    double norm = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      d[i] = (bb.lo[i] + bb.hi[i] - ba.lo[i] - ba.hi[i]) / 2;
      norm += d[i] * d[i];
    }
    if (norm > 0) {
      for (double& x : d) x /= std::sqrt(norm);
      dirs.push_back(d);
    }
    return dirs;
  }

  // The variable whose split helps most: each candidate is fixed at its midpoint in turn, and the one
  // that leaves the box least undecided wins (so a turntable angle that cannot separate two footprints
  // stacked in z is not split just because its range is the widest). nullopt: nothing to split.
  // The variables each footprint reads (sorted), to know which enclosures a split leaves unchanged.
  struct ShapeReads {
    std::vector<int> a, b;
    static bool reads(const std::vector<int>& vars, int v) { return std::binary_search(vars.begin(), vars.end(), v); }
  };

  // The candidates to measure and, after measuring, the order in which they helped: `prior` (the
  // order found on the parent box) limits the measuring to its first kPriorTried candidates, the rest
  // keeping their places behind them. A choice, not a proof step: any split variable is sound.
  struct SplitOrder {
    std::vector<int> eval;  // measured, in this order
    std::vector<int> rest;  // not measured: after the measured ones in the ranking
  };
  static constexpr std::size_t kPriorTried = 3;

  static SplitOrder split_order(const std::vector<int>& candidates, const std::vector<int>* prior) {
    SplitOrder o;
    if (prior == nullptr) {
      o.eval = candidates;
      return o;
    }
    auto is_candidate = [&](int v) { return std::find(candidates.begin(), candidates.end(), v) != candidates.end(); };
    for (const int v : *prior) {
      if (!is_candidate(v)) continue;
      (o.eval.size() < kPriorTried ? o.eval : o.rest).push_back(v);
    }
    for (const int v : candidates) {
      if (std::find(prior->begin(), prior->end(), v) == prior->end()) o.eval.push_back(v);  // new to the ranking
    }
    return o;
  }

  // Among o.eval, the candidate of least measure (ties: the widest); `ranking` (when not null) gets o.eval
  // by increasing measure, then o.rest.
  template <class Measure>
  static std::optional<int> least_measure(const Box& box, const SplitOrder& o, Measure&& measure, std::vector<int>* ranking) {
    std::vector<std::pair<double, int>> scored;
    for (const int v : o.eval) scored.emplace_back(measure(v), v);
    auto width = [&](int v) { return box[static_cast<std::size_t>(v)].width(); };
    std::stable_sort(scored.begin(), scored.end(), [&](const auto& x, const auto& y) {
      return x.first < y.first || (x.first == y.first && width(x.second) > width(y.second));
    });
    if (ranking != nullptr) {
      ranking->clear();
      for (const auto& [m, v] : scored) ranking->push_back(v);
      ranking->insert(ranking->end(), o.rest.begin(), o.rest.end());
    }
    if (scored.empty() || !(scored[0].first < std::numeric_limits<double>::infinity())) return std::nullopt;
    return scored[0].second;
  }

  // `known`: the enclosures of a and b on `box` when decided_on computed them (else they are computed).
  // `prior` / `ranking`: see SplitOrder.
  std::optional<int> split_variable(const Vc& vc, const Box& box, const std::vector<int>& vars,
                                    const Enclosures* known = nullptr, const ShapeReads* reads = nullptr,
                                    const std::vector<int>* prior = nullptr, std::vector<int>* ranking = nullptr) const {
    std::vector<int> candidates;
    for (const int v : vars) {
      if (splittable(box[static_cast<std::size_t>(v)])) candidates.push_back(v);
    }
    if (ranking != nullptr) ranking->clear();
    if (candidates.size() <= 1) return candidates.empty() ? std::nullopt : std::optional<int>(candidates[0]);
    const SplitOrder order = split_order(candidates, prior);
    auto fixed_at_mid = [&](int v) {
      Box fixed = box;
      fixed[static_cast<std::size_t>(v)] = Interval::point(box[static_cast<std::size_t>(v)].mid());
      return fixed;
    };
    // Against a ring, the candidates are measured about its axis; where that measure does not apply
    // (infinite for every candidate), the general measure below chooses.
    if (!vc.touching && vc_shape(vc.kind) == VcShape::Disjoint &&
        (vc.a->kind == frontend::ShapeKind::Ring || vc.b->kind == frontend::ShapeKind::Ring)) {
      const auto best = least_measure(box, order, [&](int v) {
        return extent_about_ring_axis(vc, fixed_at_mid(v)).value_or(std::numeric_limits<double>::infinity());
      }, ranking);
      if (best) return best;
    }
    std::optional<Point3> direction;
    std::optional<std::vector<ConvexPiece>> own_a, own_b;
    const std::vector<ConvexPiece>* box_a = nullptr;
    const std::vector<ConvexPiece>* box_b = nullptr;
    if (vc_shape(vc.kind) == VcShape::Disjoint) {
      if (known != nullptr && known->a && known->b) {
        box_a = &*known->a;
        box_b = &*known->b;
      } else {
        std::string ignored;
        own_a = outer_points(ctx_, *vc.a, box, options_.enclosure, &ignored);
        own_b = outer_points(ctx_, *vc.b, box, options_.enclosure, &ignored);
        if (own_a && own_b) {
          box_a = &*own_a;
          box_b = &*own_b;
        }
      }
      if (box_a != nullptr && box_b != nullptr) {
        double best = std::numeric_limits<double>::infinity();
        for (const Point3& n : separating_candidates(*box_a, *box_b)) {
          const double o = overlap_along(*box_a, *box_b, n);
          if (o < best) {
            best = o;
            direction = n;
          }
        }
      }
    }
    // Containment measures a's enclosure only: a candidate a does not read leaves it as on the box.
    std::optional<double> unchanged_a;
    const auto best = least_measure(box, order, [&](int v) {
      const bool a_same = reads != nullptr && !ShapeReads::reads(reads->a, v);
      const bool b_same = reads != nullptr && !ShapeReads::reads(reads->b, v);
      if (direction && box_a != nullptr && box_b != nullptr) {
        return undecidedness(vc, fixed_at_mid(v), direction, a_same ? box_a : nullptr, b_same ? box_b : nullptr);
      }
      if (a_same && (vc_shape(vc.kind) == VcShape::Contained || !direction)) {
        if (!unchanged_a) unchanged_a = undecidedness(vc, box, direction);
        return *unchanged_a;
      }
      return undecidedness(vc, fixed_at_mid(v), direction);
    }, ranking);
    if (best) return best;
    if (ranking != nullptr) ranking->clear();
    return widest(box, candidates);
  }

  // The point's domain: where both footprints (Disjoint) or the first (Contained) can be over `box`,
  // from their enclosures (SEMANTICS §5: the point has no invented bounds). False when that set is
  // empty: no point of the formula lies over `box` (decided). An enclosure that fails (a term undefined
  // or unbounded on the box) leaves the domain as it is.
  bool restrict_point(const Vc& vc, const Query& q, const Box& box, Box& domain) const {
    std::string ignored;
    if (q.point_vars.size() != 3) return true;
    const auto a = outer_enclosure(ctx_, *vc.a, box, options_.enclosure, &ignored);
    if (!a) return true;
    Bounds bb = bounds_of(*a);
    if (vc_shape(vc.kind) == VcShape::Disjoint) {
      if (const auto b = outer_enclosure(ctx_, *vc.b, box, options_.enclosure, &ignored)) {
        const Bounds b2 = bounds_of(*b);
        for (std::size_t i = 0; i < 3; ++i) {
          bb.lo[i] = std::max(bb.lo[i], b2.lo[i]);
          bb.hi[i] = std::min(bb.hi[i], b2.hi[i]);
        }
      }
    }
    // The membership formulas read points up to 2 eps (touching: the cube's corners) beyond the point,
    // and round differently from the enclosures: a margin for both.
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(bb.lo[i] <= bb.hi[i])) return false;  // the enclosures share no point: nothing to find
      const double margin = 2 * options_.eps + 1e-12 + 1e-12 * std::max(std::fabs(bb.lo[i]), std::fabs(bb.hi[i]));
      Interval& x = domain[static_cast<std::size_t>(q.point_vars[i])];
      x = solver::intersect(x, Interval(solver::add_down(bb.lo[i], -margin), solver::add_up(bb.hi[i], margin)));
      if (x.is_empty()) return false;
    }
    return true;
  }

  std::string witness_how(const Vc& vc) const {
    if (vc_shape(vc.kind) == VcShape::Contained) {
      return "a point of the first footprint outside the second, re-checked with interval arithmetic";
    }
    return vc.touching ? "a point deeper than eps in both footprints (a cube of half-side > eps around it inside a "
                         "convex piece of each), re-checked with interval arithmetic"
                       : "a point in both footprints, re-checked with interval arithmetic";
  }

  // A witness near where the enclosures failed: a state in `box` that satisfies the hypothesis, then,
  // with the state fixed, a point (a search in three dimensions).
  // `scale`: the solver budgets are 2,000 boxes for the state and 20,000 for the point, divided by it.
  std::optional<VcWitness> witness_in(const Vc& vc, const Query& q, const Box& box, std::size_t& boxes,
                                      std::size_t scale = 1) const {
    solver::Options so = solver_options();
    so.max_boxes = 2000 / scale;
    const solver::Result state = solver::solve(ctx_, vc.hypothesis, box, so);
    boxes += state.stats.boxes;
    if (state.verdict != solver::Verdict::Sat) return std::nullopt;
    Box fixed = box;
    for (std::size_t i = 0; i < fixed.size(); ++i) fixed[i] = Interval::point(state.witness.point[i]);
    for (const int v : q.point_vars) fixed[static_cast<std::size_t>(v)] = ctx_.domain()[static_cast<std::size_t>(v)];
    if (!restrict_point(vc, q, fixed, fixed)) return std::nullopt;
    so.max_boxes = 20000 / scale;
    const solver::Result point = solver::solve(ctx_, q.formula, fixed, so);
    boxes += point.stats.boxes;
    if (point.verdict != solver::Verdict::Sat) return std::nullopt;
    return witness_of(ctx_, q, point.witness.point);
  }

  // A collision VC whose footprints are unions: the parts of a that are separated from every part of
  // b on a box (and those of b from every part of a) are separated on every box inside it, for every
  // state of the box is a state of the larger one. The halves of that box then search the VC without
  // them: the same question on the parts left (a part is one convex piece of the enclosure, the same
  // piece on every box; a footprint with ring or sector parts, several pieces each, keeps all its parts,
  // and touching pairs, whose overlaps share one budget, are never dropped). Only the proof search reads
  // it; witnesses are the whole VC's.
  struct Reduced {
    Vc vc;  // kind, touching, id and the footprints left (nothing else is read)
    ShapeReads reads;
    std::vector<int> shape_vars;
  };

  static bool one_piece_each(const SymShape& s) {
    const std::vector<const SymShape*> parts = union_parts(s);
    return std::none_of(parts.begin(), parts.end(), [](const SymShape* p) {
      return p->kind == frontend::ShapeKind::Ring || p->kind == frontend::ShapeKind::Sector;
    });
  }

  // The parts separated from everything on `box` dropped, from the enclosures decided_on kept there
  // (one piece per part, in union_parts' order; the pieces of the parts left stay in `kept`); null when no
  // part can be dropped.
  std::shared_ptr<const Reduced> reduce(const Vc& vc, Enclosures& kept) const {
    if (vc_shape(vc.kind) != VcShape::Disjoint || vc.touching || !kept.a || !kept.b) return nullptr;
    const std::vector<const SymShape*> pa = union_parts(*vc.a), pb = union_parts(*vc.b);
    // A side's parts can be dropped when each is one piece (piece i is part i); the pieces of the
    // other side are tested as they come, whatever parts they belong to.
    const bool a_parts = pa.size() > 1 && kept.a->size() == pa.size() && one_piece_each(*vc.a);
    const bool b_parts = pb.size() > 1 && kept.b->size() == pb.size() && one_piece_each(*vc.b);
    if (!a_parts && !b_parts) return nullptr;
    std::vector<char> a_needed(kept.a->size(), a_parts ? 0 : 1), b_needed(kept.b->size(), b_parts ? 0 : 1);
    for (std::size_t i = 0; i < kept.a->size(); ++i) {
      for (std::size_t j = 0; j < kept.b->size(); ++j) {
        if (a_needed[i] && b_needed[j]) continue;  // both kept already: the pair changes nothing
        if (!separated((*kept.a)[i].points, (*kept.b)[j].points, 0.0)) a_needed[i] = b_needed[j] = 1;
      }
    }
    const auto kept_a = static_cast<std::size_t>(std::count(a_needed.begin(), a_needed.end(), 1));
    const auto kept_b = static_cast<std::size_t>(std::count(b_needed.begin(), b_needed.end(), 1));
    if (kept_a == a_needed.size() && kept_b == b_needed.size()) return nullptr;
    if (kept_a == 0 || kept_b == 0) return nullptr;  // all separated: decided_on would have said so
    auto left = [](const std::vector<const SymShape*>& parts, const std::vector<char>& needed) {
      SymShape u;
      u.kind = frontend::ShapeKind::Union;
      for (std::size_t i = 0; i < parts.size(); ++i) {
        if (needed[i]) u.parts.push_back(*parts[i]);
      }
      if (u.parts.size() == 1) return SymShape(u.parts[0]);
      return u;
    };
    auto keep_needed = [](std::vector<ConvexPiece>& pieces, const std::vector<char>& needed) {
      std::size_t k = 0;
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        if (needed[i]) pieces[k++] = std::move(pieces[i]);
      }
      pieces.resize(k);
    };
    keep_needed(*kept.a, a_needed);
    keep_needed(*kept.b, b_needed);
    auto r = std::make_shared<Reduced>();
    r->vc.id = vc.id;
    r->vc.kind = vc.kind;
    r->vc.touching = vc.touching;
    r->vc.a = a_parts ? left(pa, a_needed) : *vc.a;
    r->vc.b = b_parts ? left(pb, b_needed) : *vc.b;
    r->reads.a = shape_variables(ctx_, *r->vc.a);
    r->reads.b = shape_variables(ctx_, *r->vc.b);
    std::set_union(r->reads.a.begin(), r->reads.a.end(), r->reads.b.begin(), r->reads.b.end(),
                   std::back_inserter(r->shape_vars));
    return r;
  }

  // A box of the footprint search and, once examined, what happens to it there.
  struct Pending {
    enum Outcome { Gone, Decided, Split, Stuck };
    Box box;         // as split off its parent (what the budget's cut leaves as stuck)
    Box contracted;  // examined and not Gone: the box contracted with the hypothesis
    bool examined = false;
    Outcome outcome = Gone;
    int split = -1;     // Split: the variable
    std::shared_ptr<const std::vector<int>> ranking;  // Split, all candidates measured: their order
    std::string error;  // an enclosure's failure on the box (the search reports the last one)
    std::unique_ptr<Pending> lo, hi;  // Split: the two halves, when examined ahead as well
    std::shared_ptr<const Reduced> reduced;  // null: the VC's own footprints (see Reduced)
    // The split order found on the parent when it measured every candidate (null: measure them all
    // here), so that the levels alternate between measuring all candidates and the best few.
    std::shared_ptr<const std::vector<int>> prior;
  };

  // The two halves of a box that splits.
  static void halves(Pending& p) {
    p.lo = std::make_unique<Pending>();
    p.hi = std::make_unique<Pending>();
    p.lo->box = p.contracted;
    p.hi->box = std::move(p.contracted);
    p.lo->reduced = p.reduced;
    p.hi->reduced = p.reduced;
    p.lo->prior = p.ranking;
    p.hi->prior = p.ranking;
    const std::size_t v = static_cast<std::size_t>(p.split);
    const double m = p.hi->box[v].mid();
    p.lo->box[v].hi = m;
    p.hi->box[v].lo = m;
  }

  // One step of the footprint search on one box; reads only the context (safe in parallel).
  // `depth` > 0: the halves of a box that splits are examined too (down to that many levels), so that a
  // task is large enough to be worth running in parallel; every half is taken by the search later, unless
  // a budget stops it first.
  // `hypothesis`: q.box_hypothesis, prepared once for the search.
  void examine(const Vc& whole, const Query& q, const solver::PreparedFormula& hypothesis, const ShapeReads& whole_reads,
               Pending& p, int depth) const {
    p.examined = true;
    p.contracted = p.box;
    if (!solver::contract(ctx_, hypothesis, p.contracted, solver_options())) {
      p.outcome = Pending::Gone;
      p.contracted = Box();
      return;
    }
    const Vc& searched = p.reduced ? p.reduced->vc : whole;  // what this box searches
    Enclosures kept;
    const auto ok = decided_on(searched, p.contracted, &p.error, &kept);
    if (ok && *ok) {
      p.outcome = Pending::Decided;
      p.contracted = Box();
      return;
    }
    if (ok) {
      if (auto fewer = reduce(searched, kept)) p.reduced = std::move(fewer);  // this box's split and its halves
    }
    const Vc& vc = p.reduced ? p.reduced->vc : whole;
    const ShapeReads& reads = p.reduced ? p.reduced->reads : whole_reads;
    // A box that measured every candidate passes their order to its halves (SplitOrder); one that used
    // its parent's order does not, so that its halves measure them all again.
    std::vector<int> ranking;
    const auto v = split_variable(vc, p.contracted, p.reduced ? p.reduced->shape_vars : q.shape_vars, &kept, &reads,
                                  p.prior.get(), p.prior ? nullptr : &ranking);
    if (!ranking.empty()) p.ranking = std::make_shared<const std::vector<int>>(std::move(ranking));
    p.outcome = v ? Pending::Split : Pending::Stuck;
    if (!v) return;
    p.split = *v;
    if (depth <= 0) return;
    halves(p);
    examine(whole, q, hypothesis, whole_reads, *p.lo, depth - 1);
    examine(whole, q, hypothesis, whole_reads, *p.hi, depth - 1);
  }

  static constexpr int kAhead = 3;  // levels examined ahead per parallel task (up to 15 boxes)
  static constexpr std::size_t kSequentialFirst = 64;  // boxes examined one by one before that
  static constexpr std::size_t kAheadAnyway = 1024;     // ... and from here on even with stuck boxes
  static constexpr std::size_t kProbeStreak = 16;       // see `streak` in footprint()
  static constexpr std::size_t kProbeBudgetScale = 10;

  VcResult footprint(const Vc& vc, const Query& q) const {
    VcResult r;
    const solver::Options so = solver_options();
    Box root = domain_of_variables(ctx_, q.variables);
    if (!solver::contract(ctx_, q.box_hypothesis, root, so)) {
      r.verdict = VcVerdict::Proved;
      r.how = "vacuous: no state satisfies the hypotheses (proved unsatisfiable)";
      return r;
    }
    std::string error;
    // A depth-first search over state boxes. What happens to a box (contracted away, decided, split on a
    // variable, stuck) depends on the box alone, so the boxes near the top of the stack are examined in
    // parallel ahead of their turn; they are then taken in exactly the sequential order, so the boxes
    // counted, the budget's cut and the stuck boxes are those of a sequential search.
    ShapeReads reads;
    reads.a = shape_variables(ctx_, *vc.a);
    reads.b = shape_variables(ctx_, *vc.b);
    const std::shared_ptr<const solver::PreparedFormula> hypothesis = solver::prepare_formula(ctx_, q.box_hypothesis);
    std::vector<Pending> work(1);
    work[0].box = root;  // root is read again by the last resort
    std::vector<Box> stuck;  // undecided boxes that cannot be split further (or left by the budget)
    std::size_t unsplittable = 0;  // stuck[0, unsplittable) could not be split; the rest were left unexamined
    std::size_t enclosure_boxes = 0;
    // Boxes split one after the other with none decided between them: the search is heading down to a
    // corner where the enclosures cannot decide, as it does towards a violation (Fetch's arm outside its
    // half-ball at the joints' limits takes some 30 halvings per variable to get there). At kProbeStreak
    // such boxes in a row, and at each doubling of that, the witness search looks in the box at hand
    // on a small budget; a witness found there refutes the VC as the stuck boxes' would.
    std::size_t streak = 0, probe_at = kProbeStreak, probe_boxes = 0;
    const std::size_t lookahead = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
    std::vector<Pending*> batch;
    while (!work.empty()) {
      if (enclosure_boxes >= options_.enclosure_boxes) {
        for (Pending& b : work) stuck.push_back(std::move(b.box));
        break;
      }
      if (enclosure_boxes % 16 == 0 && out_of_time()) {
        r.boxes = enclosure_boxes;
        r.how = "not decided: the time limit was reached after " + std::to_string(enclosure_boxes) + " state boxes";
        return r;
      }
      // Ahead of time only in a long search that has met no stuck box, or a very long one: a search that
      // stops at its eighth stuck box (a refuted VC, often after a few dozen boxes) would waste what it
      // examined ahead; past kAheadAnyway boxes that waste (at most one batch) is small beside the search.
      const bool ahead = enclosure_boxes >= kSequentialFirst && (stuck.empty() || enclosure_boxes >= kAheadAnyway);
      if (!work.back().examined && !ahead) {
        examine(vc, q, *hypothesis, reads, work.back(), 0);
      } else if (!work.back().examined) {
        batch.clear();
        const std::size_t left = options_.enclosure_boxes - enclosure_boxes;
        for (std::size_t k = work.size(); k-- > 0 && batch.size() < std::min(lookahead, left);) {
          if (!work[k].examined) batch.push_back(&work[k]);
        }
        tbb::parallel_for(std::size_t{0}, batch.size(), [&](std::size_t k) { examine(vc, q, *hypothesis, reads, *batch[k], kAhead); });
      }
      Pending item = std::move(work.back());
      work.pop_back();
      ++enclosure_boxes;
      if (!item.error.empty()) error = item.error;
      if (item.outcome == Pending::Gone || item.outcome == Pending::Decided) {
        streak = 0;
        probe_at = kProbeStreak;
        continue;
      }
      if (item.outcome == Pending::Stuck) {
        stuck.push_back(std::move(item.contracted));
        unsplittable = stuck.size();
        if (stuck.size() >= 8) {
          for (Pending& b : work) stuck.push_back(std::move(b.box));
          break;
        }
        continue;
      }
      if (++streak == probe_at && q.formula >= 0) {
        probe_at *= 2;
        Box at = item.contracted;  // halves() moved it when the box was examined ahead: their hull
        if (item.lo) {
          at = item.hi->box;
          const auto v = static_cast<std::size_t>(item.split);
          at[v].lo = item.lo->box[v].lo;
        }
        if (auto w = witness_in(vc, q, at, probe_boxes, kProbeBudgetScale)) {
          r.boxes = enclosure_boxes + probe_boxes;
          r.verdict = VcVerdict::Refuted;
          r.how = witness_how(vc);
          r.witness = std::move(*w);
          return r;
        }
      }
      if (!item.lo) halves(item);
      work.push_back(std::move(*item.hi));
      work.push_back(std::move(*item.lo));
    }
    r.boxes = enclosure_boxes + probe_boxes;
    if (stuck.empty()) {
      r.verdict = VcVerdict::Proved;
      r.how = vc_shape(vc.kind) == VcShape::Contained
                  ? "inside the other footprint on " + std::to_string(enclosure_boxes) + " state boxes (interval enclosures)"
                  : "polytope enclosures separated exactly on " + std::to_string(enclosure_boxes) + " state boxes";
      return r;
    }
    if (q.formula < 0 && q.proof < 0) {
      r.how = "undecided by the enclosures after " + std::to_string(enclosure_boxes) + " boxes; a hull has no membership formula";
      return r;
    }
    if (out_of_time()) {
      r.how = "not decided: the time limit was reached after " + std::to_string(enclosure_boxes) + " state boxes";
      return r;
    }
    // Witness candidates: the boxes that could not be split (tiny, where the enclosures are all but exact:
    // a violation is likeliest there), then the boxes left by the budget or by the eighth stuck box; in
    // each group those whose enclosures overlap most first, where a point deep in both footprints (or far
    // outside the outer one) is likeliest. (Large boxes first sent the witness search to the states a
    // box's first solution happens to be, far from the stuck corners of Fetch's inv-containment VCs.)
    std::optional<Point3> up = Point3{0, 0, 1};
    std::vector<std::tuple<bool, double, std::size_t>> order;
    for (std::size_t k = 0; k < stuck.size() && k < 64; ++k) {
      order.emplace_back(k >= unsplittable,
                         -undecidedness(vc, stuck[k], vc_shape(vc.kind) == VcShape::Disjoint ? up : std::nullopt), k);
    }
    std::sort(order.begin(), order.end());
    for (std::size_t k = 0; k < order.size() && k < 12 && q.formula >= 0; ++k) {
      if (auto w = witness_in(vc, q, stuck[std::get<2>(order[k])], r.boxes)) {
        r.verdict = VcVerdict::Refuted;
        r.how = witness_how(vc);
        r.witness = std::move(*w);
        return r;
      }
    }
    // Last resort: the whole question to the solver (a proof or a witness anywhere), on a small budget:
    // where the enclosures failed, branch and prune over state and point rarely succeeds.
    Box domain = domain_of_variables(ctx_, q.variables);
    if (!restrict_point(vc, q, root, domain)) {
      r.verdict = VcVerdict::Proved;
      r.how = "the footprints' enclosures over the states share no point";
      return r;
    }
    solver::Options last = so;
    last.max_boxes = std::min<std::size_t>(so.max_boxes, 10000);
    const solver::Result s = solver::solve(ctx_, q.proof, domain, last);
    r.boxes += s.stats.boxes;
    switch (s.verdict) {
      case solver::Verdict::Sat: {
        // A point of the proof formula; for touching footprints only the witness formula refutes.
        std::vector<double> point = s.witness.point;
        bool found = q.formula == q.proof;
        if (!found && q.formula >= 0) {
          found = solver::check_witness(ctx_, q.formula, point, options_.eps);
          if (!found) {
            const solver::Result w = solver::solve(ctx_, q.formula, domain, last);
            r.boxes += w.stats.boxes;
            found = w.verdict == solver::Verdict::Sat;
            if (found) point = w.witness.point;
          }
        }
        if (!found) {
          r.how = "undecided: " + std::to_string(stuck.size()) + " state boxes left by the enclosures; points lie "
                  "within eps of both footprints' boundaries, none found deeper than eps in both";
          break;
        }
        r.verdict = VcVerdict::Refuted;
        r.how = witness_how(vc);
        r.witness = witness_of(ctx_, q, point);
        break;
      }
      case solver::Verdict::Unsat:
        r.verdict = VcVerdict::Proved;
        r.how = "enclosures undecided on some boxes; the solver proved the footprint formula unsatisfiable";
        break;
      case solver::Verdict::Unknown:
        r.how = "undecided: " + std::to_string(stuck.size()) + " state boxes left by the enclosures after " +
                std::to_string(enclosure_boxes) + " boxes, no witness found, the solver undecided after " +
                std::to_string(s.stats.boxes) + " boxes" + (error.empty() ? "" : " (" + error + ")");
        break;
    }
    return r;
  }

  const solver::Context& ctx_;
  const DischargeOptions& options_;
  SymFrame identity_;  // the world frame as constant terms
  std::optional<std::chrono::steady_clock::time_point> deadline_;  // the time limit (none: no limit)
};

// Whether a and b are the same shape term for term (terms are interned, so the same expression at the
// same state gives the same ids): then a lies inside b at every state.
bool same_shape(const SymShape& a, const SymShape& b) {
  if (a.kind != b.kind || a.frame.r != b.frame.r || a.frame.t != b.frame.t || a.scalars != b.scalars) return false;
  if (a.points.size() != b.points.size() || a.parts.size() != b.parts.size()) return false;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (a.points[i].c != b.points[i].c) return false;
  for (std::size_t i = 0; i < a.parts.size(); ++i)
    if (!same_shape(a.parts[i], b.parts[i])) return false;
  return true;
}

// A witness that reads a variable standing for an unknown motion argument (VcSet::unknown_values) shows
// the VC false for some argument value, perhaps not the real one: the verdict it supports is unknown.
void demote_unknown_argument_witness(const VcSet& set, const Vc& vc, const Query& q, VcResult& r) {
  const bool witness_verdict = vc_shape(vc.kind) == VcShape::Satisfiable ? r.verdict == VcVerdict::Proved
                                                                          : r.verdict == VcVerdict::Refuted;
  if (!witness_verdict) return;
  std::vector<std::string> names;
  for (const int v : q.variables) {
    if (std::find(set.unknown_values.begin(), set.unknown_values.end(), v) != set.unknown_values.end())
      names.push_back(set.ctx->variables()[static_cast<std::size_t>(v)].name);
  }
  if (names.empty()) return;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  r.verdict = VcVerdict::Unknown;
  r.how = "a witness exists only for chosen values of motion arguments the checker does not know (" + list +
          "): " + r.how;
}

}  // namespace

std::vector<VcResult> discharge(VcSet& set, const DischargeOptions& options) {
  Analysis analysis(*set.ctx);
  return discharge(set, options, analysis);
}

std::vector<VcResult> discharge(VcSet& set, const DischargeOptions& options, Analysis& analysis) {
  std::vector<Query> queries;
  queries.reserve(set.vcs.size());
  FormulaVariables& variables = analysis.variables;
  ConeOfInfluence& cone = analysis.cone;
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (options.time_limit_seconds > 0)
    deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(options.time_limit_seconds));
  for (const Vc& vc : set.vcs) {
    queries.push_back(prepare_shapes(set, cone, vc));
    prepare_formulas(set, variables, cone, vc, options.eps, queries.back());
  }
  const Decider decider(set, options, world_frame(*set.ctx), deadline);
  std::vector<VcResult> results(set.vcs.size());
  std::vector<char> retry(set.vcs.size(), 0);
  std::mutex progress;
  std::size_t done = 0;
  // The VCs that are another's up to renaming (Vc::same_as) go second: a proof is copied.
  std::vector<std::size_t> first, second;
  for (std::size_t i = 0; i < set.vcs.size(); ++i) (set.vcs[i].same_as ? second : first).push_back(i);
  const auto decide_one = [&](std::size_t i) {
    const Vc& vc = set.vcs[i];
    if (vc.same_as && *vc.same_as < results.size() && results[*vc.same_as].verdict == VcVerdict::Proved) {
      const VcResult& rep = results[*vc.same_as];
      results[i].verdict = VcVerdict::Proved;
      results[i].vacuous = rep.vacuous;
      results[i].how = "as " + set.vcs[*vc.same_as].id + " (the same type with the same parameters, in its own frame): " + rep.how;
    } else if (decider.out_of_time()) {
      results[i].verdict = VcVerdict::Unknown;
      results[i].how = "not decided: the time limit was reached before this VC was started";
    } else if (!vc.error.empty()) {
      results[i].verdict = VcVerdict::Unknown;
      results[i].how = "could not be generated: " + vc.error;
    } else if (vc_shape(vc.kind) == VcShape::Contained && vc.a && vc.b && same_shape(*vc.a, *vc.b)) {
      results[i].verdict = VcVerdict::Proved;
      results[i].how = "the two footprints are the same shape";
    } else {
      results[i] = decider.decide(vc, queries[i]);
      if (queries[i].partial && results[i].verdict != VcVerdict::Proved) {
        retry[i] = 1;  // asked again with the whole hypothesis (below), and reported then
        return;
      }
      demote_unknown_argument_witness(set, vc, queries[i], results[i]);
    }
    if (options.on_done) {
      const std::lock_guard<std::mutex> lock(progress);
      options.on_done(set.vcs[i], results[i], ++done, set.vcs.size());
    }
  };
  // The footprint VCs that read the most state variables first (a guess of the longest: their searches
  // split in more dimensions), then the rest; each thread takes the next VC of that list when it is free,
  // so a long VC does not start last, behind a share of small ones given to its thread in advance.
  std::stable_sort(first.begin(), first.end(), [&](std::size_t x, std::size_t y) {
    return queries[x].shape_vars.size() > queries[y].shape_vars.size();
  });
  std::vector<std::size_t> again;
  const auto run = [&] {
    for (const std::vector<std::size_t>* group : {&first, &second, &again}) {
      if (group == &again) {
        // The implication VCs that their goal's cone of influence did not prove, with the whole
        // hypothesis now (building formulas: one thread).
        for (std::size_t i = 0; i < set.vcs.size(); ++i) {
          if (!retry[i]) continue;
          prepare_formulas(set, variables, cone, set.vcs[i], options.eps, queries[i], true);
          again.push_back(i);
        }
      }
      std::atomic<std::size_t> next{0};
      const auto workers = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
      tbb::parallel_for(std::size_t{0}, workers, [&](std::size_t) {
        for (std::size_t k = next++; k < group->size(); k = next++) decide_one((*group)[k]);
      }, tbb::simple_partitioner());
    }
  };
  if (options.jobs > 0) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, options.jobs);
    run();
  } else {
    run();
  }
  return results;
}

}  // namespace pgcd::geometry
