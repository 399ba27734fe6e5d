#include "motion_behaviour.h"

#include <algorithm>
#include <cmath>

#include "nearest_post.h"
#include "pgcd/frontend/motion_duration.h"
#include "pgcd/geometry/evaluator.h"

namespace pgcd::runtime {

Eigen::Isometry3d root_frame(const frontend::ModelInfo& info, const geometry::StateValues& state, const std::string& process) {
  geometry::ModelEvaluator ev(info, state);
  frontend::Diagnostic err;
  const auto f = ev.frame(process, std::string(frontend::kRootFrame), &err);
  return f ? *f : Eigen::Isometry3d::Identity();
}

std::optional<ActiveMotion> begin_motion(const frontend::ModelInfo& info, const std::string& process,
                                         const std::string& motion, const std::vector<const frontend::Expr*>& args,
                                         bool waiting, const ProgramData& data, const Store& store,
                                         const geometry::StateValues& state, double t_start, double eps,
                                         std::string* error) {
  const frontend::ResolvedProcess* rp = info.process(process);
  if (!rp) return std::nullopt;
  const auto decl = rp->type->motions.find(motion);
  if (decl == rp->type->motions.end()) {
    *error = process + ": its type has no motion " + motion;
    return std::nullopt;
  }
  const frontend::MotionDecl& m = *decl->second;
  ActiveMotion am;
  am.process = rp;
  am.motion = &m;
  am.waiting = waiting;
  am.start = state;
  am.t_start = t_start;
  std::vector<std::optional<double>> scalar_args;
  std::string args_text;
  geometry::ModelEvaluator ev(info, state);
  for (std::size_t i = 0; i < m.params.size(); ++i) {
    const frontend::MotionParam& param = m.params[i];
    const frontend::Expr* arg = i < args.size() ? args[i] : nullptr;
    if (!arg) {
      *error = process + ": " + m.name.text + " has no argument for '" + param.name.text + "'";
      return std::nullopt;
    }
    const DataValue v = data.evaluate(*arg, store, state);
    args_text += (args_text.empty() ? "" : ", ") + to_text(v);
    if (param.sort == frontend::Sort::Scalar) {
      if (v.kind != DataValue::Kind::Number && v.kind != DataValue::Kind::Bool) {
        *error = process + ": the argument '" + param.name.text + "' of " + m.name.text + " is " + to_text(v) + ", not a number";
        return std::nullopt;
      }
      am.bindings[param.name.text] = v.number;
      scalar_args.push_back(v.number);
      continue;
    }
    scalar_args.push_back(std::nullopt);
    if (v.kind != DataValue::Kind::Point && v.kind != DataValue::Kind::Vector) {
      *error = process + ": the argument '" + param.name.text + "' of " + m.name.text + " is " + to_text(v) + ", not a point";
      return std::nullopt;
    }
    // A point written in the call is read in the parameter's frame; a held one is in the root frame
    // (docs/model-language.md §5).
    Eigen::Isometry3d frame = root_frame(info, state, process);
    if (frontend::is_point_literal(*arg) && param.frame) {
      if (param.frame->text == frontend::kWorldFrame) {
        frame = Eigen::Isometry3d::Identity();
      } else {
        frontend::Diagnostic err;
        if (const auto f = ev.frame(process, param.frame->text, &err)) frame = *f;
      }
    }
    if (param.sort == frontend::Sort::Point) am.bindings[param.name.text] = geometry::PointValue{frame * v.xyz};
    else am.bindings[param.name.text] = geometry::VectorValue{frame.linear() * v.xyz};
  }
  am.text = m.name.text + "(" + args_text + ")";
  if (!waiting) {
    const auto d = frontend::evaluate_duration(info, *rp, m, scalar_args);
    if (!d) {
      *error = process + ": the duration of " + am.text + " is no positive number";
      return std::nullopt;
    }
    am.duration = *d;
  }
  std::size_t with_trajectory = 0;
  for (const std::string& v : frontend::modified_states(*rp->type, m)) {
    am.modifies.insert(process + "." + v);
    for (const frontend::TrajectoryDecl& t : m.trajectories) {
      if (t.var.text != v) continue;
      am.trajectories[process + "." + v] = &t;
      ++with_trajectory;
    }
  }
  if (with_trajectory == am.modifies.size()) {
    am.end = state;  // every variable follows its trajectory
    return am;
  }
  // The variables without a trajectory go linearly to the post-state nearest to the start.
  const PostSearch target = nearest_post(info, process, m, state, am.bindings, eps);
  if (!target.end) {
    *error = (target.error.empty() ? process + ": no state satisfies the post of " + am.text : target.error) +
             "; give the motion a trajectory (docs/model-language.md)";
    return std::nullopt;
  }
  am.end = *target.end;
  return am;
}

namespace {

// The value of trajectory `t` of motion `m` at normalised time s: evaluated at the motion's start state,
// with its parameters and its time bound.
std::optional<double> trajectory_value(const frontend::ModelInfo& info, const ActiveMotion& m,
                                       const frontend::TrajectoryDecl& t, double s, frontend::Diagnostics& diags,
                                       std::string* error) {
  geometry::ModelEvaluator ev(info, m.start);
  ev.set_start_state(m.start);
  std::map<std::string, geometry::Value> b = m.bindings;
  b[t.time.text] = s;
  frontend::Diagnostic err;
  const auto v = ev.evaluate(*t.value, m.name(), &err, b);
  const double* d = v ? std::get_if<double>(&*v) : nullptr;
  if (!d || !std::isfinite(*d)) {
    diags.error(err.file, err.pos,
                v ? "the trajectory of " + t.var.text + " is no finite number at " + t.time.text + " = " + std::to_string(s) : err.message);
    *error = m.name() + ": the trajectory of " + t.var.text + " in " + m.text + " cannot be followed";
    return std::nullopt;
  }
  return *d;
}

}  // namespace

bool follow(const frontend::ModelInfo& info, const ActiveMotion& m, double s, geometry::StateValues& state,
            frontend::Diagnostics& diags, std::string* error) {
  s = std::clamp(s, 0.0, 1.0);
  for (const std::string& key : m.modifies) {
    if (const auto tr = m.trajectories.find(key); tr != m.trajectories.end()) {
      const auto v = trajectory_value(info, m, *tr->second, s, diags, error);
      if (!v) return false;
      state[key] = *v;
      continue;
    }
    const double a = m.start.count(key) ? m.start.at(key) : 0.0;
    const double b = m.end.count(key) ? m.end.at(key) : a;
    state[key] = s >= 1.0 ? b : a + s * (b - a);
  }
  return true;
}

}  // namespace pgcd::runtime
