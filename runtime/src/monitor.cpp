#include "monitor.h"

#include <algorithm>

#include "concrete_shapes.h"

namespace pgcd::runtime {

using frontend::FootprintRole;
using geometry::ModelEvaluator;
using geometry::PlacedShape;
using geometry::StateValues;

const std::string& ActiveMotion::name() const { return process->decl->name.text; }

Monitor::Monitor(const frontend::ModelInfo& info, double eps) : info_(info), eps_(eps) {}

void Monitor::judge(const frontend::Expr* formula, const std::string& process, const StateValues& state,
                    const StateValues* start, const std::map<std::string, geometry::Value>& bindings,
                    const std::string& check, const std::string& what, std::vector<Finding>& out) {
  if (!formula) return;
  ModelEvaluator ev(info_, state);
  ev.set_equality_tolerance(eps_);
  if (start) ev.set_start_state(*start);
  frontend::Diagnostic err;
  const auto v = ev.evaluate(*formula, process, &err, bindings);
  const bool* b = v ? std::get_if<bool>(&*v) : nullptr;
  if (!v) {
    out.push_back({check, {process}, what + " cannot be evaluated: " + frontend::located_message(err)});
  } else if (!b) {
    out.push_back({check, {process}, what + " is no formula"});
  } else if (!*b) {
    out.push_back({check, {process}, what + " is false"});
  }
}

void Monitor::at_start(const ActiveMotion& m, const StateValues& state, std::vector<Finding>& out) {
  judge(m.motion->pre.get(), m.name(), state, nullptr, m.bindings, "pre",
        "the pre of " + m.text + " for " + m.name(), out);
  if (m.label) {
    judge(frontend::annotation_at(*m.process, *m.label), m.name(), state, nullptr, {}, "annotation",
          "the annotation of " + *m.label + " for " + m.name(), out);
  }
}

void Monitor::during(const ActiveMotion& m, const StateValues& state, std::vector<Finding>& out) {
  const std::size_t before = out.size();
  judge(m.motion->inv.get(), m.name(), state, &m.start, m.bindings, "inv", "the inv of " + m.text + " for " + m.name(), out);
  // The behaviour is the simulator's, not the model's, where no trajectory is written: say so.
  std::string linear;
  for (const std::string& key : m.modifies) {
    if (!m.trajectories.count(key)) linear += (linear.empty() ? "" : ", ") + key.substr(key.find('.') + 1);
  }
  if (out.size() > before && !linear.empty()) {
    out.back().message += " (pgcd-run moves " + linear + " linearly to the post-state nearest to the start; give " +
                          m.motion->name.text + " a trajectory if the robot moves otherwise)";
  }
}

void Monitor::at_end(const ActiveMotion& m, const StateValues& state, std::vector<Finding>& out) {
  judge(m.motion->post.get(), m.name(), state, &m.start, m.bindings, "post", "the post of " + m.text + " for " + m.name(), out);
}

void Monitor::invariants(const StateValues& state, std::vector<Finding>& out) {
  for (const frontend::ResolvedProcess& p : info_.processes) {
    const std::string& name = p.decl->name.text;
    ModelEvaluator ev(info_, state);
    for (const frontend::StateDecl* s : p.type->states) {
      if (!s->lower || !s->upper) continue;
      frontend::Diagnostic err;
      const auto lo = ev.evaluate(*s->lower, name, &err);
      const auto hi = ev.evaluate(*s->upper, name, &err);
      const double* l = lo ? std::get_if<double>(&*lo) : nullptr;
      const double* h = hi ? std::get_if<double>(&*hi) : nullptr;
      const auto it = state.find(name + "." + s->name.text);
      const double v = it == state.end() ? 0.0 : it->second;
      if (l && h && !(*l <= v && v <= *h)) {
        out.push_back({"invariant", {name}, name + "." + s->name.text + " = " + std::to_string(v) + " is outside its range"});
      }
    }
    for (const frontend::Expr* inv : p.type->invariants) judge(inv, name, state, nullptr, {}, "invariant", "an invariant of " + name, out);
  }
}

namespace {

struct Placed {
  std::string name;
  std::optional<PlacedShape> shape;
  std::string error;
};

}  // namespace

void Monitor::footprints(const StateValues& state,
                         const std::map<std::string, std::pair<const ActiveMotion*, MotionPhase>>& moving,
                         std::vector<Finding>& out, std::set<std::string>& undecided) {
  ModelEvaluator ev(info_, state);
  auto shape_of = [&](const frontend::Expr& e, const std::string& process, const std::map<std::string, geometry::Value>& b,
                      const StateValues* start, const Eigen::Isometry3d& root) -> Placed {
    Placed p;
    ModelEvaluator local(info_, state);
    if (start) local.set_start_state(*start);
    frontend::Diagnostic err;
    const auto v = local.evaluate(e, process, &err, b, root);
    if (!v) p.error = frontend::located_message(err);
    else if (!std::holds_alternative<PlacedShape>(*v)) p.error = "not a shape";
    else p.shape = std::get<PlacedShape>(*v);
    return p;
  };
  std::vector<Placed> bodies;
  for (const frontend::ResolvedProcess& p : info_.processes) {
    const std::string& name = p.decl->name.text;
    if (!p.type->own) continue;
    Placed own = shape_of(*p.type->own->shape, name, {}, nullptr, Eigen::Isometry3d::Identity());
    own.name = name;
    if (!own.shape) undecided.insert("the own footprint of " + name + " cannot be placed: " + own.error);
    // Containment in the motion footprint of the phase (docs/model-language.md §5: default the abstract
    // footprint, else the own one).
    if (const auto it = moving.find(name); it != moving.end() && own.shape) {
      const ActiveMotion& m = *it->second.first;
      const FootprintRole role = it->second.second == MotionPhase::Start ? FootprintRole::Pre
                                 : it->second.second == MotionPhase::End ? FootprintRole::Post
                                                                         : FootprintRole::Inv;
      const frontend::Expr* fp = frontend::motion_footprint(*m.motion, role);
      if (!fp && p.type->abstract) fp = p.type->abstract->shape.get();
      if (fp && fp != p.type->own->shape.get()) {
        const Placed outer = shape_of(*fp, name, m.bindings, role == FootprintRole::Pre ? nullptr : &m.start,
                                      Eigen::Isometry3d::Identity());
        const char* role_name = role == FootprintRole::Pre ? "pre" : role == FootprintRole::Post ? "post" : "inv";
        if (!outer.shape) {
          undecided.insert("the " + std::string(role_name) + " footprint of " + m.text + " for " + name + " cannot be placed: " + outer.error);
        } else {
          const ContainmentResult c = contained(*own.shape, *outer.shape, eps_);
          if (c.verdict == Containment::NotInside) {
            out.push_back({"containment", {name}, name + "'s footprint leaves the " + role_name + " footprint of " + m.text +
                                                      (c.why.empty() ? "" : " (" + c.why + ")")});
          } else if (c.verdict == Containment::Unknown) {
            undecided.insert(name + "'s footprint inside the " + std::string(role_name) + " footprint of " + m.motion->name.text + ": " + c.why);
          }
        }
      }
    }
    bodies.push_back(std::move(own));
  }
  std::vector<Placed> obstacles;
  for (const frontend::ObstacleDecl* o : info_.obstacles) {
    Placed placed;
    placed.name = o->name.text;
    frontend::Diagnostic err;
    std::optional<Eigen::Isometry3d> root = Eigen::Isometry3d::Identity();
    if (o->place.component) {
      root = ev.frame(o->place.component->text, o->place.mount ? o->place.mount->text : std::string(frontend::kRootFrame), &err);
    } else if (o->place.mount) {
      root = ev.world_mount(o->place.mount->text, &err);
    }
    if (!root) {
      placed.error = frontend::located_message(err);
    } else {
      placed = shape_of(*o->shape, "", {}, nullptr, *root);
      placed.name = o->name.text;
    }
    if (!placed.shape) undecided.insert("obstacle " + placed.name + " cannot be placed: " + placed.error);
    obstacles.push_back(std::move(placed));
  }
  auto pair = [&](const Placed& a, const Placed& b, bool obstacle) {
    if (!a.shape || !b.shape) return;
    const bool touching_allowed = !obstacle && info_.touching.count({a.name, b.name});
    const OverlapResult r = overlap(*a.shape, *b.shape, eps_);
    const std::string what = a.name + (obstacle ? " and obstacle " : " and ") + b.name;
    switch (r.verdict) {
      case Overlap::Disjoint: return;
      case Overlap::Touching:
        if (touching_allowed) return;
        out.push_back({"collision", {a.name, b.name}, what + " touch (the model does not declare them touching)"});
        return;
      case Overlap::Overlapping:
        out.push_back({"collision", {a.name, b.name}, what + " overlap" + (r.why.empty() ? "" : " (" + r.why + ")")});
        return;
      case Overlap::Unknown: undecided.insert(what + ": " + r.why); return;
    }
  };
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) pair(bodies[i], bodies[j], false);
    for (const Placed& o : obstacles) pair(bodies[i], o, true);
  }
}

}  // namespace pgcd::runtime
