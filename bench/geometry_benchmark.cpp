// The kernels of a footprint VC, one state box at a time: the outer enclosure of a moving cylinder, the
// containment of an arm in a ball (in the world, and in the arm's own frames), exact separation of two
// enclosures, and the interval arithmetic under them. The arm is the paper's (models/robots/arm.pgcdm:
// a turntable c, a cantilever b and an anchor a); `width` is the range of every joint angle in the box,
// in milliradians, so a regression in a kernel or in the tightness that decides how many boxes a VC needs
// shows up as a number (bench/results/table2.md).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "pgcd/geometry/enclosure.h"
#include "pgcd/geometry/separation.h"
#include "pgcd/solver/formula.h"
#include "pgcd/solver/interval.h"

namespace {

using pgcd::geometry::FrameFactor;
using pgcd::geometry::SymFrame;
using pgcd::geometry::SymShape;
using pgcd::solver::Interval;
using pgcd::solver::TermId;

// The arm's frames as the symbolic model composes them (world = f1 * ... * fn, with their factors).
struct Arm {
  pgcd::solver::Context ctx;
  TermId c = ctx.var("c", {-3.14159, 3.14159});
  TermId b = ctx.var("b", {-2.26, 2.26});
  TermId a = ctx.var("a", {-2.26, 2.26});
  SymFrame base, upper, lower;
  SymShape own, ball;

  Arm() {
    base = compose(identity(), rotation(2, c));
    upper = compose(compose(base, translation(0, 0, 0.23)), rotation(1, b));
    lower = compose(compose(upper, translation(0, 0, 0.22)), rotation(1, a));
    own.kind = pgcd::frontend::ShapeKind::Union;
    own.parts = {cylinder(base, 0.14, 0.24), cylinder(upper, 0.09, 0.23), cylinder(lower, 0.05, 0.11)};
    ball.kind = pgcd::frontend::ShapeKind::Sphere;
    ball.frame = identity();
    ball.scalars = {ctx.constant(0.6)};
  }

  SymFrame identity() {
    SymFrame f;
    for (std::size_t i = 0; i < 9; ++i) f.r[i] = ctx.constant(i % 4 == 0 ? 1.0 : 0.0);
    for (TermId& t : f.t) t = ctx.constant(0.0);
    f.chain = std::make_shared<const std::vector<FrameFactor>>();
    return f;
  }
  SymFrame rotation(int axis, TermId angle) {
    SymFrame f = identity();
    const std::size_t p = axis == 0 ? 1 : axis == 1 ? 2 : 0, q = (p + 1) % 3;
    f.r[3 * p + p] = ctx.cos(angle);
    f.r[3 * p + q] = ctx.neg(ctx.sin(angle));
    f.r[3 * q + p] = ctx.sin(angle);
    f.r[3 * q + q] = ctx.cos(angle);
    FrameFactor factor;
    factor.axis = axis;
    factor.angle = angle;
    f.chain = std::make_shared<const std::vector<FrameFactor>>(std::vector<FrameFactor>{factor});
    return f;
  }
  SymFrame translation(double x, double y, double z) {
    SymFrame f = identity();
    f.t = {ctx.constant(x), ctx.constant(y), ctx.constant(z)};
    FrameFactor factor;
    factor.t = f.t;
    f.chain = std::make_shared<const std::vector<FrameFactor>>(std::vector<FrameFactor>{factor});
    return f;
  }
  SymFrame compose(const SymFrame& x, const SymFrame& y) {
    SymFrame f;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        f.r[3 * i + j] = ctx.add(ctx.add(ctx.mul(x.r[3 * i], y.r[j]), ctx.mul(x.r[3 * i + 1], y.r[3 + j])),
                                 ctx.mul(x.r[3 * i + 2], y.r[6 + j]));
      }
      f.t[i] = ctx.add(ctx.add(ctx.add(ctx.mul(x.r[3 * i], y.t[0]), ctx.mul(x.r[3 * i + 1], y.t[1])),
                               ctx.mul(x.r[3 * i + 2], y.t[2])),
                       x.t[i]);
    }
    auto chain = std::make_shared<std::vector<FrameFactor>>(*x.chain);
    chain->insert(chain->end(), y.chain->begin(), y.chain->end());
    f.chain = std::move(chain);
    return f;
  }
  SymShape cylinder(const SymFrame& f, double r, double h) {
    SymShape s;
    s.kind = pgcd::frontend::ShapeKind::Cylinder;
    s.frame = f;
    s.scalars = {ctx.constant(r), ctx.constant(h), ctx.constant(0.0)};
    return s;
  }

  // Every joint in [mid - width/2, mid + width/2] (radians) around a pose with the arm reaching out.
  std::vector<Interval> box(double width) const {
    std::vector<Interval> x = ctx.domain();
    const double mids[3] = {0.7, 0.4, 0.9};
    for (std::size_t i = 0; i < 3; ++i) x[i] = Interval(mids[i] - width / 2, mids[i] + width / 2);
    return x;
  }
};

Arm& arm() {
  static Arm instance;
  return instance;
}

double width_of(const benchmark::State& state) { return static_cast<double>(state.range(0)) / 1000.0; }

// With `reduced`, large pieces are reduced to their hulls' vertices (EnclosureOptions::reduce_above, CGAL);
// the VCs do not reduce (DischargeOptions).
void outer_enclosure_of_the_arm(benchmark::State& state, bool reduced) {
  const auto box = arm().box(width_of(state));
  pgcd::geometry::EnclosureOptions options;
  if (!reduced) options.reduce_above = static_cast<std::size_t>(-1);
  std::size_t points = 0;
  for (auto _ : state) {
    std::string error;
    auto pieces = pgcd::geometry::outer_enclosure(arm().ctx, arm().own, box, options, &error);
    if (!pieces) state.SkipWithError("no enclosure");
    for (const auto& p : *pieces) points = p.points.size();
    benchmark::DoNotOptimize(pieces);
  }
  state.counters["points_last_piece"] = static_cast<double>(points);
}
void BM_OuterEnclosureOfTheArm(benchmark::State& state) { outer_enclosure_of_the_arm(state, true); }
void BM_OuterEnclosureOfTheArmUnreduced(benchmark::State& state) { outer_enclosure_of_the_arm(state, false); }
BENCHMARK(BM_OuterEnclosureOfTheArm)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_OuterEnclosureOfTheArmUnreduced)->Arg(10)->Arg(100)->Arg(1000);

// The world test (each part's outer enclosure against the ball) and the own-frame test on the same box;
// the counter says whether each could show the containment on a box of that width.
template <class InsideTest>
void arm_inside_ball(benchmark::State& state, InsideTest inside_test) {
  const auto box = arm().box(width_of(state));
  const pgcd::geometry::EnclosureOptions options;
  bool inside = true;
  for (auto _ : state) {
    inside = true;
    for (const SymShape& part : arm().own.parts) inside = inside && inside_test(part, box, options);
    benchmark::DoNotOptimize(inside);
  }
  state.counters["shown"] = inside ? 1 : 0;
}

void BM_ArmInsideBallInTheWorld(benchmark::State& state) {
  arm_inside_ball(state, [](const SymShape& part, const std::vector<Interval>& box, const pgcd::geometry::EnclosureOptions& o) {
    std::string error;
    return pgcd::geometry::enclosure_inside(arm().ctx, part, arm().ball, box, o, &error).value_or(false);
  });
}
BENCHMARK(BM_ArmInsideBallInTheWorld)->Arg(10)->Arg(100)->Arg(1000);

void BM_ArmInsideBallInItsOwnFrames(benchmark::State& state) {
  arm_inside_ball(state, [](const SymShape& part, const std::vector<Interval>& box, const pgcd::geometry::EnclosureOptions& o) {
    return pgcd::geometry::inside_ball_in_own_frame(arm().ctx, part, arm().ball, box, o).value_or(false);
  });
}
BENCHMARK(BM_ArmInsideBallInItsOwnFrames)->Arg(10)->Arg(100)->Arg(1000);

// Exact separation (CGAL, exact arithmetic) of the lower arm's enclosure from the base's: close
// (touching within the slack) and apart by a few centimetres.
void separation(benchmark::State& state, double gap, bool reduced = true) {
  const auto box = arm().box(width_of(state));
  pgcd::geometry::EnclosureOptions options;
  if (!reduced) options.reduce_above = static_cast<std::size_t>(-1);
  std::string error;
  const auto lower = pgcd::geometry::outer_enclosure(arm().ctx, arm().own.parts[2], box, options, &error);
  auto other = pgcd::geometry::outer_enclosure(arm().ctx, arm().own.parts[0], box, options, &error);
  if (!lower || !other) {
    state.SkipWithError("no enclosure");
    return;
  }
  double top = -1e300;
  for (const auto& p : (*lower)[0].points) top = std::max(top, p[2]);
  double bottom = 1e300;
  for (const auto& p : (*other)[0].points) bottom = std::min(bottom, p[2]);
  for (auto& p : (*other)[0].points) p[2] += top - bottom + gap;  // stacked above the lower arm
  bool apart = false;
  for (auto _ : state) {
    apart = pgcd::geometry::separated((*lower)[0].points, (*other)[0].points, 0.0);
    benchmark::DoNotOptimize(apart);
  }
  state.counters["separated"] = apart ? 1 : 0;
  state.counters["points"] = static_cast<double>((*lower)[0].points.size() + (*other)[0].points.size());
}
void BM_SeparateApart(benchmark::State& state) { separation(state, 0.03); }
void BM_SeparateOverlapping(benchmark::State& state) { separation(state, -0.01); }
void BM_SeparateApartUnreduced(benchmark::State& state) { separation(state, 0.03, false); }
void BM_SeparateOverlappingUnreduced(benchmark::State& state) { separation(state, -0.01, false); }
void BM_SeparateNearUnreduced(benchmark::State& state) { separation(state, 0.0005, false); }
void BM_SeparateNear(benchmark::State& state) { separation(state, 0.0005); }
BENCHMARK(BM_SeparateApart)->Arg(10)->Arg(100);
BENCHMARK(BM_SeparateOverlapping)->Arg(10)->Arg(100);
BENCHMARK(BM_SeparateNear)->Arg(10)->Arg(100);
BENCHMARK(BM_SeparateApartUnreduced)->Arg(10)->Arg(100);
BENCHMARK(BM_SeparateOverlappingUnreduced)->Arg(10)->Arg(100);
BENCHMARK(BM_SeparateNearUnreduced)->Arg(10)->Arg(100);

// The interval kernel under every enclosure: an interval rotation applied to a vertex box plus a
// translation, as Outer::world does per vertex.
void BM_IntervalRotateVertex(benchmark::State& state) {
  const Interval c = pgcd::solver::cos(Interval(0.6, 0.7)), s = pgcd::solver::sin(Interval(0.6, 0.7));
  const std::array<Interval, 9> r{c, -s, Interval::point(0), s, c, Interval::point(0), Interval::point(0), Interval::point(0), Interval::point(1)};
  std::array<Interval, 3> v{Interval(0.1, 0.1000001), Interval(0.02, 0.0200001), Interval::point(0.23)};
  const std::array<Interval, 3> t{Interval(0.5, 0.6), Interval(-0.1, 0.1), Interval::point(0.23)};
  for (auto _ : state) {
    std::array<Interval, 3> w;
    for (std::size_t i = 0; i < 3; ++i) w[i] = r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2] + t[i];
    benchmark::DoNotOptimize(w);
    v[0].lo = w[0].lo * 1e-9 + 0.1;  // a dependency so the loop is not hoisted
  }
}
BENCHMARK(BM_IntervalRotateVertex);

}  // namespace
