#include "pgcd/geometry/show.h"

#include <cmath>
#include <cstdio>

#include "pgcd/frontend/model_builtins.h"
#include "pgcd/geometry/evaluator.h"

namespace pgcd::geometry {
namespace {

using frontend::ShapeKind;

// Six significant digits: enough to read a placement, short enough to scan. Rounding noise of the
// rotations (cos(pi) leaves 1.2e-16) and -0 print as 0.
std::string num(double v) {
  if (std::fabs(v) < 1e-12) v = 0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string vec(const Eigen::Vector3d& v) {
  // Appends, not `"(" + std::string`: GCC 12 reports a false -Wrestrict for the latter at -O3.
  std::string out = "(";
  return out.append(num(v.x())).append(", ").append(num(v.y())).append(", ").append(num(v.z())).append(")");
}

std::string pose(const Eigen::Isometry3d& f) {
  return "origin " + vec(f.translation()) + "  x " + vec(f.linear().col(0)) + "  y " + vec(f.linear().col(1)) +
         "  z " + vec(f.linear().col(2));
}

// Names of the scalar and point arguments of each shape, in order (docs/model-language.md §4).
std::vector<const char*> scalar_names(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box:
    case ShapeKind::BoxCorners: return {"ex", "ey", "ez"};
    case ShapeKind::Cylinder: return {"r", "h", "e"};
    case ShapeKind::Sphere:
    case ShapeKind::HalfSphere: return {"r"};
    case ShapeKind::Capsule: return {"r", "h"};
    case ShapeKind::HexPrism: return {"d1", "d2", "h"};
    case ShapeKind::Prism: return {"h"};
    case ShapeKind::Ring: return {"r1", "r2", "h"};
    case ShapeKind::Sector: return {"r1", "r2", "h", "a1", "a2"};
    case ShapeKind::Hull:
    case ShapeKind::Union: return {};
  }
  return {};
}
std::vector<const char*> point_names(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Box: return {"centre", "half"};
    case ShapeKind::BoxCorners: return {"a", "b"};
    default: return {};
  }
}

void print_shape(std::string& out, const PlacedShape& s, const std::string& indent) {
  out += indent + frontend::shape_name(s.kind);
  const auto scalars = scalar_names(s.kind);
  for (std::size_t i = 0; i < s.scalars.size(); ++i) {
    out += std::string(" ") + (i < scalars.size() ? scalars[i] : "s") + "=" + num(s.scalars[i]);
  }
  const auto points = point_names(s.kind);
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const std::string name = i < points.size() ? std::string(points[i]) : std::string("p").append(std::to_string(i + 1));
    out.append(" ").append(name).append("=").append(vec(s.points[i]));
  }
  if (s.kind != ShapeKind::Hull && s.kind != ShapeKind::Union) out += "\n" + indent + "  in " + pose(s.frame);
  out += "\n";
  for (const PlacedShape& part : s.parts) print_shape(out, part, indent + "  ");
}

}  // namespace

std::string shape_text(const PlacedShape& s, const std::string& indent) {
  std::string out;
  print_shape(out, s, indent);
  return out;
}

namespace {

// What cannot be evaluated is reported on the report's own line, at its place in the model
// ("cannot evaluate: FILE:LINE:COL: MESSAGE", frontend::located_message).
void print_footprint(std::string& out, ModelEvaluator& evaluator, const std::string& process, const char* role,
                     const frontend::FootprintDecl* fp, const std::string& indent) {
  if (!fp) return;
  out += indent + "footprint " + role + ":\n";
  frontend::Diagnostic error;
  const std::optional<Value> v = evaluator.evaluate(*fp->shape, process, &error);
  const PlacedShape* s = v ? std::get_if<PlacedShape>(&*v) : nullptr;
  if (!s) {
    out += indent + "  cannot evaluate: " + (v ? "not a shape" : frontend::located_message(error)) + "\n";
    return;
  }
  print_shape(out, *s, indent + "  ");
}

void print_process(std::string& out, ModelEvaluator& evaluator, const frontend::ModelInfo& info,
                   const frontend::ResolvedProcess& p, const std::string& indent) {
  const std::string& name = p.decl->name.text;
  out += indent + "process " + name + " : " + p.type->decl->name.text + " on " +
         (p.parent.empty() ? (p.mount.empty() ? std::string("world") : "world." + p.mount) : p.parent + "." + p.mount) +
         "\n";
  const std::string in = indent + "  ";
  std::string state;
  for (const frontend::StateDecl* s : p.type->states) {
    const auto it = evaluator.state().find(name + "." + s->name.text);
    state += (state.empty() ? "" : ", ") + s->name.text + " = " + num(it == evaluator.state().end() ? 0 : it->second);
  }
  if (!state.empty()) out += in + "state: " + state + "\n";
  frontend::Diagnostic error;
  if (const auto root = evaluator.frame(name, "root", &error)) {
    out += in + "frame root: " + pose(*root) + "\n";
  } else {
    out += in + "frame root: cannot evaluate: " + frontend::located_message(error) + "\n";
  }
  for (const frontend::FrameDecl* f : p.type->frames) {
    const auto pose_value = evaluator.frame(name, f->name.text, &error);
    out += in + (f->is_mount ? "mount " : "frame ") + f->name.text + ": " +
           (pose_value ? pose(*pose_value) : "cannot evaluate: " + frontend::located_message(error)) + "\n";
  }
  print_footprint(out, evaluator, name, "own", p.type->own, in);
  print_footprint(out, evaluator, name, "abstract", p.type->abstract, in);
  for (const frontend::ResolvedProcess& child : info.processes) {
    if (child.parent == name) print_process(out, evaluator, info, child, in);
  }
}

}  // namespace

std::string show_model(const frontend::ModelInfo& info, const StateValues& state) {
  ModelEvaluator evaluator(info, state);
  std::string out = "world\n";
  for (const auto& [name, mount] : info.world_mounts) {
    (void)mount;
    frontend::Diagnostic error;
    const auto pose_value = evaluator.world_mount(name, &error);
    out += "  mount " + name + ": " +
           (pose_value ? pose(*pose_value) : "cannot evaluate: " + frontend::located_message(error)) + "\n";
  }
  for (const frontend::ResolvedProcess& p : info.processes) {
    if (p.parent.empty()) print_process(out, evaluator, info, p, "  ");
  }
  for (const frontend::ObstacleDecl* o : info.obstacles) {
    out += "  obstacle " + o->name.text + "\n";
    Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
    frontend::Diagnostic error;
    bool ok = true;
    if (o->place.component) {
      const auto f = evaluator.frame(o->place.component->text, o->place.mount->text, &error);
      ok = f.has_value();
      if (f) root = *f;
    } else if (o->place.mount) {
      const auto f = evaluator.world_mount(o->place.mount->text, &error);
      ok = f.has_value();
      if (f) root = *f;
    }
    const std::optional<Value> v = ok ? evaluator.evaluate(*o->shape, "", &error, {}, root) : std::nullopt;
    const PlacedShape* s = v ? std::get_if<PlacedShape>(&*v) : nullptr;
    if (!s) {
      out += "    cannot evaluate: " + (v ? "not a shape" : frontend::located_message(error)) + "\n";
      continue;
    }
    print_shape(out, *s, "    ");
  }
  return out;
}

}  // namespace pgcd::geometry
