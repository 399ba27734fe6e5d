// pgcd-mc --collisions on the paper's experiments: every as-intended model is proved in full;
// every as-published model is refuted where the fact sheet (§6) shows a real violation, and each witness
// is re-checked here with the numeric evaluator (Eigen, geometry/evaluator.h), independently of the
// solver and of the enclosures; mutants of the as-intended models are refuted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "collisions_support.h"
#include "model_test_support.h"
#include "pgcd/cli/run.h"
#include "pgcd/checker/check.h"
#include "pgcd/checker/motion_paths.h"
#include "pgcd/geometry/collisions.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/shape_membership.h"

namespace pgcd::geometry {
namespace {

using frontend::testing::load_and_check;
using frontend::testing::source_root;

using testing::run_collisions;
using Run = testing::CollisionRun;

std::string not_proved(const CollisionReport& r) {
  std::ostringstream s;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.results[i].verdict == VcVerdict::Proved) continue;
    s << to_string(r.results[i].verdict) << " " << r.set.vcs[i].id << ": " << r.set.vcs[i].title << "\n   " << r.results[i].how
      << "\n";
  }
  for (const frontend::Diagnostic& e : r.set.errors) s << e;  // the clang form, with its own newline
  return s.str();
}

std::string model_path(const std::string& experiment, const std::string& version) {
  return (source_root() / "models" / experiment / (version + ".pgcdm")).string();
}

// The bundled models are checked once per test run (several tests read the same report).
std::shared_ptr<Run> bundled(const std::string& experiment, const std::string& version) {
  static std::map<std::string, std::shared_ptr<Run>> cache;
  const std::string path = model_path(experiment, version);
  auto& run = cache[path];
  if (!run) run = run_collisions(path);
  return run;
}

const std::vector<std::string> kExperiments{"fetch", "handover", "twist-and-turn", "underpass"};

// ---------------------------------------------------------------- independent re-check of witnesses

struct NumericState {
  StateValues current, start;
};

NumericState numeric_state(const VcWitness& w) {
  NumericState s;
  for (const auto& [name, value] : w.state) {
    const auto at = name.find('@');
    if (at == std::string::npos) s.current[name] = value;
    else if (name.compare(at, std::string::npos, "@start") == 0) s.start[name.substr(0, at)] = value;
  }
  // What no motion of the round modifies is its start value (the frame rule, by substitution: vc.h).
  for (const auto& [name, value] : s.start) s.current.emplace(name, value);
  return s;
}

// The motion parameters of a combination entry, as numeric values (points in the parameter's frame).
std::map<std::string, Value> numeric_bindings(ModelEvaluator& ev, const frontend::ResolvedProcess& p,
                                             const frontend::MotionDecl& m, const checker::ComboEntry& e) {
  std::map<std::string, Value> b;
  std::size_t k = 0;
  for (const frontend::MotionParam& param : m.params) {
    if (param.sort == frontend::Sort::Scalar) {
      b[param.name.text] = e.args.at(k++).value();
      continue;
    }
    const Eigen::Vector3d local(e.args.at(k).value(), e.args.at(k + 1).value(), e.args.at(k + 2).value());
    k += 3;
    frontend::Diagnostic err;
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    if (!(param.frame && param.frame->text == "world")) {
      frame = *ev.frame(p.decl->name.text, param.frame ? param.frame->text : "root", &err);
    }
    if (param.sort == frontend::Sort::Point) b[param.name.text] = PointValue{frame * local};
    else b[param.name.text] = VectorValue{frame.linear() * local};
  }
  return b;
}

// The footprint of `component` in VC `vc`, placed numerically at the witness state; nullopt when this
// re-check does not cover the case (a parked process).
std::optional<PlacedShape> numeric_footprint(const frontend::ModelInfo& info, const CollisionReport& r, const Vc& vc,
                                             const std::string& component, bool own, const NumericState& s) {
  ModelEvaluator ev(info, s.current);
  ev.set_start_state(s.start);
  frontend::Diagnostic err;
  for (const frontend::ObstacleDecl* o : info.obstacles) {
    if (o->name.text != component) continue;
    if (o->place.component || o->place.mount) return std::nullopt;  // on the world only, here
    const auto v = ev.evaluate(*o->shape, "", &err);
    if (!v || !std::holds_alternative<PlacedShape>(*v)) return std::nullopt;
    return std::get<PlacedShape>(*v);
  }
  const frontend::ResolvedProcess* p = info.process(component);
  if (!p) return std::nullopt;
  const frontend::Expr* expr = nullptr;
  std::map<std::string, Value> bindings;
  if (own || vc.kind == VcKind::Abstraction) {
    expr = own ? p->type->own->shape.get() : p->type->abstract->shape.get();
  } else {
    const checker::Combination& c = r.set.combinations.at(vc.combination);
    const auto e = std::find_if(c.begin(), c.end(), [&](const checker::ComboEntry& x) { return x.process == component; });
    if (e == c.end() || !e->motion) return std::nullopt;
    const frontend::MotionDecl& m = *p->type->motions.at(*e->motion);
    const frontend::FootprintRole role = vc.kind == VcKind::PreCollision || vc.kind == VcKind::PreContainment ? frontend::FootprintRole::Pre
                                         : vc.kind == VcKind::InvCollision || vc.kind == VcKind::InvContainment ? frontend::FootprintRole::Inv
                                                                                                                  : frontend::FootprintRole::Post;
    expr = frontend::motion_footprint(m, role);
    if (!expr) expr = p->type->abstract ? p->type->abstract->shape.get() : p->type->own->shape.get();
    bindings = numeric_bindings(ev, *p, m, *e);
  }
  const auto v = ev.evaluate(*expr, component, &err, bindings);
  EXPECT_TRUE(v) << err;
  if (!v || !std::holds_alternative<PlacedShape>(*v)) return std::nullopt;
  return std::get<PlacedShape>(*v);
}

// Re-checks every refuted footprint VC's witness point numerically: in both footprints (collisions) or in
// the first and not the second (containment). Returns how many were re-checked.
int recheck_footprint_witnesses(const frontend::ModelInfo& info, const CollisionReport& r) {
  int checked = 0;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    const Vc& vc = r.set.vcs[i];
    const VcResult& res = r.results[i];
    if (res.verdict != VcVerdict::Refuted || (vc_shape(vc.kind) != VcShape::Disjoint && vc_shape(vc.kind) != VcShape::Contained)) continue;
    EXPECT_TRUE(res.witness && res.witness->point) << vc.id;
    if (!res.witness || !res.witness->point) continue;
    const NumericState s = numeric_state(*res.witness);
    Eigen::Vector3d point((*res.witness->point)[0], (*res.witness->point)[1], (*res.witness->point)[2]);
    if (vc.kind == VcKind::Abstraction) {
      // The abstraction VC speaks of the process's own frame; the evaluator places it in the world (its
      // ancestors at the witness state, where the VC leaves them at 0): move the point along.
      ModelEvaluator ev(info, s.current);
      frontend::Diagnostic err;
      const auto root = ev.frame(vc.first, "root", &err);
      EXPECT_TRUE(root) << err;
      if (!root) continue;
      point = *root * point;
    }
    const bool contained = vc_shape(vc.kind) == VcShape::Contained;
    const auto a = numeric_footprint(info, r, vc, vc.first, contained, s);
    const auto b = numeric_footprint(info, r, vc, vc.second, false, s);
    if (!a || !b) continue;
    const auto in_a = contains(*a, point);
    const auto in_b = contains(*b, point);
    if (!in_a || !in_b) continue;  // a hull: no numeric membership
    EXPECT_TRUE(*in_a) << vc.id << ": the witness point is not in " << vc.first << "'s footprint";
    if (contained) EXPECT_FALSE(*in_b) << vc.id << ": the witness point is inside the outer footprint";
    else EXPECT_TRUE(*in_b) << vc.id << ": the witness point is not in " << vc.second << "'s footprint";
    ++checked;
  }
  return checked;
}

int refuted_matching(const CollisionReport& r, const std::string& id_regex, const std::string& title_part = "") {
  const std::regex re(id_regex);
  int n = 0;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.results[i].verdict == VcVerdict::Refuted && std::regex_match(r.set.vcs[i].id, re) &&
        r.set.vcs[i].title.find(title_part) != std::string::npos) {
      ++n;
    }
  }
  return n;
}

// ---------------------------------------------------------------- the experiments

class AsIntended : public ::testing::TestWithParam<std::string> {};

TEST_P(AsIntended, EveryVcIsProved) {
  const auto run = bundled(GetParam(), "as-intended");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_GT(r.summary.vcs, 20u);
  EXPECT_EQ(r.summary.refuted, 0u) << not_proved(r);
  EXPECT_EQ(r.summary.unknown, 0u) << not_proved(r);
  EXPECT_EQ(r.summary.proved, r.summary.vcs);
  EXPECT_TRUE(r.set.errors.empty()) << not_proved(r);
}

INSTANTIATE_TEST_SUITE_P(Experiments, AsIntended, ::testing::ValuesIn(kExperiments));

class AsPublished : public ::testing::TestWithParam<std::string> {};

// Each as-published model is refuted where the fact sheet (§6) shows a real violation, with witnesses
// that are re-checked numerically. One test per model, so each model is checked once per ctest run.
TEST_P(AsPublished, TheFactSheetViolationsAreRefuted) {
  const auto run = bundled(GetParam(), "as-published");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_GT(r.summary.refuted, 0u);
  EXPECT_GT(recheck_footprint_witnesses(*run->checked->info, r), 0);
  // §6 item 1: the published AbsArm is not an over-approximation of the arm, in every experiment (at
  // the folded pose the base-rim point (0.13, 0, 0.229) of the mount frame is outside the half-ball).
  EXPECT_EQ(refuted_matching(r, "abstraction/(A|Arm)"), 1) << not_proved(r);
  if (GetParam() == "fetch" || GetParam() == "underpass") {
    // Every VC decided. The arm's footprint leaves its published half-ball where both joints are at
    // -13π/18 (the upper arm's rim at the shoulder lies 0.296 from the mount, the half-ball's radius there
    // is 0.278): the witness search must look at the boxes that could not be split, at that corner, before
    // the large boxes the budget left (it looked at those first and left these VCs unknown).
    EXPECT_EQ(r.summary.unknown, 0u) << not_proved(r);
    const std::string containment = GetParam() == "fetch" ? "c3/(inv|post)-containment/A|c4/(pre|inv)-containment/A" : "c13/inv-containment/Arm";
    EXPECT_EQ(refuted_matching(r, containment), GetParam() == "fetch" ? 4 : 1) << not_proved(r);
    // Found on the way down to that corner, where the boxes split one after another with none decided
    // (the witness probe of the footprint search): 29 boxes each in Fetch, where the search went on to
    // the eighth stuck box and took 150.
    if (GetParam() == "fetch") {
      const std::regex re(containment);
      for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
        if (std::regex_match(r.set.vcs[i].id, re)) {
          EXPECT_LT(r.results[i].boxes, 64u) << r.set.vcs[i].id;
        }
      }
    }
  }
  if (GetParam() == "handover") {
    // §6 item 3: the carts overlap (the Carrier's mount at (1, 0) puts its box into the Cart's cylinders).
    EXPECT_GE(refuted_matching(r, "c[0-9]+/(pre|inv|post)-collision/Cart/Carrier"), 1) << not_proved(r);
  }
  if (GetParam() == "twist-and-turn") {
    // §6 item 2: C2 claims the Carrier ends at (0.5, 0.5); the Swipe's post does not put it there.
    EXPECT_GE(refuted_matching(r, "c[0-9]+/post-implies-next/Carrier/C2.*"), 1) << not_proved(r);
  }
  if (GetParam() == "underpass") {
    // §6 item 2: A5 to A11 claim a = 13π/18 while the program leaves a = −π/9 after A2.
    EXPECT_GE(refuted_matching(r, "c[0-9]+/post-implies-next/Arm/A5.*"), 1) << not_proved(r);
  }
}

INSTANTIATE_TEST_SUITE_P(Experiments, AsPublished, ::testing::ValuesIn(kExperiments));

// ---------------------------------------------------------------- the fleet family (bench/families)

// models/fleet: carts that take turns at a crossing, every odd one carrying an arm. Proved in full; with
// --collide the last cart drives at once and exactly one VC is refuted, the last cart against cart 1 while
// cart 1 drives, with a witness the numeric evaluator confirms.
TEST(Fleet, TheTurnTakingFleetIsProvedAndTheCollidingOneRefutedOnce) {
  const auto proved = run_collisions((source_root() / "models/fleet/n4/fleet.pgcdm").string());
  ASSERT_TRUE(proved->report);
  EXPECT_EQ(proved->report->summary.proved, proved->report->summary.vcs) << not_proved(*proved->report);
  // Every pair is accounted for: 560 VCs and pairs apart together (before the broad phase took the pairs
  // apart out of the VCs, there were 560 VCs); only the pairs whose bounds meet are VCs.
  EXPECT_EQ(proved->report->summary.vcs + proved->report->summary.pairs_apart, 560u);
  EXPECT_GT(proved->report->summary.pairs_apart, proved->report->summary.vcs);

  const auto collide = run_collisions((source_root() / "models/fleet/n4-collide/fleet.pgcdm").string());
  ASSERT_TRUE(collide->report);
  const CollisionReport& r = *collide->report;
  EXPECT_EQ(r.summary.refuted, 1u) << not_proved(r);
  EXPECT_EQ(r.summary.unknown, 0u) << not_proved(r);
  EXPECT_EQ(refuted_matching(r, "c1/inv-collision/C1/C4"), 1) << not_proved(r);
  EXPECT_EQ(recheck_footprint_witnesses(*collide->checked->info, r), 1);
}

// ---------------------------------------------------------------- mutants of the as-intended models

// Copies an experiment to a temporary folder (models/robots too, for the imports), applies each edit to its
// file, and runs the collisions check on the copied model (the as-intended one unless `version` says).
using Edit = std::pair<std::string, std::function<std::string(std::string)>>;
std::shared_ptr<Run> run_mutant(const std::string& experiment, const std::vector<Edit>& edits, bool expect_ok = true,
                                const std::string& version = "as-intended") {
  namespace fs = std::filesystem;
  std::string key;
  for (const auto& [file, edit] : edits) key += file + edit(file);
  const fs::path dir = fs::temp_directory_path() / ("pgcd-mutant-" + std::to_string(::getpid()) + "-" + experiment + "-" +
                                                     std::to_string(std::hash<std::string>{}(key)));
  fs::remove_all(dir);
  fs::create_directories((dir / "models" / experiment).parent_path());  // "fleet/n4": its parent too
  fs::copy(source_root() / "models" / "robots", dir / "models" / "robots", fs::copy_options::recursive);
  fs::copy(source_root() / "models" / experiment, dir / "models" / experiment, fs::copy_options::recursive);
  for (const auto& [file, edit] : edits) {
    const fs::path target = dir / "models" / experiment / file;
    std::ifstream in(target);
    std::stringstream text;
    text << in.rdbuf();
    const std::string original = text.str();
    const std::string changed = edit(original);
    EXPECT_NE(changed, original) << "the mutation did not apply to " << file;
    std::ofstream(target) << changed;
  }
  return run_collisions((dir / "models" / experiment / (version + ".pgcdm")).string(), expect_ok);
}

std::shared_ptr<Run> run_mutant(const std::string& experiment, const std::string& file,
                                const std::function<std::string(std::string)>& edit, bool expect_ok = true,
                                const std::string& version = "as-intended") {
  return run_mutant(experiment, std::vector<Edit>{{file, edit}}, expect_ok, version);
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Mutants, AnObstacleInTheCarriersPathIsHit) {
  const auto run = run_mutant("handover", "as-intended.pgcdm", [](std::string t) {
    return t + "\nobstacle crate = box(world, point(0.75, 0, 0.05), vector(0.03, 0.03, 0.05));\n";
  });
  ASSERT_TRUE(run->report);
  EXPECT_GE(refuted_matching(*run->report, ".*-collision/Carrier/crate"), 1) << not_proved(*run->report);
  EXPECT_GT(recheck_footprint_witnesses(*run->checked->info, *run->report), 0);
}

// A pillar moved into cart 1's lane of the fleet: every pair VC of cart 1 and that obstacle reads the
// obstacle's membership formula, built once for the whole model (and the pillar's bounds once per phase),
// and the broad phase must not take the pair as apart. Lifted 2 m above the floor, clear of the carts,
// the same model is proved.
TEST(Mutants, APillarInAFleetLaneIsHit) {
  const auto pillar = [](const std::string& at) {
    return [at](std::string t) {
      const std::string from = "obstacle pillar4 = box(world, point(-4, -4, 0.5), vector(0.2, 0.2, 0.5));";
      return replace_once(t, from, "obstacle pillar4 = box(world, point(1.5, -0.5, " + at + "), vector(0.05, 0.05, 0.05));");
    };
  };
  const auto hit = run_mutant("fleet/n4", "fleet.pgcdm", pillar("0.1"), true, "fleet");
  ASSERT_TRUE(hit->report);
  EXPECT_GE(refuted_matching(*hit->report, "c[0-9]+/(pre|inv|post)-collision/C1/pillar4"), 1) << not_proved(*hit->report);
  EXPECT_GT(recheck_footprint_witnesses(*hit->checked->info, *hit->report), 0);
  const auto clear = run_mutant("fleet/n4", "fleet.pgcdm", pillar("2.0"), true, "fleet");
  ASSERT_TRUE(clear->report);
  EXPECT_EQ(clear->report->summary.proved, clear->report->summary.vcs) << not_proved(*clear->report);
}

TEST(Mutants, AnEnlargedFootprintCollides) {
  // The Carrier three times as long: at the handover spot it reaches into the Cart.
  const auto run = run_mutant("handover", "as-intended.pgcdm", [](std::string t) {
    return replace_once(t, "process Carrier : RepairedCarrier on", "process Carrier : RepairedCarrier(length = 0.6) on");
  });
  ASSERT_TRUE(run->report);
  EXPECT_GE(refuted_matching(*run->report, ".*-collision/Cart/Carrier"), 1) << not_proved(*run->report);
  EXPECT_GT(recheck_footprint_witnesses(*run->checked->info, *run->report), 0);
}

TEST(Mutants, AFalseAnnotationIsRefuted) {
  const auto run = run_mutant("handover", "as-intended.pgcdm", [](std::string t) {
    return replace_once(t, "B1, B2, B3: theta == 0 && x == 0.3 && y == 0;", "B1, B2, B3: theta == 0 && x == 0.35 && y == 0;");
  });
  ASSERT_TRUE(run->report);
  EXPECT_GE(refuted_matching(*run->report, ".*/post-implies-next/Cart/B1.*"), 1) << not_proved(*run->report);
}

// Without the Carrier's wait for the Cart's OK, the Carrier drives back while the arm still holds out:
// two motions in the same round, so the carts' combinations change; the communication check or a VC
// must object.
TEST(Mutants, ARemovedWaitIsCaught) {
  const auto run = run_mutant("handover", "carrier.pgcd", [](std::string t) {
    return replace_once(t, "C1: receive(Idle) {\n  case OK() => skip;\n}\n", "C1: Idle;\n");
  }, false);
  const bool stopped = run->communication.verdict != checker::Verdict::Ok;
  const bool refuted = run->report && run->report->summary.refuted > 0;
  EXPECT_TRUE(stopped || refuted) << (run->report ? not_proved(*run->report) : std::string("no report"));
}


// ---------------------------------------------------------------- payloads as terms (SEMANTICS §3)

// The first entry of `process` whose motion is `motion`, in the report's combinations.
const checker::ComboEntry* entry_with(const CollisionReport& r, const std::string& process, const std::string& motion) {
  for (const checker::Combination& c : r.set.combinations)
    for (const checker::ComboEntry& e : c)
      if (e.process == process && e.motion == motion) return &e;
  return nullptr;
}

// The arm, riding on the cart, sends the park point in its own frame; the cart drives to it; the cart
// sends the grab point in its frame. Both reach the motions as terms over the sender's frame.
TEST(Payloads, PointsSentFromAnotherFrameAreProvedThroughTheShift) {
  const auto run = bundled("fetch-payloads", "model");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(r.summary.proved, r.summary.vcs) << not_proved(r);
  const checker::ComboEntry* move = entry_with(r, "C", "MoveFromTo");
  ASSERT_NE(move, nullptr);
  ASSERT_EQ(move->arg_frames.size(), 2u);
  EXPECT_EQ(move->arg_frames[1].process, "A");  // (2, 0, -0.09) in the arm's frame: (2, 0, 0) in the world
  const checker::ComboEntry* grab = entry_with(r, "A", "Grab");
  ASSERT_NE(grab, nullptr);
  ASSERT_EQ(grab->arg_frames.size(), 1u);
  EXPECT_EQ(grab->arg_frames[0].process, "C");
}

// Read unshifted, (2, 0, -0.09) would be 9 cm under the floor; with the shift it is on it. Dropping the
// mount height from the payload puts the park point 9 cm above the floor, which MoveFromTo's pre refuses.
TEST(Payloads, AShiftedPointOffTheFloorIsRefuted) {
  const auto run = run_mutant("fetch-payloads", "arm.pgcd", [](std::string t) {
    return replace_once(t, "send(C, park, Pnt(2, 0, -0.09));", "send(C, park, Pnt(2, 0, 0));");
  }, true, "model");
  ASSERT_TRUE(run->report);
  EXPECT_EQ(refuted_matching(*run->report, "c[0-9]+/precondition/C"), 1) << not_proved(*run->report);
}

// A round between the receive and the use: the arm's frame may have moved, so the point is not known.
// No VC may be refuted on a value the checker made up, and the ones that need it stay unknown.
TEST(Payloads, APointUsedAfterARoundIsUnknownNotRefuted) {
  const std::vector<Edit> edits{
      {"cart.pgcd",
       [](std::string t) {
         return replace_once(t, "C1: m_MoveFromTo(Pnt(0, 0, 0), dst);", "C5: m_Idle;\nC1: m_MoveFromTo(Pnt(0, 0, 0), dst);");
       }},
      {"model.pgcdm", [](std::string t) { return replace_once(t, "  C1: A.a ==", "  C1, C5: A.a =="); }}};
  const auto run = run_mutant("fetch-payloads", edits, true, "model");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  EXPECT_EQ(r.summary.refuted, 0u) << not_proved(r);
  bool pre_unknown = false;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].kind != VcKind::Precondition || r.set.vcs[i].first != "C") continue;
    if (r.results[i].verdict != VcVerdict::Unknown) continue;
    pre_unknown = true;
    EXPECT_NE(r.results[i].how.find("motion arguments the checker does not know"), std::string::npos) << r.results[i].how;
  }
  EXPECT_TRUE(pre_unknown) << not_proved(r);
}

// Runs the collisions check on a model written here, in a temporary folder beside a copy of models/robots
// (for its imports).
std::shared_ptr<Run> run_inline_model(const std::string& name, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgcd-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "models" / "inline");
  fs::copy(source_root() / "models" / "robots", dir / "models" / "robots", fs::copy_options::recursive);
  std::ofstream(dir / "models" / "inline" / "model.pgcdm") << text;
  auto run = run_collisions((dir / "models" / "inline" / "model.pgcdm").string());
  fs::remove_all(dir);
  return run;
}

// Two carts on fixed world mounts: the point D sends in its frame is where it was at the send even after a
// round, so C's MoveFromTo two rounds later still has a known target, (1.5, 0, 0) in the world.
TEST(Payloads, APointBetweenFixedFramesIsKnownAfterARound) {
  const auto run = run_inline_model("fixed-frames", R"(import "../robots/repaired.pgcdm";
world {
  mount m0 = translate(0, 0, 0);
  mount m1 = translate(3, 0, 0);
}
process C : RepairedCart on world.m0 program {
  C0: receive(m_Idle) { case meet(dst) => skip; }
  C1: m_Idle;
  C2: m_MoveFromTo(Pnt(0, 0, 0), dst);
  C3: m_Idle;
}
process D : RepairedCarrier on world.m1 program {
  send(C, meet, Pnt(-1.5, 0, 0));
}
initial C { x = 0; y = 0; theta = 0; }
initial D { x = 0; y = 0; theta = 0; }
annotate C {
  C0, C1, C2: x == 0 && y == 0 && theta == 0;
  C3: x == 1.5 && y == 0;  # the target in the world: D's (-1.5, 0, 0) from its mount at (3, 0, 0)
}
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  const checker::ComboEntry* move = entry_with(r, "C", "MoveFromTo");
  ASSERT_NE(move, nullptr);
  ASSERT_EQ(move->arg_frames.size(), 2u);
  EXPECT_EQ(move->arg_frames[1].process, "D");
  EXPECT_TRUE(move->arg_frames[1].after_round);
  EXPECT_EQ(r.summary.proved, r.summary.vcs) << not_proved(r);
  EXPECT_TRUE(r.set.unknown_values.empty());
  EXPECT_EQ(std::count_if(r.set.vcs.begin(), r.set.vcs.end(), [](const Vc& vc) { return vc.id.find("post-implies-next/C/C3") != std::string::npos; }), 1);
}

// A motion argument is fixed when its motion starts: A aims at Pnt(1, 0, 0) of its own frame, which rides on
// the cart; the cart drives from x = 0 to x = 2 in the same round. The target is x = 1 in the world (where
// A's frame was at the start), not x = 3 (where it is at the end).
TEST(Payloads, AnArgumentInAMovingFrameStaysWhereItWasAtTheStart) {
  const auto run = run_inline_model("start-args", R"(import "../robots/repaired.pgcdm";
type Pointer {
  state aim between -10 and 10;
  footprint own = sphere(root * translate(0, 0, 0.5), 0.01);
  motion Wait() { modifies; }
  motion Aim(target: point) {
    modifies aim;
    post aim == xcoord(target, world);
  }
}
process A : Pointer on C.bed program {
  A0: m_Aim(Pnt(1, 0, 0));
  A1: m_Wait;
}
process C : RepairedCart on world program {
  C0: m_MoveFromTo(Pnt(0, 0, 0), Pnt(2, 0, 0));
  C1: m_Idle;
}
touching A, C;
initial C { x = 0; y = 0; theta = 0; }
initial A { aim = 0; }
# C0's pose holds within eps (also where assumed), which the bed's rotation turns into a little more than
# eps at the target: A1 allows 1e-6.
annotate A { A1: abs(aim - 1) <= 1e-6; }
annotate C { C0: x == 0 && y == 0 && theta == 0; C1: x == 2 && y == 0; }
)");
  ASSERT_TRUE(run->report);
  const CollisionReport& r = *run->report;
  int checked = 0;
  for (std::size_t i = 0; i < r.set.vcs.size(); ++i) {
    if (r.set.vcs[i].id.find("post-implies-next/A/A1") == std::string::npos) continue;
    ++checked;
    EXPECT_EQ(r.results[i].verdict, VcVerdict::Proved) << r.results[i].how;
  }
  EXPECT_EQ(checked, 1) << not_proved(r);
}

// ---------------------------------------------------------------- the command line

namespace cli_tests {

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun pgcd_mc(std::vector<std::string> args) {
  std::ostringstream out, err;
  CliRun r;
  r.status = ::pgcd::cli::run(args, out, err, false);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::string model(const std::string& experiment, const std::string& version) { return model_path(experiment, version); }

TEST(CollisionsCli, ARefutedModelExitsOneWithWitnessesAndPictures) {
  namespace fs = std::filesystem;
  const fs::path svg = fs::temp_directory_path() / ("pgcd-svg-" + std::to_string(::getpid()));
  const fs::path smt = fs::temp_directory_path() / ("pgcd-smt2-" + std::to_string(::getpid()));
  fs::remove_all(svg);
  fs::remove_all(smt);
  const CliRun r = pgcd_mc({"--collisions", model("handover", "as-published"), "--quiet", "--svg", svg.string(),
                            "--emit-smt2", smt.string()});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.out.find("REFUTED"), std::string::npos);
  EXPECT_NE(r.out.find("witness: "), std::string::npos);
  EXPECT_NE(r.out.find("footprints at the witness:\n           Cart (inv footprint of MoveCart):\n             box_corners"),
            std::string::npos);
  // 169 pairs and VCs: 16 pairs proved apart by the broad phase, the others VCs.
  EXPECT_NE(r.out.find("summary: 153 VCs"), std::string::npos) << r.out.substr(r.out.size() > 400 ? r.out.size() - 400 : 0);
  EXPECT_NE(r.out.find("broad phase: 16 more pairs of footprints proved disjoint"), std::string::npos);
  EXPECT_NE(r.out.find("eps = 1e-09"), std::string::npos);
  EXPECT_NE(r.out.find("verdict: refuted"), std::string::npos);
  int pictures = 0;
  for (const auto& f : fs::directory_iterator(svg)) {
    std::ifstream in(f.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str().rfind("<?xml", 0), 0u) << f.path();
    EXPECT_NE(text.str().find("top view"), std::string::npos);
    EXPECT_NE(text.str().find("side view"), std::string::npos);
    ++pictures;
  }
  EXPECT_GT(pictures, 10);
  int queries = 0;
  for (const auto& f : fs::directory_iterator(smt)) {
    std::ifstream in(f.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("(check-sat)"), std::string::npos) << f.path();
    ++queries;
  }
  EXPECT_GT(queries, 100);
  fs::remove_all(svg);
  fs::remove_all(smt);
}

TEST(CollisionsCli, JsonIsOneObjectWithEveryVc) {
  const CliRun r = pgcd_mc({"--collisions", model("handover", "as-published"), "--json", "--quiet"});
  EXPECT_EQ(r.status, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "collisions");
  EXPECT_EQ(j["verdict"], "refuted");
  EXPECT_EQ(j["communication"]["verdict"], "ok");
  EXPECT_EQ(j["summary"]["vcs"].get<std::size_t>(), j["vcs"].size());
  std::size_t refuted = 0, with_witness = 0;
  for (const auto& vc : j["vcs"]) {
    if (vc["verdict"] != "refuted") continue;
    ++refuted;
    if (vc.contains("witness")) ++with_witness;
  }
  EXPECT_EQ(refuted, j["summary"]["refuted"].get<std::size_t>());
  EXPECT_GT(with_witness, 0u);
  // The carts' swept boxes at the witness: the Carrier's in the frame of its mount at (1, 0) facing back.
  bool carts = false;
  for (const auto& vc : j["vcs"]) {
    if (vc["id"] != "c1/inv-collision/Cart/Carrier") continue;
    carts = true;
    ASSERT_EQ(vc["verdict"], "refuted");
    const auto& fps = vc["witness"]["footprints"];
    ASSERT_EQ(fps.size(), 2u);
    EXPECT_EQ(fps[0]["of"], "Cart");
    EXPECT_EQ(fps[1]["role"], "inv footprint of MoveCart");
    EXPECT_EQ(fps[1]["shape"].get<std::string>().rfind("box_corners", 0), 0u);
    EXPECT_NE(fps[1]["shape"].get<std::string>().find("in origin (1, 0, 0)  x (-1, 0, 0)"), std::string::npos);
  }
  EXPECT_TRUE(carts);
}

TEST(CollisionsCli, AProvedModelExitsZero) {
  const CliRun r = pgcd_mc({"--collisions", model("fetch", "as-intended"), "--quiet"});
  EXPECT_EQ(r.status, 0) << r.out.substr(r.out.size() > 2000 ? r.out.size() - 2000 : 0);
  EXPECT_NE(r.out.find("verdict: proved (every VC proved"), std::string::npos);
  EXPECT_EQ(r.out.find("REFUTED"), std::string::npos);
  EXPECT_EQ(r.out.find("unknown "), std::string::npos);
}

TEST(CollisionsCli, ADeadlockStopsBeforeTheVcs) {
  const auto run = run_mutant("handover", "carrier.pgcd", [](std::string t) {
    return replace_once(t, "C1: receive(Idle) {\n  case OK() => skip;\n}\n", "C1: Idle;\n");
  }, false);
  ASSERT_TRUE(run->checked->info);
  // The mutant's folder: the model path the checked model was loaded from.
  const std::string path = run->checked->model->files.back()->file->path;
  const CliRun r = pgcd_mc({"--collisions", path, "--quiet"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("the VCs were not checked"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("summary:"), std::string::npos);
}

}  // namespace cli_tests

}  // namespace
}  // namespace pgcd::geometry

namespace pgcd::geometry {
namespace {

// ---------------------------------------------------------------- the fact sheet's two examples (§6 item 1)

int variable_index(const solver::Context& ctx, const std::string& name) {
  const auto& vars = ctx.variables();
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no variable " << name;
  return 0;
}

// The arm's abstraction VC at the folded pose is satisfiable, and a point at the base rim (0.13, 0, 0.229)
// of the mount frame is a witness: it lies in the arm's base cylinder but not in the published half-ball
// of radius 0.2276.
TEST(FactSheet, TheFoldedArmLeavesItsHalfBallAtTheBaseRim) {
  auto run = run_collisions(model_path("fetch", "as-published"));
  ASSERT_TRUE(run->report);
  CollisionReport& r = *run->report;
  const auto it = std::find_if(r.set.vcs.begin(), r.set.vcs.end(), [](const Vc& vc) { return vc.id == "abstraction/A"; });
  ASSERT_NE(it, r.set.vcs.end());
  solver::Context& ctx = *r.set.ctx;
  const solver::FormulaId outside = ctx.conj({it->hypothesis, it->in_a, ctx.negate(it->in_b)});
  std::vector<double> point(ctx.variables().size(), 0.0);
  point[static_cast<std::size_t>(variable_index(ctx, "A.a"))] = 2.2689280275926285;
  point[static_cast<std::size_t>(variable_index(ctx, "A.b"))] = -2.2689280275926285;
  point[static_cast<std::size_t>(variable_index(ctx, "A.c"))] = 0;
  // Just inside the rim (on the rim itself the membership is a tie that rounding cannot certify).
  point[static_cast<std::size_t>(ctx.term(it->point.c[0]).n)] = 0.1299;
  point[static_cast<std::size_t>(ctx.term(it->point.c[1]).n)] = 0;
  point[static_cast<std::size_t>(ctx.term(it->point.c[2]).n)] = 0.2289;
  EXPECT_TRUE(solver::check_witness(ctx, outside, point, 1e-9));
  // The solver finds a witness by itself with the arm folded.
  solver::Box box = ctx.domain();
  for (const char* v : {"A.a", "A.b", "A.c"}) {
    const auto i = static_cast<std::size_t>(variable_index(ctx, v));
    box[i] = solver::Interval::point(point[i]);
  }
  for (std::size_t i = 0; i < box.size(); ++i) {
    const std::string& name = ctx.variables()[i].name;
    if (name.rfind("A.", 0) != 0 && name.rfind("p.", 0) != 0) box[i] = solver::Interval::point(0);
  }
  for (int k = 0; k < 3; ++k) box[static_cast<std::size_t>(ctx.term(it->point.c[static_cast<std::size_t>(k)]).n)] = solver::Interval(-1, 1);
  const solver::Result s = solver::solve(ctx, outside, box);
  EXPECT_EQ(s.verdict, solver::Verdict::Sat);
}

// "No collision in precondition for Carrier and Cart" in Handover's first combination, in the cd75135
// world where both carts stand at the world origin, is satisfiable: the point (0, 0, 0.05) is in both.
TEST(FactSheet, HandoverCartsAtTheOriginCollideBeforeTheyMove) {
  const auto run = run_mutant("handover", "as-published.pgcdm", [](std::string t) {
    return replace_once(t, "mount m1 = translate(1, 0, 0) * rotz(pi);", "mount m1 = translate(0, 0, 0) * rotz(0);");
  }, true, "as-published");
  ASSERT_TRUE(run->report);
  CollisionReport& r = *run->report;
  const auto it = std::find_if(r.set.vcs.begin(), r.set.vcs.end(), [&](const Vc& vc) {
    return vc.kind == VcKind::PreCollision && vc.first == "Cart" && vc.second == "Carrier" &&
           vc.title.find("B0: MoveCart") != std::string::npos;
  });
  ASSERT_NE(it, r.set.vcs.end());
  EXPECT_EQ(r.results[static_cast<std::size_t>(it - r.set.vcs.begin())].verdict, VcVerdict::Refuted);
  solver::Context& ctx = *r.set.ctx;
  std::vector<double> point(ctx.variables().size(), 0.0);
  point[static_cast<std::size_t>(ctx.term(it->point.c[2]).n)] = 0.05;
  // The arm's annotation at A0 is the folded pose; it plays no part in the two carts' footprints.
  point[static_cast<std::size_t>(variable_index(ctx, "Arm.a"))] = 2.2689280275926285;
  point[static_cast<std::size_t>(variable_index(ctx, "Arm.b"))] = -2.2689280275926285;
  EXPECT_TRUE(solver::check_witness(ctx, ctx.conj({it->hypothesis, it->in_a, it->in_b}), point, 1e-9));
}

}  // namespace
}  // namespace pgcd::geometry
