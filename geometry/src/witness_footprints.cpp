// The footprints of a refuted footprint VC at its witness state, for the report: the symbolic shapes of
// the VC evaluated at the witness (every term at the point box of the witness values).
#include <Eigen/Geometry>

#include "pgcd/geometry/collisions.h"
#include "pgcd/geometry/show.h"

namespace pgcd::geometry {

namespace {

double at(const std::vector<solver::Interval>& values, solver::TermId t) { return values[static_cast<std::size_t>(t)].mid(); }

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

}  // namespace

std::string witness_footprint(const CollisionReport& report, std::size_t i, bool second, const std::string& indent) {
  const Vc& vc = report.set.vcs[i];
  const VcResult& r = report.results[i];
  const std::optional<SymShape>& s = second ? vc.b : vc.a;
  if (!r.witness || !s) return {};
  const solver::Context& ctx = *report.set.ctx;
  solver::Box box = ctx.domain();
  for (std::size_t k = 0; k < box.size() && k < r.witness->values.size(); ++k) {
    box[k] = solver::Interval::point(r.witness->values[k]);
  }
  std::vector<solver::Interval> values;
  ctx.evaluate(box, values);
  return shape_text(placed(*s, values), indent);
}

std::string witness_footprints(const CollisionReport& report, std::size_t i, const std::string& indent) {
  const Vc& vc = report.set.vcs[i];
  const std::string a = witness_footprint(report, i, false, indent + "  ");
  const std::string b = witness_footprint(report, i, true, indent + "  ");
  if (a.empty() || b.empty()) return {};
  return indent + vc.first + " (" + vc.a_role + "):\n" + a + indent + vc.second + " (" + vc.b_role + "):\n" + b;
}

}  // namespace pgcd::geometry
