// nearest_post(): the end state of a motion without a trajectory, on the real motions of the cart and the
// repaired arm, and on small models for what the search cannot do.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "nearest_post.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_loader.h"
#include "pgcd/geometry/evaluator.h"

namespace pgcd::runtime {
namespace {

using geometry::PointValue;
using geometry::StateValues;
using geometry::Value;

constexpr double kEps = 1e-9;
constexpr double kMaxAB = 13 * M_PI / 18;

struct Loaded {
  std::optional<frontend::Model> model;
  std::optional<frontend::ModelInfo> info;
  frontend::Diagnostics diags;
};

std::string all_diagnostics(const frontend::Diagnostics& diags) {
  std::string all;
  for (const frontend::Diagnostic& d : diags.all()) all += frontend::format_diagnostic(d);
  return all;
}

std::unique_ptr<Loaded> load(const std::string& relative) {
  auto result = std::make_unique<Loaded>();
  const std::string path = (std::filesystem::path(PGCD_SOURCE_ROOT) / relative).string();
  result->model = frontend::load_model(path, result->diags);
  if (result->model) result->info = frontend::check_model(*result->model, result->diags);
  return result;
}

std::unique_ptr<Loaded> from_text(const std::string& text) {
  auto result = std::make_unique<Loaded>();
  result->model = frontend::load_model_source(frontend::make_source_file("test.pgcdm", text), result->diags);
  if (result->model) result->info = frontend::check_model(*result->model, result->diags);
  return result;
}

const frontend::MotionDecl& motion(const frontend::ModelInfo& info, const std::string& process, const std::string& name) {
  return *info.process(process)->type->motions.at(name);
}

// The post holds at `end` as evaluate() judges it (start(v) at `start`, tolerance kEps).
bool post_holds(const frontend::ModelInfo& info, const std::string& process, const frontend::MotionDecl& m,
                const StateValues& start, const StateValues& end, const std::map<std::string, Value>& bindings) {
  geometry::ModelEvaluator evaluator(info, end);
  evaluator.set_equality_tolerance(kEps);
  evaluator.set_start_state(start);
  frontend::Diagnostic error;
  const auto v = evaluator.evaluate(*m.post, process, &error, bindings);
  EXPECT_TRUE(v) << error;
  const bool* b = v ? std::get_if<bool>(&*v) : nullptr;
  return b && *b;
}

// nearest_post, timed (printed, so that the report can quote it).
PostSearch timed(const std::string& what, const frontend::ModelInfo& info, const std::string& process,
                 const frontend::MotionDecl& m, const StateValues& start, const std::map<std::string, Value>& bindings) {
  const auto t0 = std::chrono::steady_clock::now();
  PostSearch r = nearest_post(info, process, m, start, bindings, kEps);
  const auto t1 = std::chrono::steady_clock::now();
  std::cout << "[ timing ] nearest_post " << what << ": "
            << std::chrono::duration<double, std::milli>(t1 - t0).count() << " ms"
            << (r.end ? "" : " (none: " + r.error + ")") << "\n";
  return r;
}

class NearestPostFetch : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    loaded_ = load("models/fetch/as-intended.pgcdm").release();
    ASSERT_TRUE(loaded_->info) << all_diagnostics(loaded_->diags);
  }
  static void TearDownTestSuite() {
    delete loaded_;
    loaded_ = nullptr;
  }
  const frontend::ModelInfo& info() const { return *loaded_->info; }
  static StateValues state(double x, double y, double theta) {
    return {{"C.x", x}, {"C.y", y}, {"C.theta", theta}, {"A.a", kMaxAB}, {"A.b", -kMaxAB}, {"A.c", 0}, {"A.dummy", 0}};
  }
  static Loaded* loaded_;
};
Loaded* NearestPostFetch::loaded_ = nullptr;

TEST_F(NearestPostFetch, SetAngleCartTurnsOnlyTheHeading) {
  const StateValues start = state(0.3, -0.2, 0.1);
  const std::map<std::string, Value> args = {{"phi", 1.0}};
  const PostSearch r = timed("SetAngleCart(1.0)", info(), "C", motion(info(), "C", "SetAngleCart"), start, args);
  ASSERT_TRUE(r.end) << r.error;
  EXPECT_NEAR(r.end->at("C.theta"), 1.0, kEps);
  EXPECT_EQ(r.end->at("C.x"), 0.3);
  EXPECT_EQ(r.end->at("C.y"), -0.2);
  for (const char* key : {"A.a", "A.b", "A.c", "A.dummy"}) EXPECT_EQ(r.end->at(key), start.at(key)) << key;
  EXPECT_TRUE(post_holds(info(), "C", motion(info(), "C", "SetAngleCart"), start, *r.end, args));
}

TEST_F(NearestPostFetch, MoveFromToEndsAtTheDestination) {
  const frontend::MotionDecl& m = motion(info(), "C", "MoveFromTo");
  const StateValues start = state(0, 0, 0);
  const std::map<std::string, Value> args = {{"src", PointValue{{0, 0, 0}}}, {"dst", PointValue{{2, 0, 0}}}};
  const PostSearch r = timed("MoveFromTo((0,0,0), (2,0,0))", info(), "C", m, start, args);
  ASSERT_TRUE(r.end) << r.error;
  // `dist(pos, dst) <= 0` holds only exactly: the polish reaches (2, 0) exactly.
  EXPECT_EQ(r.end->at("C.x"), 2.0);
  EXPECT_EQ(r.end->at("C.y"), 0.0);
  EXPECT_EQ(r.end->at("C.theta"), 0.0);  // modified, but the post does not ask for a change
  EXPECT_TRUE(post_holds(info(), "C", m, start, *r.end, args));

  // And back, from a turned cart.
  const StateValues there = state(2, 0, 0.4);
  const std::map<std::string, Value> back = {{"src", PointValue{{2, 0, 0}}}, {"dst", PointValue{{0.25, -0.5, 0}}}};
  const PostSearch b = timed("MoveFromTo((2,0,0), (0.25,-0.5,0))", info(), "C", m, there, back);
  ASSERT_TRUE(b.end) << b.error;
  EXPECT_EQ(b.end->at("C.x"), 0.25);
  EXPECT_EQ(b.end->at("C.y"), -0.5);
  EXPECT_EQ(b.end->at("C.theta"), 0.4);
  EXPECT_TRUE(post_holds(info(), "C", m, there, *b.end, back));
}

TEST_F(NearestPostFetch, MoveCartFollowsTheHeading) {
  // post dist(pos, moveDst(x0, y0, delta)) == 0: delta along the current heading; theta is not modified.
  const frontend::MotionDecl& m = motion(info(), "C", "MoveCart");
  const StateValues start = state(0.001, 0, 0.5);
  const std::map<std::string, Value> args = {{"x0", 0.0}, {"y0", 0.0}, {"t", 0.0}, {"delta", 1.5}};
  const PostSearch r = timed("MoveCart(0, 0, 0, 1.5)", info(), "C", m, start, args);
  ASSERT_TRUE(r.end) << r.error;
  EXPECT_NEAR(r.end->at("C.x"), 1.5 * std::cos(0.5), kEps);
  EXPECT_NEAR(r.end->at("C.y"), 1.5 * std::sin(0.5), kEps);
  EXPECT_EQ(r.end->at("C.theta"), 0.5);
  EXPECT_TRUE(post_holds(info(), "C", m, start, *r.end, args));
}

TEST_F(NearestPostFetch, SwipeEndsAtTheCentreTurned) {
  // Swipe(0, 0, 0, 0.5, pi/2): the destination is the centre (0.5, 0), the heading 0 + pi/2.
  const frontend::MotionDecl& m = motion(info(), "C", "Swipe");
  const StateValues start = state(0, 0, 0);
  const std::map<std::string, Value> args = {{"x0", 0.0}, {"y0", 0.0}, {"t", 0.0}, {"r", 0.5}, {"alpha", M_PI / 2}};
  const PostSearch r = timed("Swipe(0, 0, 0, 0.5, pi/2)", info(), "C", m, start, args);
  ASSERT_TRUE(r.end) << r.error;
  EXPECT_NEAR(r.end->at("C.x"), 0.5, kEps);
  EXPECT_NEAR(r.end->at("C.y"), 0.0, kEps);
  EXPECT_NEAR(r.end->at("C.theta"), M_PI / 2, kEps);
  EXPECT_TRUE(post_holds(info(), "C", m, start, *r.end, args));
}

TEST_F(NearestPostFetch, ArmFoldsAndRotates) {
  const StateValues start = {{"C.x", 2}, {"C.y", 0}, {"C.theta", 0}, {"A.a", 0.5}, {"A.b", 0.2}, {"A.c", 0.1},
                             {"A.dummy", 0}};
  const PostSearch fold = timed("Fold()", info(), "A", motion(info(), "A", "Fold"), start, {});
  ASSERT_TRUE(fold.end) << fold.error;
  EXPECT_NEAR(fold.end->at("A.a"), kMaxAB, kEps);
  EXPECT_NEAR(fold.end->at("A.b"), -kMaxAB, kEps);
  EXPECT_NEAR(fold.end->at("A.c"), 0.0, kEps);
  EXPECT_EQ(fold.end->at("A.dummy"), 0.0);
  EXPECT_EQ(fold.end->at("C.x"), 2.0);  // another process: never moved
  EXPECT_TRUE(post_holds(info(), "A", motion(info(), "A", "Fold"), start, *fold.end, {}));

  // RotateAndGrab's post reached(c1, b1, a1, 0.35): b1 <= 0 && b == b1 + d || b1 > 0 && b == b1 - d.
  const frontend::MotionDecl& grab = motion(info(), "A", "RotateAndGrab");
  const std::map<std::string, Value> args = {{"c0", 0.1}, {"b0", 0.2}, {"a0", 0.5},
                                             {"c1", -0.7}, {"b1", -1.0}, {"a1", 1.2}};
  const PostSearch r = timed("RotateAndGrab(...)", info(), "A", grab, start, args);
  ASSERT_TRUE(r.end) << r.error;
  EXPECT_NEAR(r.end->at("A.a"), 1.2, kEps);
  EXPECT_NEAR(r.end->at("A.b"), -1.0 + 0.35, kEps);
  EXPECT_NEAR(r.end->at("A.c"), -0.7, kEps);
  EXPECT_TRUE(post_holds(info(), "A", grab, start, *r.end, args));
}

TEST_F(NearestPostFetch, ArmMoveToReachesATargetThroughTheKinematics) {
  // MoveTo: no `modifies` (every joint), post dist(tip, target) <= 0.01, the tip through three frames.
  const frontend::MotionDecl& m = motion(info(), "A", "MoveTo");
  const StateValues start = state(0, 0, 0);
  const std::map<std::string, Value> args = {{"target", PointValue{{0.2, 0.1, 0.45}}}};
  const PostSearch r = timed("MoveTo((0.2, 0.1, 0.45))", info(), "A", m, start, args);
  ASSERT_TRUE(r.end) << r.error;
  EXPECT_TRUE(post_holds(info(), "A", m, start, *r.end, args));
  for (const char* key : {"A.a", "A.b"}) {
    EXPECT_LE(std::fabs(r.end->at(key)), kMaxAB) << key;  // within the declared ranges
  }
  EXPECT_EQ(r.end->at("C.x"), 0.0);
}

TEST_F(NearestPostFetch, PostTrueAtTheStartOrNoPostKeepsTheStart) {
  const StateValues start = state(0.3, 0.1, 1.0);
  const PostSearch same = nearest_post(info(), "C", motion(info(), "C", "SetAngleCart"), start, {{"phi", 1.0}}, kEps);
  ASSERT_TRUE(same.end);
  EXPECT_EQ(*same.end, start);
  const PostSearch idle = nearest_post(info(), "C", motion(info(), "C", "Idle"), start, {}, kEps);
  ASSERT_TRUE(idle.end);
  EXPECT_EQ(*idle.end, start);
}

TEST_F(NearestPostFetch, UnsatisfiablePostIsAnErrorNamingTheMotion) {
  // theta is declared between -pi and pi: theta == 5 cannot hold.
  const StateValues start = state(0, 0, 0);
  const PostSearch r = timed("SetAngleCart(5) (unsatisfiable)", info(), "C", motion(info(), "C", "SetAngleCart"),
                             start, {{"phi", 5.0}});
  EXPECT_FALSE(r.end);
  EXPECT_NE(r.error.find("'SetAngleCart'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("'C'"), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("'theta'"), std::string::npos) << r.error;

  const PostSearch turntable = nearest_post(info(), "A", motion(info(), "A", "SetAngleTurntable"), start,
                                            {{"phi0", 0.0}, {"phi1", 4.0}}, kEps);
  EXPECT_FALSE(turntable.end);
  EXPECT_NE(turntable.error.find("motion 'SetAngleTurntable' of process 'A'"), std::string::npos) << turntable.error;
}

TEST_F(NearestPostFetch, Deterministic) {
  const StateValues start = state(0, 0, 0);
  const std::map<std::string, Value> args = {{"target", PointValue{{0.2, 0.1, 0.45}}}};
  const frontend::MotionDecl& m = motion(info(), "A", "MoveTo");
  const PostSearch a = nearest_post(info(), "A", m, start, args, kEps);
  const PostSearch b = nearest_post(info(), "A", m, start, args, kEps);
  ASSERT_TRUE(a.end) << a.error;
  ASSERT_TRUE(b.end);
  EXPECT_EQ(*a.end, *b.end);  // bit for bit
  const PostSearch c = nearest_post(info(), "C", motion(info(), "C", "SetAngleCart"), start, {{"phi", 5.0}}, kEps);
  const PostSearch d = nearest_post(info(), "C", motion(info(), "C", "SetAngleCart"), start, {{"phi", 5.0}}, kEps);
  EXPECT_EQ(c.error, d.error);
}

TEST(NearestPost, HandoverCarrierOnARotatedMount) {
  // The Carrier stands on world.m1 (translated, rotz(pi)): MoveCart's post `== 0` holds within eps there.
  const auto loaded = load("models/handover/as-intended.pgcdm");
  ASSERT_TRUE(loaded->info) << all_diagnostics(loaded->diags);
  const frontend::ModelInfo& info = *loaded->info;
  const StateValues start = {{"Carrier.x", 0}, {"Carrier.y", 0}, {"Carrier.theta", 0}, {"Cart.x", 0},
                             {"Cart.y", 0},    {"Cart.theta", 0}, {"Arm.a", kMaxAB},     {"Arm.b", -kMaxAB},
                             {"Arm.c", 0},     {"Arm.dummy", 0}};
  const frontend::MotionDecl& m = motion(info, "Carrier", "MoveCart");
  const std::map<std::string, Value> args = {{"x0", 0.0}, {"y0", 0.0}, {"t", 0.0}, {"delta", 0.5}};
  const PostSearch r = timed("Carrier MoveCart(0, 0, 0, 0.5)", info, "Carrier", m, start, args);
  ASSERT_TRUE(r.end) << r.error;
  EXPECT_NEAR(r.end->at("Carrier.x"), 0.5, kEps);
  EXPECT_NEAR(r.end->at("Carrier.y"), 0.0, kEps);
  EXPECT_TRUE(post_holds(info, "Carrier", m, start, *r.end, args));

  // The arm on the cart: SetAngleCantilever to 2pi/3.
  const frontend::MotionDecl& lift = motion(info, "Arm", "SetAngleCantilever");
  const std::map<std::string, Value> lift_args = {{"phi0", -kMaxAB}, {"phi1", 2 * M_PI / 3}};
  const PostSearch l = timed("Arm SetAngleCantilever(-maxAB, 2pi/3)", info, "Arm", lift, start, lift_args);
  ASSERT_TRUE(l.end) << l.error;
  EXPECT_NEAR(l.end->at("Arm.b"), 2 * M_PI / 3, kEps);
  EXPECT_EQ(l.end->at("Arm.a"), kMaxAB);
}

constexpr const char* kSmall = R"(
type Bot {
  state x between -3 and 3;
  state y;
  input w;
  frame pose = root * translate(x, y, 0);
  footprint own = sphere(pose, 0.1);
  motion Out() { modifies x; post x >= 1 || x <= -1; }
  motion Follow() { modifies x; post x == w + 1; }
  motion Strict() { modifies x; post x > 2; }
  motion Never() { modifies x, y; post x > 1 && x < 0; }
  motion Circle() { modifies x, y; post x * x + y * y == 4 && y < 0 - 1; }
  motion Back() { modifies x; post x == start(x) - 1; }
  motion Far() { modifies x; post x * x == 4 && x < 0; }
  motion Pinned(p: point) { modifies x, y; post dist(origin(pose), p) <= 0; }
}
world { mount m = translate(0.1, 0.2, 0) * rotz(0.7); }
process B : Bot on world.m program { Out(); }
)";

TEST(NearestPost, SmallPosts) {
  const auto loaded = from_text(kSmall);
  ASSERT_TRUE(loaded->info) << all_diagnostics(loaded->diags);
  const frontend::ModelInfo& info = *loaded->info;
  auto run = [&](const std::string& name, StateValues start, const std::map<std::string, Value>& args = {}) {
    return timed(name, info, "B", motion(info, "B", name), start, args);
  };
  // The nearest side of a disjunction.
  EXPECT_NEAR(run("Out", {{"B.x", 0.2}, {"B.y", 0}}).end.value().at("B.x"), 1.0, 1e-9);
  EXPECT_NEAR(run("Out", {{"B.x", -0.3}, {"B.y", 0}}).end.value().at("B.x"), -1.0, 1e-9);
  // An input is read, never moved.
  const PostSearch f = run("Follow", {{"B.x", 0}, {"B.y", 0}, {"B.w", 0.5}});
  ASSERT_TRUE(f.end) << f.error;
  EXPECT_NEAR(f.end->at("B.x"), 1.5, 1e-9);
  EXPECT_EQ(f.end->at("B.w"), 0.5);
  // A strict comparison: beyond the bound, by very little.
  const PostSearch s = run("Strict", {{"B.x", 0}, {"B.y", 0}});
  ASSERT_TRUE(s.end) << s.error;
  EXPECT_GT(s.end->at("B.x"), 2.0);
  EXPECT_LT(s.end->at("B.x"), 2.0 + 1e-6);
  // start(v): at the start state.
  const PostSearch b = run("Back", {{"B.x", 0.75}, {"B.y", 0}});
  ASSERT_TRUE(b.end) << b.error;
  EXPECT_NEAR(b.end->at("B.x"), -0.25, 1e-9);
  // Unsatisfiable, and unbounded y: an error.
  const PostSearch n = run("Never", {{"B.x", 0}, {"B.y", 0}});
  EXPECT_FALSE(n.end);
  EXPECT_NE(n.error.find("motion 'Never' of process 'B'"), std::string::npos) << n.error;
  // A nonlinear post whose satisfying states are away from the start.
  const PostSearch c = run("Circle", {{"B.x", 0}, {"B.y", 0.5}});
  ASSERT_TRUE(c.end) << c.error;
  EXPECT_NEAR(c.end->at("B.x") * c.end->at("B.x") + c.end->at("B.y") * c.end->at("B.y"), 4.0, 1e-8);
  EXPECT_LT(c.end->at("B.y"), -1.0);
  // Two conjuncts that pull x = 1 apart (x * x == 4 towards 2, x < 0 below 0): -2, from whichever start.
  const PostSearch far = run("Far", {{"B.x", 1}, {"B.y", 0}});
  ASSERT_TRUE(far.end) << far.error;
  EXPECT_NEAR(far.end->at("B.x"), -2.0, 1e-9);
}

TEST(NearestPost, ANonStrictPinThatFloatingPointMissesIsNeverAccepted) {
  // On a rotated mount, `dist(pos, p) <= 0` needs the frame's rounding to give p exactly. Whatever the
  // search returns, evaluate() accepts it; where no double does, it is an error, not an approximation.
  const auto loaded = from_text(kSmall);
  ASSERT_TRUE(loaded->info) << all_diagnostics(loaded->diags);
  const frontend::ModelInfo& info = *loaded->info;
  const frontend::MotionDecl& m = motion(info, "B", "Pinned");
  int found = 0;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, 0.2, 0), Eigen::Vector3d(1.3, 0.9, 0),
                                   Eigen::Vector3d(std::sqrt(2.0), std::cbrt(3.0), 0)}) {
    const StateValues start = {{"B.x", 0}, {"B.y", 0}};
    const std::map<std::string, Value> args = {{"p", PointValue{p}}};
    const PostSearch r = timed("Pinned", info, "B", m, start, args);
    if (r.end) {
      ++found;
      EXPECT_TRUE(post_holds(info, "B", m, start, *r.end, args));
    } else {
      EXPECT_NE(r.error.find("motion 'Pinned' of process 'B'"), std::string::npos) << r.error;
    }
  }
  EXPECT_GE(found, 1);  // the mount's own origin at least: x = y = 0
}

}  // namespace
}  // namespace pgcd::runtime
