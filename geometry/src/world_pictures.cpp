// The scenes behind `pgcd-mc --svg`, and the footprints of a report: footprints placed at a witness state.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "pgcd/frontend/printer.h"
#include "pgcd/geometry/collisions.h"
#include "pgcd/geometry/svg.h"

namespace pgcd::geometry {

namespace {

std::string file_name(const std::string& id) {
  std::string name = id;
  for (char& c : name) {
    if (c == '/' || c == ':' || c == ' ' || c == '#') c = '_';
  }
  return name;
}

solver::Box state_box(const solver::Context& ctx, const std::vector<double>& values) {
  solver::Box box = ctx.domain();
  for (std::size_t i = 0; i < box.size() && i < values.size(); ++i) box[i] = solver::Interval::point(values[i]);
  return box;
}

double at(const std::vector<solver::Interval>& values, solver::TermId t) { return values[static_cast<std::size_t>(t)].mid(); }

// `s` with every term evaluated (`values`: ctx.evaluate at a point box).
PlacedShape placed(const SymShape& s, const std::vector<solver::Interval>& values) {
  PlacedShape p;
  p.kind = s.kind;
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = at(values, s.frame.r[static_cast<std::size_t>(3 * i + j)]);
  }
  p.frame.linear() = r;
  p.frame.translation() = Eigen::Vector3d(at(values, s.frame.t[0]), at(values, s.frame.t[1]), at(values, s.frame.t[2]));
  if (s.kind == frontend::ShapeKind::Hull || s.kind == frontend::ShapeKind::Union) p.frame = Eigen::Isometry3d::Identity();
  for (const solver::TermId t : s.scalars) p.scalars.push_back(at(values, t));
  for (const SymPoint& q : s.points) p.points.emplace_back(at(values, q.c[0]), at(values, q.c[1]), at(values, q.c[2]));
  for (const SymShape& part : s.parts) p.parts.push_back(placed(part, values));
  return p;
}

void add_item(SvgScene& scene, const solver::Context& ctx, const solver::Box& box, const SymShape& shape,
              const std::string& label, bool obstacle) {
  std::string error;
  EnclosureOptions options;
  options.circle_segments = 48;
  if (auto pieces = outer_enclosure(ctx, shape, box, options, &error)) {
    scene.items.push_back(SvgItem{label, std::move(*pieces), obstacle});
  } else {
    scene.caption.push_back(label + ": not drawn (" + error + ")");
  }
}

std::string state_line(const VcWitness& w) {
  std::string out = "state: ";
  bool first = true;
  for (const auto& [name, value] : w.state) {
    if (name.find('@') != std::string::npos) continue;  // start copies: shown by the caption's VC text
    if (!first) out += ", ";
    first = false;
    out += name + " = " + frontend::format_number(value);
  }
  return out;
}

bool write(const std::string& dir, const std::string& name, const SvgScene& scene, std::string* error) {
  std::ofstream out(std::filesystem::path(dir) / (name + ".svg"));
  if (!out) {
    if (error) *error = "cannot write to '" + dir + "'";
    return false;
  }
  out << render_svg(scene);
  return true;
}

}  // namespace

std::optional<std::array<PlacedShape, 2>> witness_footprints(const CollisionReport& report, std::size_t i) {
  const Vc& vc = report.set.vcs[i];
  const VcResult& r = report.results[i];
  if (!r.witness || !vc.a || !vc.b) return std::nullopt;
  std::vector<solver::Interval> values;
  report.set.ctx->evaluate(state_box(*report.set.ctx, r.witness->values), values);
  return std::array<PlacedShape, 2>{placed(*vc.a, values), placed(*vc.b, values)};
}

int write_svgs(const CollisionReport& report, const std::string& dir, bool all, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (error) *error = "cannot create '" + dir + "': " + ec.message();
    return -1;
  }
  const solver::Context& ctx = *report.set.ctx;
  int written = 0;
  for (std::size_t i = 0; i < report.set.vcs.size(); ++i) {
    const Vc& vc = report.set.vcs[i];
    const VcResult& r = report.results[i];
    if (r.verdict != VcVerdict::Refuted || !r.witness || r.witness->values.empty()) continue;
    const solver::Box box = state_box(ctx, r.witness->values);
    SvgScene scene;
    scene.title = "refuted: " + vc.title;
    scene.caption.push_back("VC " + vc.id + ": " + r.how);
    scene.caption.push_back(state_line(*r.witness));
    scene.mark = r.witness->point;
    if (vc.a && vc.b) {
      const bool contained = vc_shape(vc.kind) == VcShape::Contained;
      add_item(scene, ctx, box, *vc.a, vc.first + (contained ? " (own footprint)" : " (footprint)"), false);
      add_item(scene, ctx, box, *vc.b, vc.second + (contained ? " (the footprint it must lie in)" : " (footprint)"),
               vc.first != vc.second && !contained && report.set.obstacles.end() != std::find_if(report.set.obstacles.begin(), report.set.obstacles.end(), [&](const auto& o) { return o.first == vc.second; }));
    } else {
      for (const auto& [name, shape] : report.set.own_footprints) add_item(scene, ctx, box, shape, name + " (own footprint)", false);
    }
    for (const auto& [name, shape] : report.set.obstacles) {
      if (name != vc.second) add_item(scene, ctx, box, shape, "obstacle " + name, true);
    }
    if (!write(dir, file_name(vc.id), scene, error)) return -1;
    ++written;
  }
  if (!all) return written;
  // Per combination: the post footprints of every component at a state satisfying the posts.
  for (std::size_t k = 0; k < report.set.combinations.size(); ++k) {
    const VcResult* sat = nullptr;
    std::map<std::string, const SymShape*> post;
    for (std::size_t i = 0; i < report.set.vcs.size(); ++i) {
      const Vc& vc = report.set.vcs[i];
      if (vc.combination != k) continue;
      if (vc.kind == VcKind::PostSat && report.results[i].verdict == VcVerdict::Proved) sat = &report.results[i];
      if (vc.kind == VcKind::PostCollision && vc.a && vc.b) {
        post.emplace(vc.first, &*vc.a);
        post.emplace(vc.second, &*vc.b);
      }
    }
    if (!sat || !sat->witness) continue;
    const solver::Box box = state_box(ctx, sat->witness->values);
    SvgScene scene;
    scene.title = "combination c" + std::to_string(k + 1) + " " + describe(report.set.combinations[k]) + ", after the round";
    scene.caption.push_back("post footprints at one state that satisfies every post of the round");
    scene.caption.push_back(state_line(*sat->witness));
    for (const auto& [name, shape] : post) {
      const bool obstacle = std::find_if(report.set.obstacles.begin(), report.set.obstacles.end(),
                                         [&](const auto& o) { return o.first == name; }) != report.set.obstacles.end();
      add_item(scene, ctx, box, *shape, obstacle ? "obstacle " + name : name + " (post footprint)", obstacle);
    }
    if (!write(dir, "combination-c" + std::to_string(k + 1), scene, error)) return -1;
    ++written;
  }
  return written;
}

}  // namespace pgcd::geometry
