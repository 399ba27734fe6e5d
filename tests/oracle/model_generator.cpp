#include "model_generator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace pgcd::oracle {
namespace {

// Numbers are printed with at most 17 significant digits, rounded to 1e-3 where they are layout
// values, so that the model files stay readable.
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // the shortest text that reads back as v
  return std::string(buf, r.ptr);
}
double r3(double v) { return std::round(v * 1000) / 1000; }

struct Pose2 {  // a planar root frame: translate(ox, oy, 0) * rotz(rz)
  double ox = 0, oy = 0, rz = 0;
  void to_world(double x, double y, double& wx, double& wy) const {
    wx = ox + std::cos(rz) * x - std::sin(rz) * y;
    wy = oy + std::sin(rz) * x + std::cos(rz) * y;
  }
  void to_local(double wx, double wy, double& x, double& y) const {
    const double dx = wx - ox, dy = wy - oy;
    x = std::cos(rz) * dx + std::sin(rz) * dy;
    y = -std::sin(rz) * dx + std::cos(rz) * dy;
  }
};

struct Proc {
  std::string name;
  bool arm = false;           // an arm on another process's mount; else a mover
  int parent = -1;            // arm: index of the mover it stands on
  int lane = 0;               // mover: its lane
  bool on_mount = false;      // mover: on a world mount (the lane is in the mount)
  Pose2 root;                 // mover: its root frame in the world
  bool has_theta = false, has_input = false, ranged = true;
  double h = 0.3, mount_h = 0.3;
  double L = 0.5, t = 0.05;   // arm length and half-thickness
  double x = 0, y = 0, a = 0; // the planned state (root coordinates)
  std::vector<std::string> body;      // program lines
  std::map<std::string, std::string> annotations;  // label -> formula
  std::vector<std::string> motion_extra;  // extra motion declarations
  bool world_fp_trap = false, ring_trap = false, creep = false, far = false, start_annot = false;
  bool timed = false;         // its moving motions take 2, 3 or 0.5 time units (SEMANTICS §3 Durations)
  double world_fp_x = 0, world_fp_y = 0, world_fp_z = 0;
  std::string annot_style;  // exact, interval, none
};

class Gen {
 public:
  Gen(std::uint64_t seed, const GeneratorProfile& profile) : rng_(seed * 0x9E3779B97F4A7C15ull + 12345), prof_(profile) {}

  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

  std::string run(std::string* features) {
    // Every profile draws the same random numbers in the same order; a profile only changes what some
    // of them decide (so the default profile's seeds give the files they always gave).
    int n = chance(1.0 - prof_.three_processes) ? 2 : 3;
    if (prof_.three_processes <= 0) n = 2;
    std::vector<Proc> ps(n);
    const char* names[] = {"A", "B", "C"};
    int lanes = 0;
    for (int i = 0; i < n; ++i) {
      Proc& p = ps[i];
      p.name = names[i];
      p.annot_style = chance(0.65) ? "exact" : chance(0.75) ? "interval" : "none";
      if (prof_.always_annotated && p.annot_style == "none") p.annot_style = "interval";
      std::vector<int> movers;  // movers before this process that carry no arm yet
      for (int j = 0; j < i; ++j) {
        bool carries = false;
        for (int k = 0; k < i; ++k) carries = carries || (ps[k].arm && ps[k].parent == j);
        if (!ps[j].arm && !carries) movers.push_back(j);
      }
      if (i > 0 && !movers.empty() && chance(0.5)) {
        // An arm on a mover that comes before it (one per mover: two bases on one mount overlap).
        p.arm = true;
        p.parent = movers[pick(static_cast<int>(movers.size()))];
        p.L = r3(uni(0.3, 0.9));
        p.t = r3(uni(0.02, 0.08));
        p.a = r3(uni(-1.2, 1.2));
        continue;
      }
      p.lane = lanes++;
      p.on_mount = chance(0.4);
      p.has_theta = chance(0.2);
      p.has_input = chance(0.15);
      p.ranged = chance(0.9) || prof_.always_ranged;
      p.h = r3(uni(0.15, 0.5));
      p.mount_h = p.h;
      p.x = r3(uni(-3, 3));
      if (p.on_mount) {
        p.root.ox = 0;
        p.root.oy = prof_.lane_spacing * p.lane;
        p.root.rz = chance(0.5) ? 0.0 : r3(uni(-0.3, 0.3));
        p.y = 0;
      } else {
        p.y = prof_.lane_spacing * p.lane;
      }
    }
    for (const Proc& p : ps) initial_[p.name] = p.arm ? std::vector<double>{p.a} : std::vector<double>{p.x, p.y};
    // Traps of the audit, each rare.
    Proc& lead = ps[0];
    const double traps = prof_.traps;
    if (chance(0.05 * traps)) lead.ring_trap = true;
    if (chance(0.04 * traps)) lead.creep = true;
    if (chance(0.04 * traps)) {
      lead.far = true;
      lead.ranged = false;
    }
    bool embedded = false;
    for (Proc& p : ps) {
      if (p.arm && chance(0.08 * traps)) p.world_fp_trap = true;
      if (chance(0.04)) p.start_annot = true;
    }
    for (Proc& p : ps)
      if (!p.arm && chance(0.05 * traps)) {
        p.mount_h = r3(p.h / 2);
        embedded = true;
      }

    std::ostringstream out;
    out << "# Random model for the semantic oracle (tests/oracle/model_generator.cpp).\n";
    bool world_block = false;
    for (const Proc& p : ps) world_block = world_block || (!p.arm && p.on_mount);
    if (world_block) {
      out << "world {\n";
      for (const Proc& p : ps)
        if (!p.arm && p.on_mount)
          out << "  mount m" << p.name << " = translate(" << num(p.root.ox) << ", " << num(p.root.oy) << ", 0) * rotz("
              << num(p.root.rz) << ");\n";
      out << "}\n";
    }

    // Connections: a mover's input fed by an arm's angle.
    std::vector<std::string> connects;
    std::map<int, bool> connected;
    for (int i = 0; i < n; ++i) {
      if (!ps[i].has_input) continue;
      for (int j = 0; j < n; ++j)
        if (ps[j].arm && chance(0.6)) {
          connects.push_back("connect " + ps[j].name + ".a to " + ps[i].name + ".w;");
          connected[i] = true;
          break;
        }
    }

    // Programs: the leader A runs its motions and handshakes with each follower; a follower waits for
    // `go(v)`, moves, answers `done` and after its last handshake either terminates (parks) or idles.
    std::vector<int> handshakes(n, 0);
    for (int j = 1; j < n; ++j) handshakes[j] = ps[j].arm ? 1 + pick(2) : pick(3);
    std::vector<std::string> script;  // leader events: "m" (own motion) or the follower's index "1", "2"
    const int own = 1 + pick(3);
    for (int k = 0; k < own; ++k) script.push_back("m");
    for (int j = 1; j < n; ++j)
      for (int k = 0; k < handshakes[j]; ++k) script.push_back(std::string(1, static_cast<char>('0' + j)));
    std::shuffle(script.begin(), script.end(), rng_);
    if (script.size() > 5) script.resize(5);
    std::vector<int> label_no(n, 0);
    auto label = [&](int i) { return ps[i].name + std::to_string(label_no[i]++); };
    auto annotate = [&](int i, const std::string& l) {
      Proc& p = ps[i];
      if (p.annot_style == "none") return;
      // At most one wrong annotation per model (one in ten models), so that most models can be proved.
      const bool wrong = !wrong_done_ && chance(prof_.wrong_annotation);
      wrong_done_ = wrong_done_ || wrong;
      auto atom = [&](const std::string& var, double v) {
        if (wrong) v += 0.5;
        const std::string lhs = p.start_annot ? "start(" + var + ")" : var;
        if (p.annot_style == "exact") return lhs + " == " + num(v);
        const double d = chance(0.5) && !prof_.wide_intervals ? 0.01 : 0.1;
        return num(v - d) + " <= " + lhs + " && " + lhs + " <= " + num(v + d);
      };
      std::string f;
      if (p.arm) {
        f = atom("a", p.a);
      } else {
        f = atom("x", p.x) + " && " + atom("y", p.y);
        if (p.has_theta) f += " && th == 0";
      }
      p.annotations[l] = f;
    };
    auto mover_target = [&](Proc& p) {
      double tx = r3(uni(-3, 3));
      double ty = p.y;
      if (chance(0.08)) ty = p.y + (chance(0.5) ? 1.5 : -1.5);  // leaves its lane
      if (p.far && chance(0.5)) tx = 2e6;
      return std::pair{tx, r3(ty)};
    };
    auto own_motion = [&](int i, std::vector<std::string>& body) {
      Proc& p = ps[i];
      const std::string l = label(i);
      annotate(i, l);
      if (p.arm) {
        const double phi = r3(uni(-1.4, 1.4));
        body.push_back(l + ": Swing(" + num(phi) + ");");
        if (p.world_fp_trap) record_world_fp(ps, p);
        p.a = phi;
        return;
      }
      auto [tx, ty] = mover_target(p);
      body.push_back(l + ": Go(" + num(tx) + ", " + num(ty) + ");");
      p.x = tx;
      p.y = ty;
    };
    for (const std::string& ev : script) {
      if (ev == "m") {
        own_motion(0, lead.body);
        continue;
      }
      const int j = ev[0] - '0';
      Proc& f = ps[j];
      // The follower's receive, its motion and its answer.
      std::string payload;
      std::string motion;
      if (f.arm) {
        const double phi = r3(uni(-1.4, 1.4));
        payload = num(phi);
        motion = "Swing(v)";
      } else if (chance(0.5)) {
        auto [tx, ty] = mover_target(f);
        (void)ty;
        payload = num(tx);
        motion = "Go(v, " + num(f.y) + ")";
      } else {
        // A point in the leader's root frame: shifted to the follower's (SEMANTICS §3).
        auto [tx, ty] = mover_target(f);
        double wx, wy, lx, ly;
        f.root.to_world(tx, ty, wx, wy);
        lead.root.to_local(wx, wy, lx, ly);
        payload = "Pnt(" + num(lx) + ", " + num(ly) + ", 0)";
        motion = "GoP(v)";
      }
      const std::string fl = label(j);
      annotate(j, fl);
      f.body.push_back(fl + ": receive(" + std::string(f.arm ? "Idle" : "Stay") + ") { case go(v) => skip; }");
      const std::string gl = label(j);
      annotate(j, gl);
      f.body.push_back(gl + ": " + motion + ";");
      // The follower's state after its motion, for the annotations that follow.
      if (f.arm) {
        if (f.world_fp_trap) record_world_fp(ps, f);
        f.a = std::stod(payload);
      } else if (motion.rfind("Go(", 0) == 0) {
        f.x = std::stod(payload);
      } else {
        // The target in the follower's root frame is (tx, f.y) up to rounding of the shift.
        double wx, wy, tx, ty;
        const std::string inner = payload.substr(4);
        std::istringstream in(inner);
        char c;
        double lx, ly;
        in >> lx >> c >> ly;
        lead.root.to_world(lx, ly, wx, wy);
        f.root.to_local(wx, wy, tx, ty);
        f.x = tx;
        f.y = ty;
        f.annot_style = f.annot_style == "exact" ? "interval" : f.annot_style;  // shifted: not exact
      }
      f.body.push_back("send(A, done, 0);");
      lead.body.push_back("send(" + f.name + ", go, " + payload + ");");
      const std::string ll = label(0);
      annotate(0, ll);
      lead.body.push_back(ll + ": receive(Stay) { case done() => skip; }");
    }
    if (chance(0.3) && !lead.arm) {
      // A branch on the physical state: the oracle reads the concrete state.
      const std::string l1 = label(0);
      annotate(0, l1);
      const double cut = r3(uni(-3, 3));
      auto [tx, ty] = mover_target(lead);
      lead.body.push_back("if (A_x >= " + num(cut) + ") { " + l1 + ": Go(" + num(tx) + ", " + num(ty) + "); } else { " + l1 +
                          "b: Go(" + num(-tx) + ", " + num(ty) + "); }");
      if (lead.annotations.count(l1)) lead.annotations[l1 + "b"] = lead.annotations[l1];
      lead.annot_style = "none";  // the branch taken is not planned
    }
    if (lead.creep) {
      const std::string l = label(0);
      lead.annot_style = "exact";
      annotate(0, l);
      lead.body.push_back("while (true) { " + l + ": Creep; }");
    }
    for (int j = 1; j < n; ++j) {
      Proc& f = ps[j];
      if (chance(0.4)) own_motion(j, f.body);
      if (chance(0.35)) {
        const std::string l = label(j);
        annotate(j, l);
        f.body.push_back("while (true) { " + l + ": " + std::string(f.arm ? "Idle" : "Stay") + "; }");
      }
      // else: the end of the program, parked while the leader goes on
    }
    if (chance(0.5)) own_motion(0, lead.body);  // the leader moves its parked children on

    // Types.
    for (int i = 0; i < n; ++i) out << type_text(ps, i, connected.count(i) > 0);
    // Processes.
    for (const Proc& p : ps) {
      out << "process " << p.name << " : T" << p.name << " on ";
      if (p.arm) out << ps[p.parent].name << ".top";
      else if (p.on_mount) out << "world.m" << p.name;
      else out << "world";
      out << " program {\n";
      for (const auto& line : p.body) out << "  " << line << "\n";
      out << "}\n";
    }
    for (const auto& c : connects) out << c << "\n";
    for (const Proc& p : ps)
      if (p.arm && (chance(0.85) || embedded || prof_.always_touching)) out << "touching " << p.name << ", " << ps[p.parent].name << ";\n";
    // Initial states (planned values are the ones before any motion: recompute from the first annotation).
    for (const Proc& p : ps) {
      out << "initial " << p.name << " { ";
      if (p.arm) {
        out << "a = " << num(initial_.at(p.name)[0]) << "; ";
      } else {
        if (!chance(prof_.missing_initial_x)) out << "x = " << num(initial_.at(p.name)[0]) << "; ";
        out << "y = " << num(initial_.at(p.name)[1]) << "; ";
        if (p.has_theta) out << "th = 0; ";
      }
      out << "}\n";
    }
    for (const Proc& p : ps) {
      if (p.annotations.empty()) continue;
      out << "annotate " << p.name << " {\n";
      for (const auto& [l, f] : p.annotations) out << "  " << l << ": " << f << ";\n";
      out << "}\n";
    }
    // Obstacles.
    const int obstacles = pick(3);
    for (int k = 0; k < obstacles; ++k) out << obstacle_text(ps, k);
    if (lead.far) out << "obstacle Far = box(world, point(2000000, " << num(lead.root.oy + lead.y) << ", 0.1), vector(0.5, 0.5, 0.5));\n";
    for (const Proc& p : ps) {
      if (!p.world_fp_trap) continue;
      const Proc& m = ps[p.parent];
      double wx, wy;
      m.root.to_world(m.x, m.y, wx, wy);
      out << "obstacle Reach" << p.name << " = box(world, point(" << num(r3(wx)) << ", " << num(r3(wy + p.L * 0.6)) << ", "
          << num(m.mount_h + p.t) << "), vector(0.05, 0.05, " << num(p.t / 2) << "));\n";
    }
    if (features) {
      std::ostringstream f;
      f << n << " processes";
      for (const Proc& p : ps) {
        f << "; " << p.name << (p.arm ? " arm" : " mover");
        if (p.has_input) f << " input";
        if (p.world_fp_trap) f << " world-footprint";
        if (p.ring_trap) f << " ring";
        if (p.creep) f << " creep";
        if (p.far) f << " far";
        if (p.start_annot) f << " start-annotation";
        if (p.timed) f << " durations";
      }
      if (embedded) f << "; embedded";
      f << "; " << obstacles << " obstacles";
      if (prof_.name != "default") f << "; profile " << prof_.name;
      *features = f.str();
    }
    return out.str();
  }

  // Each process's state before its first motion (the plan changes x, y and a as it goes).
  std::map<std::string, std::vector<double>> initial_;

  void record_world_fp(const std::vector<Proc>& ps, Proc& p) {
    const Proc& m = ps[p.parent];
    double wx, wy;
    m.root.to_world(m.x, m.y, wx, wy);
    p.world_fp_x = r3(wx);
    p.world_fp_y = r3(wy);
    p.world_fp_z = m.mount_h;
  }

  std::string own_shape(Proc& p, bool input) {
    const std::string w = input ? " + 0.1 * w" : "";
    const double h = p.h;
    switch (pick(7)) {
      case 0: return "cylinder(pose, " + num(r3(uni(0.15, 0.4))) + w + ", " + num(h) + ")";
      case 1: return "capsule(pose * translate(0, 0, 0.1), 0.1" + w + ", " + num(r3(h - 0.2 > 0 ? h - 0.2 : 0)) + ")";
      case 2: {
        const double s = r3(uni(0.15, 0.4));
        return "prism(pose, " + num(h) + ", point(" + num(-s) + ", " + num(-s) + ", 0), point(" + num(s) + w + ", " + num(-s) +
               ", 0), point(0, " + num(s) + ", 0))";
      }
      case 3: return "hexprism(pose, " + num(r3(uni(0.1, 0.25))) + w + ", " + num(r3(uni(0.2, 0.35))) + ", " + num(h) + ")";
      case 4: {
        // Two halves of one block: touching is a property of the whole footprint.
        const double sx = r3(uni(0.1, 0.3)), sy = r3(uni(0.1, 0.3));
        return "union(box(pose, point(" + num(-sx / 2) + ", 0, " + num(h / 2) + "), vector(" + num(sx / 2) + w + ", " + num(sy) +
               ", " + num(h / 2) + ")), box(pose, point(" + num(sx / 2) + ", 0, " + num(h / 2) + "), vector(" + num(sx / 2) + ", " +
               num(sy) + ", " + num(h / 2) + ")))";
      }
      case 5: return "sphere(pose * translate(0, 0, " + num(h / 2) + "), " + num(h / 2) + w + ")";
      default: {
        const double sx = r3(uni(0.1, 0.4)), sy = r3(uni(0.1, 0.4));
        return "box(pose, point(0, 0, " + num(h / 2) + "), vector(" + num(sx) + w + ", " + num(sy) + ", " + num(h / 2) + "))";
      }
    }
  }

  std::string type_text(std::vector<Proc>& ps, int i, bool connected) {
    Proc& p = ps[i];
    std::ostringstream o;
    o << "type T" << p.name << " {\n";
    p.timed = chance(0.3);
    const char* const durations[] = {"2", "3", "0.5"};
    auto duration = [&]() {
      if (p.timed) o << "    duration " << durations[pick(3)] << ";\n";
    };
    if (p.arm) {
      o << "  state a between -1.5 and 1.5;\n";
      o << "  frame link = root * rotz(a);\n";
      const double L = p.L, t = p.t;
      if (chance(0.5))
        o << "  footprint own = box(link, point(" << num(L / 2) << ", 0, " << num(t) << "), vector(" << num(L / 2) << ", " << num(t) << ", "
          << num(t) << "));\n";
      else
        o << "  footprint own = union(cylinder(root, " << num(2 * t) << ", " << num(2 * t) << "), box(link, point(" << num(L / 2)
          << ", 0, " << num(t) << "), vector(" << num(L / 2) << ", " << num(t) << ", " << num(t) << ")));\n";
      if (chance(0.25)) {
        const double scale = chance(0.85) || prof_.large_abstract ? 1.2 : 0.6;
        o << "  footprint abstract = cylinder(root, " << num(r3(L * scale)) << ", " << num(2 * t + 0.01) << ");\n";
      }
      o << "  motion Idle() { modifies; }\n";
      o << "  motion Swing(phi: scalar) {\n    modifies a;\n";
      duration();
      if (chance(0.85)) o << "    inv min(start(a), phi) <= a && a <= max(start(a), phi);\n";
      o << "    post a == phi;\n";
      if (p.world_fp_trap)
        o << "    footprint = sphere(world * translate(" << num(p.world_fp_x) << ", " << num(p.world_fp_y) << ", " << num(p.world_fp_z)
          << "), " << num(L + 0.2) << ");\n";
      o << "  }\n}\n";
      return o.str();
    }
    // The default profile takes the range around the planned y after the plan (a plan that left its
    // lane can then start outside it: the model is rejected); the others around the lane's y.
    const double range_y = prof_.ranges_around_lane ? initial_.at(p.name)[1] : p.y;
    const std::string lo = num(range_y - 2), hi = num(range_y + 2);
    if (p.ranged) {
      o << "  state x between -4 and 4;\n";
      o << "  state y between " << (p.on_mount ? "-2" : lo) << " and " << (p.on_mount ? "2" : hi) << ";\n";
    } else {
      o << "  state x;\n  state y;\n";
    }
    if (p.has_theta) o << "  state th between -pi and pi;\n";
    if (p.has_input) {
      o << "  input w;\n";
      if (connected || chance(0.8)) o << "  invariant -2 <= w && w <= 2;\n";
    }
    const std::string rot = p.has_theta ? " * rotz(th)" : "";
    o << "  frame pose = root * translate(x, y, 0)" << rot << ";\n";
    o << "  mount top = root * translate(x, y, " << num(p.mount_h) << ")" << rot << ";\n";
    o << "  footprint own = " << own_shape(p, p.has_input) << ";\n";
    bool carries = false;
    for (const Proc& q : ps) carries = carries || (q.arm && q.parent == i);
    if (chance(0.3) && !(carries && prof_.no_abstract_under_arm)) {
      const double R = chance(0.9) || prof_.large_abstract ? 0.6 + (p.has_input ? 0.2 : 0.0) : 0.12;
      o << "  footprint abstract = cylinder(pose * translate(0, 0, -0.01), " << num(R) << ", " << num(p.h + 0.02) << ");\n";
    }
    o << "  motion Stay() {\n    modifies;\n";
    if (p.ring_trap) o << "    footprint = ring(pose, 0.01, 1.5, " << num(p.h + 0.01) << ");\n";
    o << "  }\n";
    auto go = [&](const std::string& name, const std::string& tx, const std::string& ty) {
      o << "  motion " << name << " {\n    modifies x, y;\n";
      duration();
      std::string pre;
      if (chance(0.3)) pre = "abs(y - " + ty + ") <= 0.2";
      if (chance(0.2)) pre += (pre.empty() ? "" : " && ") + std::string("-3.5 <= ") + tx + " && " + tx + " <= 3.5";
      if (!pre.empty()) o << "    pre " << pre << ";\n";
      if (chance(0.85))
        o << "    inv min(start(x), " << tx << ") - 0.01 <= x && x <= max(start(x), " << tx << ") + 0.01 && min(start(y), " << ty
          << ") - 0.01 <= y && y <= max(start(y), " << ty << ") + 0.01;\n";
      if (chance(0.85) || prof_.exact_posts) o << "    post x == " << tx << " && y == " << ty << ";\n";
      else o << "    post " << tx << " - 0.05 <= x && x <= " << tx << " + 0.05 && y == " << ty << ";\n";
      o << "  }\n";
    };
    go("Go(tx: scalar, ty: scalar)", "tx", "ty");
    go("GoP(p: point)", "xcoord(p, root)", "ycoord(p, root)");
    if (p.creep) o << "  motion Creep() {\n    modifies x;\n    post x == start(x) + 4e-10;\n  }\n";
    o << "}\n";
    return o.str();
  }

  std::string obstacle_text(const std::vector<Proc>& ps, int k) {
    const int movers = static_cast<int>(std::count_if(ps.begin(), ps.end(), [](const Proc& p) { return !p.arm; }));
    const double ox = r3(uni(-4, 4));
    const double s = prof_.lane_spacing;
    const double oy = chance(0.5) ? s / 2 + s * pick(std::max(1, movers)) : r3(uni(-s / 2, s * movers - s / 2));
    const double oz = r3(uni(0, 0.8));
    std::ostringstream o;
    o << "obstacle O" << k;
    std::string where = "world";
    if (chance(0.1)) {
      o << " on A.top";
      where = "root";
      o << " = box(root, point(" << num(r3(uni(0.5, 1.5))) << ", 0, 0.1), vector(0.1, 0.1, 0.1));\n";
      return o.str();
    }
    switch (pick(3)) {
      case 0:
        o << " = box(" << where << ", point(" << num(ox) << ", " << num(oy) << ", " << num(oz) << "), vector(" << num(r3(uni(0.1, 0.6)))
          << ", " << num(r3(uni(0.1, 0.6))) << ", " << num(r3(uni(0.1, 0.5))) << "));\n";
        break;
      case 1:
        o << " = cylinder(world * translate(" << num(ox) << ", " << num(oy) << ", 0), " << num(r3(uni(0.1, 0.5))) << ", "
          << num(r3(uni(0.2, 1.0))) << ");\n";
        break;
      default:
        o << " = sphere(world * translate(" << num(ox) << ", " << num(oy) << ", " << num(oz) << "), " << num(r3(uni(0.1, 0.5)))
          << ");\n";
        break;
    }
    return o.str();
  }

  std::mt19937_64 rng_;
  GeneratorProfile prof_;
  bool wrong_done_ = false;
};

}  // namespace

std::optional<GeneratorProfile> generator_profile(const std::string& name) {
  GeneratorProfile p;
  if (name == "default") return p;
  if (name == "provable") {
    p.name = name;
    p.three_processes = 0.0;
    p.lane_spacing = 6.0;
    p.traps = 0.0;
    p.wrong_annotation = 0.0;
    p.missing_initial_x = 0.0;
    p.always_ranged = true;
    p.always_annotated = true;
    p.large_abstract = true;
    p.always_touching = true;
    p.ranges_around_lane = true;
    p.wide_intervals = true;
    p.exact_posts = true;
    p.no_abstract_under_arm = true;
    return p;
  }
  return std::nullopt;
}

std::string generate_model(std::uint64_t seed, std::string* features) { return generate_model(seed, GeneratorProfile{}, features); }

std::string generate_model(std::uint64_t seed, const GeneratorProfile& profile, std::string* features) {
  Gen g(seed, profile);
  return g.run(features);
}

}  // namespace pgcd::oracle
