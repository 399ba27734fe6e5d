// Soundness of `pgcd-mc --collisions` by random sampling: for every VC of the paper's models
// that the tool proves, random states satisfying its hypotheses never violate it.
//   footprint (disjoint) VCs: a point sampled in one footprint is never in the other (touching pairs:
//     never in both together with its six neighbours at distance kTouchDelta along the axes);
//   containment VCs: a point sampled in the first footprint is never outside the second (beyond
//     kContainTol on the inequality atoms);
//   implication VCs: a state satisfying the hypothesis never violates the goal beyond eps.
// Satisfiability VCs (inv-sat, post-sat) are not sampled: they are proved by a re-checked witness.
//
// What one sample is. Footprint and containment VCs: one (state, point) pair -- a state accepted by the
// hypothesis and a point sampled in a footprint at that state and tested against the other footprint.
// Each footprint VC gets kSamplesPerVc = 10^5 samples (the requirement): normally kStates = 1000
// states x kPointsPerState = 100 points; disjoint VCs sample half the points in a (tested against b) and
// half in b (tested against a). Implication VCs: one sample is one accepted state; 10^5 when uniform
// sampling works, 10^4 when the hypothesis needs the sequential sampler (below; ~0.15 ms per state).
// When only the slow sequential sampler works (~0.1 s per state on the largest hypotheses), a footprint
// VC gets kSlowStates = 20 states x 5000 points (still 10^5 samples) and an implication VC 50 states. The
// sanitizer build uses 1/100 of every budget. The summary table says how many VCs took which path.
//
// States. The domain is restricted to the variables that the VC's formulas and shapes read (every other
// variable fixed, like the discharge does), contracted by the hypothesis (solver::contract; an empty box
// makes the VC vacuous: counted, not sampled). States are drawn uniformly in the contracted box and
// accepted when the hypothesis holds in doubles (equalities within 1e-9). When uniform sampling accepts
// too few (equalities between free variables, thin sets), states are drawn sequentially instead: each
// variable in turn (random order) is fixed at a uniform value of its interval in the box contracted by the
// hypothesis with the earlier variables fixed (so equalities pin the later variables). The first such
// draw tells the variables that were pinned from the free ones; later draws fix the free ones uniformly
// and contract once for the pinned ones (fast), falling back to the variable-by-variable draw (slow) when
// that is rarely accepted. VCs whose hypothesis could not be sampled either way are counted and printed,
// never silently ignored.
//
// Points. A point of footprint a at a state is rejection-sampled in the bounding box of a's outer
// enclosure at that state (enclosure.h, on the degenerate box of the state), accepted when the membership
// formula in_a holds in doubles.
//
// Every candidate violation is printed with the VC id, the state and the point, together with the
// interval re-check of the formulas at that point (solver::evaluate on the degenerate box), and fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "collisions_support.h"
#include "model_test_support.h"
#include "pgcd/checker/check.h"
#include "pgcd/geometry/collisions.h"
#include "pgcd/geometry/enclosure.h"
#include "pgcd/solver/solver.h"
#include "sampling_support.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PGCD_SAMPLING_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define PGCD_SAMPLING_SANITIZED 1
#endif
#endif

namespace pgcd::geometry {
namespace {

using solver::Box;
using solver::FormulaId;
using solver::Interval;
using testing::FastEvaluator;
using testing::Tolerance;

#ifdef PGCD_SAMPLING_SANITIZED
constexpr std::size_t kScale = 100;
#else
constexpr std::size_t kScale = 1;
#endif
constexpr std::size_t kSamplesPerVc = 100000 / kScale;
constexpr std::size_t kPointsPerState = 100;
constexpr std::size_t kStates = kSamplesPerVc / kPointsPerState;  // per footprint VC
constexpr std::size_t kImplicationSamples = 100000 / kScale;      // accepted states per implication VC
// Implication VCs whose hypothesis needs the sequential sampler (one HC4 contraction per state, ~0.15 ms)
// get 10^4 states: at 10^5 each such VC would take ~15 s, several minutes per model.
constexpr std::size_t kSequentialImplicationSamples = 10000 / kScale;
// When even the partitioned draws fail and every state needs one contraction per variable (~0.1 s per
// state on the largest hypotheses), a footprint VC gets kSlowStates states x kSamplesPerVc / kSlowStates
// points, and an implication VC kSlowImplicationStates states.
constexpr std::size_t kSlowStates = std::max<std::size_t>(1, 20 / kScale);
constexpr std::size_t kSlowImplicationStates = std::max<std::size_t>(1, 50 / kScale);
constexpr std::size_t kPointAttempts = 400;        // rejection attempts per point
constexpr std::size_t kUniformProbe = 2000;        // uniform attempts before judging the acceptance rate
constexpr double kUniformMinRate = 0.02;           // below this the sequential sampler takes over
constexpr std::size_t kSequentialMaxFailures = 200;  // sequential attempts without any acceptance
constexpr std::size_t kFastProbe = 500;      // fast (partitioned) draws before judging their acceptance
constexpr double kFastMinRate = 0.05;
constexpr double kEqTol = 1e-9;      // hypothesis equalities
constexpr double kContainTol = 1e-12;  // containment: b's inequality atoms may exceed 0 by this much
constexpr double kGoalEps = 1e-9;    // implication goals: equalities and inequalities within eps
constexpr double kTouchDelta = 1e-6;

std::string model_path(const std::string& name) {
  return (frontend::testing::source_root() / "models" / (name + ".pgcdm")).string();
}

using testing::run_collisions;

// ---------------------------------------------------------------- one VC

enum class Outcome { Sampled, Vacuous, Unsampleable, NoMembership, Skipped };

struct VcStats {
  Outcome outcome = Outcome::Skipped;
  VcShape shape = VcShape::Implication;
  std::size_t attempts = 0;   // states drawn
  std::size_t accepted = 0;   // states accepted by the hypothesis
  bool sequential = false;    // the sequential sampler was used
  bool slow = false;          // ... and only its slow form (one contraction per variable) worked
  std::size_t points = 0;     // points sampled in a footprint and tested (footprint VCs)
  std::size_t missed_points = 0;  // points not found within kPointAttempts
  std::size_t enclosure_failures = 0;  // states at which an enclosure could not be computed
  std::size_t samples = 0;    // see the header comment
  std::vector<std::string> violations;
  std::size_t terms = 0;      // terms of the hypothesis
  double seconds = 0;
};

std::uint64_t seed_of(const std::string& id) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : id) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

class VcSampler {
 public:
  VcSampler(const solver::Context& ctx, const Vc& vc, const EnclosureOptions& enclosure)
      : ctx_(ctx), vc_(vc), enclosure_(enclosure), rng_(seed_of(vc.id)) {}

  VcStats run() {
    const auto t0 = std::chrono::steady_clock::now();
    stats_.shape = vc_shape(vc_.kind);
    sample();
    stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(stats_);
  }

 private:
  void sample() {
    const VcShape shape = stats_.shape;
    if (shape == VcShape::Satisfiable) return;
    const bool footprint = shape == VcShape::Disjoint || shape == VcShape::Contained;
    if (footprint && (vc_.in_a < 0 || vc_.in_b < 0 || !vc_.a || !vc_.b)) {
      stats_.outcome = Outcome::NoMembership;
      return;
    }
    for (const solver::TermId t : vc_.point.c) {
      if (footprint) point_vars_.push_back(ctx_.term(t).n);
    }
    std::vector<FormulaId> roots{vc_.hypothesis};
    if (shape == VcShape::Implication) roots.push_back(vc_.goal);
    if (footprint) {
      roots.push_back(vc_.in_a);
      roots.push_back(vc_.in_b);
    }
    hyp_ = std::make_unique<FastEvaluator>(ctx_, std::vector<FormulaId>{vc_.hypothesis}, std::vector<int>{});
    eval_ = std::make_unique<FastEvaluator>(ctx_, roots, point_vars_);
    stats_.terms = hyp_->state_terms();
    // The variables the VC reads: its formulas and its shapes.
    std::vector<int> vars = eval_->variables();
    if (footprint) {
      for (const SymShape* s : {&*vc_.a, &*vc_.b}) {
        const std::vector<int> more = shape_variables(ctx_, *s);
        vars.insert(vars.end(), more.begin(), more.end());
      }
    }
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    for (const int v : vars) {
      if (std::find(point_vars_.begin(), point_vars_.end(), v) == point_vars_.end()) state_vars_.push_back(v);
    }
    box_ = ctx_.domain();
    values_.assign(box_.size(), 0.0);
    std::vector<char> keep(box_.size(), 0);
    for (const int v : vars) keep[static_cast<std::size_t>(v)] = 1;
    for (std::size_t i = 0; i < box_.size(); ++i) {
      if (keep[i]) continue;
      const double m = box_[i].contains(0.0) ? 0.0 : box_[i].mid();
      box_[i] = Interval::point(m);
    }
    if (!solver::contract(ctx_, vc_.hypothesis, box_)) {
      stats_.outcome = Outcome::Vacuous;
      return;
    }
    for (std::size_t i = 0; i < box_.size(); ++i) values_[i] = clamp_mid(box_[i]);

    const auto more = [&] {
      if (footprint) return stats_.points < kSamplesPerVc && stats_.accepted < 2 * kStates;
      return stats_.accepted < (stats_.slow ? kSlowImplicationStates : stats_.sequential ? kSequentialImplicationSamples : kImplicationSamples);
    };
    while (more()) {
      if (!next_state()) break;
      ++stats_.accepted;
      if (shape == VcShape::Implication) check_goal();
      else check_points();
    }
    stats_.samples = footprint ? stats_.points : stats_.accepted;
    stats_.outcome = stats_.accepted == 0 ? Outcome::Unsampleable : Outcome::Sampled;
  }

  static double clamp_mid(const Interval& i) {
    const double lo = std::max(i.lo, -1e6), hi = std::min(i.hi, 1e6);
    return lo <= hi ? 0.5 * (lo + hi) : i.mid();
  }
  double uniform_in(const Interval& i) {
    const double lo = std::max(i.lo, -1e6), hi = std::min(i.hi, 1e6);
    if (!(lo < hi)) return lo <= hi ? lo : i.mid();
    const double x = std::uniform_real_distribution<double>(lo, hi)(rng_);
    return std::min(std::max(x, lo), hi);
  }

  bool hypothesis_holds() {
    hyp_->set_state(values_);
    return hyp_->holds(vc_.hypothesis, Tolerance{kEqTol, 0, 0});
  }

  static bool narrow(const Interval& i) { return i.width() <= 1e-12 * (1 + std::fabs(i.mid())); }

  // One sequential draw: each variable in a random order fixed at a uniform value of its interval in the
  // box contracted with the earlier ones fixed. Records which variables were already pinned (narrow)
  // when their turn came: the partition of the fast draws.
  bool sequential_draw() {
    ++stats_.attempts;
    std::vector<int> order = state_vars_;
    std::shuffle(order.begin(), order.end(), rng_);
    Box b = box_;
    std::vector<int> free, pinned;
    for (const int v : order) {
      if (!solver::contract(ctx_, vc_.hypothesis, b)) return false;
      const Interval& i = b[static_cast<std::size_t>(v)];
      (narrow(i) ? pinned : free).push_back(v);
      const double x = uniform_in(i);
      b[static_cast<std::size_t>(v)] = Interval::point(x);
      values_[static_cast<std::size_t>(v)] = x;
    }
    if (!hypothesis_holds()) return false;
    if (!partition_) {
      partition_ = true;
      free_ = std::move(free);
      pinned_ = std::move(pinned);
    }
    return true;
  }

  // One fast draw: the free variables uniform in the root box, the pinned ones from a single contraction.
  bool fast_draw() {
    ++stats_.attempts;
    ++fast_attempts_;
    Box b = box_;
    for (const int v : free_) {
      const double x = uniform_in(box_[static_cast<std::size_t>(v)]);
      b[static_cast<std::size_t>(v)] = Interval::point(x);
      values_[static_cast<std::size_t>(v)] = x;
    }
    if (!pinned_.empty() && !solver::contract(ctx_, vc_.hypothesis, b)) return false;
    for (const int v : pinned_) {
      const Interval& i = b[static_cast<std::size_t>(v)];
      if (!narrow(i)) return false;
      values_[static_cast<std::size_t>(v)] = uniform_in(i);
    }
    if (!hypothesis_holds()) return false;
    ++fast_accepted_;
    return true;
  }

  // Draws the next state satisfying the hypothesis into values_; false when the sampler gives up.
  bool next_state() {
    if (!stats_.sequential) {
      // Uniform in the contracted box while its acceptance rate is high enough.
      for (;;) {
        if (stats_.attempts >= kUniformProbe &&
            static_cast<double>(stats_.accepted) < kUniformMinRate * static_cast<double>(stats_.attempts)) {
          stats_.sequential = true;
          break;
        }
        ++stats_.attempts;
        for (const int v : state_vars_) values_[static_cast<std::size_t>(v)] = uniform_in(box_[static_cast<std::size_t>(v)]);
        if (hypothesis_holds()) return true;
      }
    }
    // Fast draws while they are accepted often enough (judged after kFastProbe of them); after that, the
    // slow draws for good.
    if (partition_ && !stats_.slow) {
      const bool fast_ok = fast_attempts_ < kFastProbe ||
                           static_cast<double>(fast_accepted_) >= kFastMinRate * static_cast<double>(fast_attempts_);
      for (std::size_t failures = 0; fast_ok && failures < kFastProbe; ++failures) {
        if (fast_draw()) return true;
      }
      stats_.slow = true;
    }
    const std::size_t limit = (partition_ ? 20 : 1) * kSequentialMaxFailures;
    for (std::size_t failures = 0; failures < limit; ++failures) {
      if (sequential_draw()) return true;
    }
    return false;
  }

  std::string describe_state(const std::vector<double>& point = {}) const {
    std::ostringstream s;
    s.precision(17);
    s << "state:";
    for (const int v : state_vars_) s << " " << ctx_.variables()[static_cast<std::size_t>(v)].name << "=" << values_[static_cast<std::size_t>(v)];
    if (!point.empty()) s << "\n  point: (" << point[0] << ", " << point[1] << ", " << point[2] << ")";
    return s.str();
  }

  // The interval truth of f at the degenerate box of the current values (the solver's own semantics).
  std::string interval_truth(FormulaId f, double eps) const {
    Box b(values_.size());
    for (std::size_t i = 0; i < values_.size(); ++i) b[i] = Interval::point(values_[i]);
    switch (solver::evaluate(ctx_, f, b, eps)) {
      case solver::Truth::True: return "true";
      case solver::Truth::False: return "false";
      case solver::Truth::Unknown: return "unknown";
    }
    return "?";
  }

  void violation(const std::string& what, const std::vector<double>& point = {}) {
    if (stats_.violations.size() >= 5) return;
    std::ostringstream s;
    s << vc_.id << ": " << what << "\n  " << describe_state(point) << "\n  interval re-check: hypothesis "
      << interval_truth(vc_.hypothesis, kEqTol);
    if (stats_.shape == VcShape::Implication) s << ", goal " << interval_truth(vc_.goal, kGoalEps);
    else s << ", in_a " << interval_truth(vc_.in_a, 0) << ", in_b " << interval_truth(vc_.in_b, 0);
    stats_.violations.push_back(s.str());
  }

  void check_goal() {
    eval_->set_state(values_);
    if (!eval_->holds(vc_.goal, Tolerance{kGoalEps, 0, kGoalEps})) violation("the goal is violated beyond eps");
  }

  // The bounding box of shape's outer enclosure at the current state; false when it cannot be computed.
  bool bounds(const SymShape& shape, std::array<double, 3>& lo, std::array<double, 3>& hi) {
    Box b(values_.size());
    for (std::size_t i = 0; i < values_.size(); ++i) b[i] = Interval::point(values_[i]);
    std::string error;
    const auto pieces = outer_enclosure(ctx_, shape, b, enclosure_, &error);
    if (!pieces) return false;
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (const ConvexPiece& p : *pieces) {
      for (const Point3& q : p.points) {
        for (std::size_t k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], q[k]);
          hi[k] = std::max(hi[k], q[k]);
        }
      }
    }
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(lo[k] <= hi[k]) || !std::isfinite(lo[k]) || !std::isfinite(hi[k])) return false;
    }
    return true;
  }

  void set_point(const std::array<double, 3>& p) {
    for (std::size_t k = 0; k < 3; ++k) values_[static_cast<std::size_t>(point_vars_[k])] = p[k];
    eval_->set_point(values_);
  }

  // Rejection-samples `count` points of `in` (whose shape is `shape`) and tests each with `test`.
  void points_in(const SymShape& shape, FormulaId in, std::size_t count,
                 const std::function<void(const std::array<double, 3>&)>& test) {
    std::array<double, 3> lo{}, hi{};
    if (!bounds(shape, lo, hi)) {
      ++stats_.enclosure_failures;
      return;
    }
    std::array<std::uniform_real_distribution<double>, 3> d{std::uniform_real_distribution<double>(lo[0], hi[0]),
                                                             std::uniform_real_distribution<double>(lo[1], hi[1]),
                                                             std::uniform_real_distribution<double>(lo[2], hi[2])};
    for (std::size_t i = 0; i < count; ++i) {
      bool found = false;
      for (std::size_t attempt = 0; attempt < kPointAttempts && !found; ++attempt) {
        std::array<double, 3> p{};
        for (std::size_t k = 0; k < 3; ++k) p[k] = lo[k] < hi[k] ? d[k](rng_) : lo[k];
        set_point(p);
        if (!eval_->holds(in, Tolerance{})) continue;
        found = true;
        ++stats_.points;
        test(p);
      }
      if (!found) ++stats_.missed_points;
    }
  }

  // Whether p is in both footprints; for touching pairs, together with its six axis neighbours.
  bool in_both(const std::array<double, 3>& p) {
    set_point(p);
    if (!eval_->holds(vc_.in_a, Tolerance{}) || !eval_->holds(vc_.in_b, Tolerance{})) return false;
    if (!vc_.touching) return true;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (const double by : {-kTouchDelta, kTouchDelta}) {
        std::array<double, 3> q = p;
        q[axis] += by;
        set_point(q);
        if (!eval_->holds(vc_.in_a, Tolerance{}) || !eval_->holds(vc_.in_b, Tolerance{})) return false;
      }
    }
    set_point(p);
    return true;
  }

  std::size_t points_per_state() const { return stats_.slow ? kSamplesPerVc / kSlowStates : kPointsPerState; }

  void check_points() {
    eval_->set_state(values_);
    if (stats_.shape == VcShape::Contained) {
      points_in(*vc_.a, vc_.in_a, points_per_state(), [&](const std::array<double, 3>& p) {
        if (!eval_->holds(vc_.in_b, Tolerance{kContainTol, 0, kContainTol})) {
          violation("a point of " + vc_.first + "'s footprint is outside " + vc_.second + "'s", {p[0], p[1], p[2]});
        }
      });
      return;
    }
    const std::size_t half = points_per_state() / 2;
    points_in(*vc_.a, vc_.in_a, half, [&](const std::array<double, 3>& p) {
      if (in_both(p)) violation("a point of " + vc_.first + "'s footprint is in " + vc_.second + "'s", {p[0], p[1], p[2]});
    });
    points_in(*vc_.b, vc_.in_b, points_per_state() - half, [&](const std::array<double, 3>& p) {
      if (in_both(p)) violation("a point of " + vc_.second + "'s footprint is in " + vc_.first + "'s", {p[0], p[1], p[2]});
    });
  }

  const solver::Context& ctx_;
  const Vc& vc_;
  const EnclosureOptions& enclosure_;
  std::mt19937_64 rng_;
  std::unique_ptr<FastEvaluator> hyp_, eval_;
  std::vector<int> point_vars_, state_vars_;
  Box box_;
  std::vector<double> values_;
  bool partition_ = false;           // free_ and pinned_ learned from a sequential draw
  std::vector<int> free_, pinned_;
  std::size_t fast_attempts_ = 0, fast_accepted_ = 0;
  VcStats stats_;
};

// ---------------------------------------------------------------- the models

class SamplingModels : public ::testing::TestWithParam<std::string> {};

TEST_P(SamplingModels, ProvedVcsHoldOnRandomStates) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto run = run_collisions(model_path(GetParam()));
  ASSERT_TRUE(run->report);
  CollisionReport& r = *run->report;
  const double discharge_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The pairs that the broad phase proved apart are not VCs: what proves them is each member's bounds,
  // so each bounded member is sampled as a containment, "the footprint inside its bounds" under the
  // group's hypothesis (id "cK/KIND/MEMBER/bounds"). Boxes apart along an axis then share no point.
  std::vector<Vc> bounds_vcs;
  std::size_t pairs_apart = 0;
  solver::Context& ctx = *r.set.ctx;
  for (std::size_t g = 0; g < r.set.groups.size(); ++g) {
    const FootprintGroup& group = r.set.groups[g];
    const GroupResult& result = r.groups[g];
    pairs_apart += result.apart;
    if (result.apart == 0) continue;
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      const auto& b = result.bounds[i];
      const FootprintGroup::Member& m = group.members[i];
      if (!b || !m.shape) continue;
      Vc vc;
      vc.kind = VcKind::InvContainment;  // sampled as a containment
      vc.id = "c";  // appended: GCC 12 warns falsely on "c" + std::to_string()
      vc.id += std::to_string(group.combination + 1);
      vc.id += std::string("/") + vc_kind_name(group.kind) + "/" + m.name + "/bounds";
      vc.title = m.name + "'s " + m.role + " inside its broad-phase bounds";
      vc.hypothesis = group.hypothesis;
      vc.first = m.name;
      vc.second = "its bounds";
      vc.point = r.set.point;
      vc.a = vc.b = m.shape;
      vc.in_a = m.in;
      std::vector<FormulaId> in_box;
      for (std::size_t k = 0; k < 3; ++k) {
        in_box.push_back(ctx.ge(r.set.point.c[k], ctx.constant((*b)[0][k])));
        in_box.push_back(ctx.le(r.set.point.c[k], ctx.constant((*b)[1][k])));
      }
      vc.in_b = ctx.conj(in_box);
      bounds_vcs.push_back(std::move(vc));
    }
  }

  std::vector<const Vc*> proved;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.results[i].verdict == VcVerdict::Proved) proved.push_back(&r.set.vcs[i]);
  }
  for (const Vc& vc : bounds_vcs) proved.push_back(&vc);
  const DischargeOptions defaults;
  std::vector<VcStats> stats(proved.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t k = next++; k < proved.size(); k = next++) {
      stats[k] = VcSampler(*r.set.ctx, *proved[k], defaults.enclosure).run();
    }
  };
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  const unsigned n_threads = std::max(1u, std::thread::hardware_concurrency());
  for (unsigned i = 0; i < n_threads; ++i) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  const double sampling_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

  // Per shape: VCs, sampled, vacuous, unsampleable, no membership formula, full budget reached.
  struct Row {
    std::size_t vcs = 0, sampled = 0, vacuous = 0, unsampleable = 0, no_membership = 0, full = 0, sequential = 0, slow = 0;
    std::size_t attempts = 0, accepted = 0, points = 0, missed = 0, enclosure_failures = 0;
    double seconds = 0;
  };
  std::map<VcShape, Row> rows;
  std::size_t violations = 0, bounds_full = 0;
  std::ostringstream unsampleable;
  for (std::size_t k = 0; k < proved.size(); ++k) {
    const VcStats& s = stats[k];
    const Vc& vc = *proved[k];
    if (s.shape == VcShape::Satisfiable) continue;
    Row& row = rows[s.shape];
    ++row.vcs;
    row.attempts += s.attempts;
    row.accepted += s.accepted;
    row.points += s.points;
    row.missed += s.missed_points;
    row.enclosure_failures += s.enclosure_failures;
    row.seconds += s.seconds;
    if (s.sequential) ++row.sequential;
    if (s.slow) ++row.slow;
    switch (s.outcome) {
      case Outcome::Sampled:
        ++row.sampled;
        if (s.samples >= (s.shape != VcShape::Implication ? kSamplesPerVc
                          : s.slow                         ? kSlowImplicationStates
                          : s.sequential                   ? kSequentialImplicationSamples
                                                           : kImplicationSamples)) {
          ++row.full;
          if (k >= proved.size() - bounds_vcs.size()) ++bounds_full;
        }
        else unsampleable << "  partly sampled: " << vc.id << " (" << s.samples << " samples, " << s.accepted << "/" << s.attempts
                          << " states, " << s.missed_points << " points missed)\n";
        break;
      case Outcome::Vacuous: ++row.vacuous; break;
      case Outcome::Unsampleable:
        ++row.unsampleable;
        unsampleable << "  hypothesis not sampled: " << vc.id << " (" << s.attempts << " attempts): " << vc.title << "\n";
        break;
      case Outcome::NoMembership:
        ++row.no_membership;
        unsampleable << "  no membership formula (a hull): " << vc.id << "\n";
        break;
      case Outcome::Skipped: break;
    }
    if (std::getenv("PGCD_SAMPLING_VERBOSE")) {
      std::printf("  vc %-60s %d seq=%d att=%zu acc=%zu pts=%zu miss=%zu terms=%zu %.2fs\n", vc.id.c_str(), static_cast<int>(s.outcome),
                  s.sequential ? 1 : 0, s.attempts, s.accepted, s.points, s.missed_points, s.terms, s.seconds);
    }
    for (const std::string& v : s.violations) {
      ADD_FAILURE() << "soundness violation of a proved VC: " << v;
      ++violations;
    }
  }

  std::printf("\n[sampling] %s: %zu VCs, %zu proved, and %zu pairs proved apart by the bounds of %zu members (sampled as "
              "containments in the bounds); discharge %.1f s, sampling %.1f s (%u threads)\n",
              GetParam().c_str(), r.set.vcs.size(), proved.size() - bounds_vcs.size(), pairs_apart, bounds_vcs.size(),
              discharge_seconds, sampling_seconds, n_threads);
  std::printf("  %-12s %5s %7s %5s %7s %6s %5s %4s %5s %10s %10s %11s %7s %7s\n", "shape", "VCs", "sampled", "full", "vacuous",
              "unsmpl", "hull", "seq", "slow", "states", "accepted", "points", "missed", "cpu s");
  for (const auto& [shape, row] : rows) {
    const char* name = shape == VcShape::Implication ? "implication" : shape == VcShape::Disjoint ? "disjoint" : "contained";
    std::printf("  %-12s %5zu %7zu %5zu %7zu %6zu %5zu %4zu %5zu %10zu %10zu %11zu %7zu %7.1f\n", name, row.vcs, row.sampled, row.full,
                row.vacuous, row.unsampleable, row.no_membership, row.sequential, row.slow, row.attempts, row.accepted, row.points, row.missed,
                row.seconds);
  }
  std::printf("%s", unsampleable.str().c_str());
  std::printf("  violations: %zu\n", violations);
  std::fflush(stdout);

  EXPECT_EQ(violations, 0u);
  // The test must not pass vacuously: most sampleable footprint VCs get the full budget, and some do.
  const Row& disjoint = rows[VcShape::Disjoint];
  const Row& contained = rows[VcShape::Contained];
  const std::size_t footprint_full = disjoint.full + contained.full;
  const std::size_t footprint_sampled = disjoint.sampled + contained.sampled;
  // A collision is checked either as a VC or through the bounds of the pairs proved apart.
  EXPECT_GE(disjoint.full + bounds_full, 1u) << "no disjoint VC, nor bounds of a pair apart, got " << kSamplesPerVc << " samples";
  if (pairs_apart > 0) {
    EXPECT_GE(bounds_full, 1u) << "pairs were proved apart, but no member's bounds got " << kSamplesPerVc << " samples";
  }
  EXPECT_GE(4 * footprint_full, 3 * footprint_sampled) << "too few footprint VCs got the full budget";
  EXPECT_GE(rows[VcShape::Implication].full, 1u);
}

// The bundled models, and those PGCD_SAMPLING_MODELS names (comma-separated, relative to models/, without
// .pgcdm: models/fleet/n4/fleet and the larger fleets bench/results/fleet.md lists, 2-10 minutes each, too
// long for every test run).
std::vector<std::string> sampled_models() {
  std::vector<std::string> models{"fetch/as-published",         "fetch/as-intended",   "handover/as-published",
                                  "handover/as-intended",       "twist-and-turn/as-published",
                                  "twist-and-turn/as-intended", "underpass/as-published",
                                  "underpass/as-intended",      "fetch-payloads/model",
                                  "fleet/n2/fleet"};
  if (const char* extra = std::getenv("PGCD_SAMPLING_MODELS")) {
    std::string list = extra;
    for (std::size_t at = 0; at <= list.size();) {
      const std::size_t comma = std::min(list.find(',', at), list.size());
      if (comma > at) models.push_back(list.substr(at, comma - at));
      at = comma + 1;
    }
  }
  return models;
}

INSTANTIATE_TEST_SUITE_P(Sampling, SamplingModels, ::testing::ValuesIn(sampled_models()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (c == '/' || c == '-') c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace pgcd::geometry
