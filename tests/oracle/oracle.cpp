// The semantic oracle (oracle.h). Deliberately written from SEMANTICS.md alone: it interprets programs
// concretely, draws states with a numeric search, and tests footprints point by point. It must not use
// the symbolic model, the VCs, the solver or the checker's exploration, so that a bug there cannot hide
// the same bug here.
#include "oracle.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <variant>

#include <boost/multiprecision/cpp_int.hpp>
#include <boost/rational.hpp>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/model_builtins.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_loader.h"
#include "pgcd/frontend/printer.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/shape_membership.h"

namespace pgcd::oracle {

using frontend::BinaryOp;
using frontend::Expr;
using frontend::ExprKind;
using frontend::MotionDecl;
using frontend::ResolvedProcess;
using frontend::ShapeKind;
using frontend::Stmt;
using frontend::StmtKind;
using frontend::UnaryOp;
using geometry::ModelEvaluator;
using geometry::PlacedShape;
using geometry::StateValues;
using geometry::Value;

const char* to_string(ExecutionResult::End end) {
  switch (end) {
    case ExecutionResult::End::RoundLimit: return "round limit";
    case ExecutionResult::End::Terminated: return "all terminated";
    case ExecutionResult::End::Deadlock: return "deadlock";
    case ExecutionResult::End::Zeno: return "zeno";
    case ExecutionResult::End::Stuck: return "stuck";
    case ExecutionResult::End::Violation: return "violation";
    case ExecutionResult::End::Unsupported: return "unsupported";
  }
  return "?";
}

std::string format_state(const StateValues& state) {
  std::ostringstream out;
  out.precision(17);
  bool first = true;
  for (const auto& [k, v] : state) {
    out << (first ? "" : ", ") << k << "=" << v;
    first = false;
  }
  return out.str();
}

std::string format_violation(const Violation& v) {
  std::ostringstream out;
  out.precision(17);
  out << (v.robust ? "" : "marginal ") << v.kind << " at round " << v.round << " (" << v.moment << "): " << v.what;
  if (v.point) out << "; point (" << v.point->x() << ", " << v.point->y() << ", " << v.point->z() << ")";
  if (v.magnitude > 0) out << "; by " << v.magnitude;
  out << "\n    state: " << format_state(v.state);
  return out.str();
}

namespace {

// ------------------------------------------------------------------------------------------------
// Program values (SEMANTICS §3 "Data"): numbers, booleans, points and vectors in the process's root
// frame, or unknown (a variable never assigned: a condition on it takes a random branch).

struct PVal {
  enum class K { Unknown, Num, Bool, Point, Vector } k = K::Unknown;
  double d = 0.0;
  bool b = false;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  static PVal num(double x) { PVal r; r.k = K::Num; r.d = x; return r; }
  static PVal boolean(bool x) { PVal r; r.k = K::Bool; r.b = x; return r; }
  static PVal point(const Eigen::Vector3d& p, bool vector) { PVal r; r.k = vector ? K::Vector : K::Point; r.v = p; return r; }
  bool is_number() const { return k == K::Num || k == K::Bool; }  // a boolean meets a number as 1 or 0
  double number() const { return k == K::Bool ? (b ? 1.0 : 0.0) : d; }
  bool spatial() const { return k == K::Point || k == K::Vector; }
};

enum class Truth { False, True, Unknown };
Truth truth(const PVal& v) {
  if (v.k == PVal::K::Num) return v.d != 0.0 ? Truth::True : Truth::False;
  if (v.k == PVal::K::Bool) return v.b ? Truth::True : Truth::False;
  return Truth::Unknown;
}

std::string pval_text(const PVal& v) {
  std::ostringstream out;
  out.precision(12);
  switch (v.k) {
    case PVal::K::Unknown: return "?";
    case PVal::K::Num: out << v.d; break;
    case PVal::K::Bool: return v.b ? "true" : "false";
    case PVal::K::Point: out << "Pnt(" << v.v.x() << ", " << v.v.y() << ", " << v.v.z() << ")"; break;
    case PVal::K::Vector: out << "Vec(" << v.v.x() << ", " << v.v.y() << ", " << v.v.z() << ")"; break;
  }
  return out.str();
}

double floored_mod(double a, double b) {
  double r = std::fmod(a, b);
  if (r != 0.0 && ((r < 0.0) != (b < 0.0))) r += b;
  return r;
}

// Exact time (SEMANTICS §3 "Durations"): a duration computed in doubles enters as the simplest
// rational (smallest denominator) within 4 ulps of the double where that is a decimal or has a
// denominator up to 10^6, else as the double's exact value. The simplest rational is found here by a walk down the
// Stern-Brocot tree in arbitrary precision, independently of the checker's continued fractions.
using Time = boost::rational<long long>;

std::optional<Time> time_of(double d) {
  using boost::multiprecision::cpp_int;
  using boost::multiprecision::cpp_rational;
  if (!std::isfinite(d) || d <= 0) return std::nullopt;
  double lo_d = d, hi_d = d;
  for (int i = 0; i < 4; ++i) {
    lo_d = std::nextafter(lo_d, 0.0);
    hi_d = std::nextafter(hi_d, INFINITY);
  }
  const cpp_rational lo(lo_d), hi(hi_d);  // exact: a double is a dyadic fraction
  const cpp_int a = numerator(lo), b = denominator(lo), c = numerator(hi), e = denominator(hi);
  cpp_int lp = 0, lq = 1, rp = 1, rq = 0;  // the walk's bounds lp/lq < x < rp/rq
  for (;;) {
    const cpp_int mp = lp + rp, mq = lq + rq;
    if (mp * b < a * mq) {
      // Right as far as the mediant stays below lo: lp/lq += k * rp/rq.
      const cpp_int k = (a * lq - b * lp - 1) / (b * rp - a * rq);
      lp += k * rp;
      lq += k * rq;
    } else if (mp * e > c * mq) {
      const cpp_int k = (e * rp - c * rq - 1) / (c * lq - e * lp);
      rp += k * lp;
      rq += k * lq;
    } else {
      // A decimal, or a fraction of denominator up to 10^6, is meant; otherwise (pi / 2) the double.
      cpp_int rest = mq;
      while (rest % 2 == 0) rest /= 2;
      while (rest % 5 == 0) rest /= 5;
      cpp_int num = mp, den = mq;
      if (rest != 1 && mq > 1'000'000) {
        const cpp_rational exact(d);
        num = numerator(exact);
        den = denominator(exact);
      }
      constexpr long long kMax = std::numeric_limits<long long>::max();
      if (num > kMax || den > kMax) return std::nullopt;
      return Time(static_cast<long long>(num), static_cast<long long>(den));
    }
  }
}

struct Proc {
  std::string name;
  const ResolvedProcess* rp = nullptr;
  std::vector<const Stmt*> stack;   // the continuation; back() is the next statement
  std::map<std::string, PVal> locals;
  bool terminated = false;
  // A motion that started in an earlier step and runs on (durations): its statement, the time it still
  // runs, its arguments and the state at its start (what its start(v) reads).
  const Stmt* running = nullptr;
  Time left{0};
  std::map<std::string, Value> bindings;
  StateValues motion_start;
};

// ------------------------------------------------------------------------------------------------
// Shapes: flattening, local bounding boxes, an approximate signed excess (for the state search only:
// acceptance always goes through the evaluator and `contains`), and point sampling.

void primitives(const PlacedShape& s, std::vector<const PlacedShape*>& out, bool& unchecked) {
  if (s.kind == ShapeKind::Union) {
    for (const PlacedShape& p : s.parts) primitives(p, out, unchecked);
  } else if (s.kind == ShapeKind::Hull) {
    unchecked = true;  // contains() has no hull; the oracle does not guess one
  } else {
    out.push_back(&s);
  }
}

double sc(const PlacedShape& s, std::size_t i) { return i < s.scalars.size() ? s.scalars[i] : 0.0; }

bool local_bbox(const PlacedShape& s, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  switch (s.kind) {
    case ShapeKind::Box: {
      if (s.points.size() < 2) return false;
      const Eigen::Vector3d e(sc(s, 0), sc(s, 1), sc(s, 2));
      const Eigen::Vector3d h = s.points[1].cwiseAbs() + e;
      lo = s.points[0] - h;
      hi = s.points[0] + h;
      return true;
    }
    case ShapeKind::BoxCorners: {
      if (s.points.size() < 2) return false;
      const Eigen::Vector3d e(sc(s, 0), sc(s, 1), sc(s, 2));
      lo = s.points[0].cwiseMin(s.points[1]) - e;
      hi = s.points[0].cwiseMax(s.points[1]) + e;
      return true;
    }
    case ShapeKind::Cylinder: {
      const double r = sc(s, 0) + sc(s, 2), h = sc(s, 1), e = sc(s, 2);
      lo = Eigen::Vector3d(-r, -r, -e);
      hi = Eigen::Vector3d(r, r, h + e);
      return true;
    }
    case ShapeKind::Sphere: {
      const double r = sc(s, 0);
      lo = Eigen::Vector3d::Constant(-r);
      hi = Eigen::Vector3d::Constant(r);
      return true;
    }
    case ShapeKind::HalfSphere: {
      const double r = sc(s, 0);
      lo = Eigen::Vector3d(-r, -r, 0);
      hi = Eigen::Vector3d(r, r, r);
      return true;
    }
    case ShapeKind::Capsule: {
      const double r = sc(s, 0), h = sc(s, 1);
      lo = Eigen::Vector3d(-r, -r, std::min(0.0, h) - r);
      hi = Eigen::Vector3d(r, r, std::max(0.0, h) + r);
      return true;
    }
    case ShapeKind::HexPrism: {
      const double r = std::max(std::fabs(sc(s, 0)), std::fabs(sc(s, 1))) * 2.0 / std::sqrt(3.0) * 1.0000001;
      lo = Eigen::Vector3d(-r, -r, 0);
      hi = Eigen::Vector3d(r, r, sc(s, 2));
      return true;
    }
    case ShapeKind::Prism: {
      if (s.points.empty()) return false;
      lo = hi = s.points[0];
      for (const auto& p : s.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      lo.z() = 0;
      hi.z() = sc(s, 0);
      return true;
    }
    case ShapeKind::Ring:
    case ShapeKind::Sector: {
      const double r = std::fabs(sc(s, 1));
      lo = Eigen::Vector3d(-r, -r, 0);
      hi = Eigen::Vector3d(r, r, sc(s, 2));
      return true;
    }
    case ShapeKind::Union:
    case ShapeKind::Hull: return false;
  }
  return false;
}

// Approximately how far outside a primitive the point is (<= 0 inside). Only guides the search.
double excess(const PlacedShape& s, const Eigen::Vector3d& world) {
  if (s.kind == ShapeKind::Union) {
    double best = 1e9;
    for (const PlacedShape& p : s.parts) best = std::min(best, excess(p, world));
    return best;
  }
  if (s.kind == ShapeKind::Hull) return 1.0;
  const Eigen::Vector3d v = s.frame.inverse() * world;
  const double rho = std::hypot(v.x(), v.y());
  switch (s.kind) {
    case ShapeKind::Box:
    case ShapeKind::BoxCorners: {
      Eigen::Vector3d lo, hi;
      if (!local_bbox(s, lo, hi)) return 1.0;
      return std::max({lo.x() - v.x(), v.x() - hi.x(), lo.y() - v.y(), v.y() - hi.y(), lo.z() - v.z(), v.z() - hi.z()});
    }
    case ShapeKind::Cylinder: {
      const double r = sc(s, 0), h = sc(s, 1), e = sc(s, 2);
      return std::max({rho - r - e, -e - v.z(), v.z() - h - e});
    }
    case ShapeKind::Sphere: return v.norm() - sc(s, 0);
    case ShapeKind::HalfSphere: return std::max(v.norm() - sc(s, 0), -v.z());
    case ShapeKind::Capsule: {
      const double h = sc(s, 1);
      const double z = std::clamp(v.z(), std::min(0.0, h), std::max(0.0, h));
      return (v - Eigen::Vector3d(0, 0, z)).norm() - sc(s, 0);
    }
    case ShapeKind::HexPrism: {
      double m = std::max(-v.z(), v.z() - sc(s, 2));
      for (int k = 0; k < 6; ++k) {
        const double a = k * M_PI / 3;
        m = std::max(m, std::cos(a) * v.x() + std::sin(a) * v.y() - (k % 2 == 0 ? sc(s, 1) : sc(s, 0)));
      }
      return m;
    }
    case ShapeKind::Prism: {
      double m = std::max(-v.z(), v.z() - sc(s, 0));
      const auto& p = s.points;
      double area = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& a = p[i];
        const auto& b = p[(i + 1) % p.size()];
        area += a.x() * b.y() - b.x() * a.y();
      }
      const double orient = area >= 0 ? 1.0 : -1.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& a = p[i];
        const auto& b = p[(i + 1) % p.size()];
        const double len = std::hypot(b.x() - a.x(), b.y() - a.y());
        if (len == 0) continue;
        const double cross = (b.x() - a.x()) * (v.y() - a.y()) - (b.y() - a.y()) * (v.x() - a.x());
        m = std::max(m, -orient * cross / len);
      }
      return m;
    }
    case ShapeKind::Ring:
    case ShapeKind::Sector: {
      double m = std::max({-v.z(), v.z() - sc(s, 2), sc(s, 0) - rho, rho - sc(s, 1)});
      if (s.kind == ShapeKind::Sector && m <= 0) {
        const auto in = geometry::contains(s, world);
        if (in && !*in) m = 0.01;
      }
      return m;
    }
    default: return 1.0;
  }
}

bool inside(const PlacedShape& s, const Eigen::Vector3d& p) {
  const auto in = geometry::contains(s, p);
  return in && *in;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  for (;;) {
    Eigen::Vector3d d(n(rng), n(rng), n(rng));
    if (d.norm() > 1e-6) return d.normalized();
  }
}

// Points of the shape (world coordinates), each checked with `contains`: rejection samples in each
// primitive's local bounding box, its box corners that belong to it, and boundary points found by
// bisection along random rays from interior samples (a footprint touching another often does so with a
// vertex or a face, which interior samples alone would hardly reach).
std::vector<Eigen::Vector3d> sample_shape(const PlacedShape& s, std::mt19937_64& rng, int interior, int boundary,
                                          bool& unchecked) {
  std::vector<const PlacedShape*> prims;
  primitives(s, prims, unchecked);
  std::vector<Eigen::Vector3d> out;
  if (prims.empty()) return out;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int per = std::max(8, interior / static_cast<int>(prims.size()));
  const int per_b = std::max(4, boundary / static_cast<int>(prims.size()));
  for (const PlacedShape* p : prims) {
    Eigen::Vector3d lo, hi;
    if (!local_bbox(*p, lo, hi)) continue;
    if (!(lo.array() <= hi.array()).all() || !lo.allFinite() || !hi.allFinite()) continue;
    std::vector<Eigen::Vector3d> mine;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d local((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
      const Eigen::Vector3d w = p->frame * local;
      if (inside(*p, w)) mine.push_back(w);
    }
    const Eigen::Vector3d centre = p->frame * ((lo + hi) / 2);
    if (inside(*p, centre)) mine.push_back(centre);
    for (int attempt = 0; attempt < per * 12 && static_cast<int>(mine.size()) < per; ++attempt) {
      const Eigen::Vector3d local(lo.x() + u01(rng) * (hi.x() - lo.x()), lo.y() + u01(rng) * (hi.y() - lo.y()),
                                  lo.z() + u01(rng) * (hi.z() - lo.z()));
      const Eigen::Vector3d w = p->frame * local;
      if (inside(*p, w)) mine.push_back(w);
    }
    const double diag = (hi - lo).norm() * 2 + 1e-9;
    const std::size_t seeds = mine.size();
    for (int k = 0; k < per_b && seeds > 0; ++k) {
      const Eigen::Vector3d q = mine[std::uniform_int_distribution<std::size_t>(0, seeds - 1)(rng)];
      const Eigen::Vector3d d = random_unit(rng);
      double a = 0, b = diag;
      if (inside(*p, q + b * d)) continue;
      for (int it = 0; it < 50; ++it) {
        const double m = (a + b) / 2;
        (inside(*p, q + m * d) ? a : b) = m;
      }
      const Eigen::Vector3d w = q + a * d;
      if (inside(*p, w)) mine.push_back(w);
    }
    out.insert(out.end(), mine.begin(), mine.end());
  }
  return out;
}

// Whether the point lies at least `delta` inside both shapes, tested at 14 offsets (the 6 axes and the
// 8 diagonals): the convex hull of those offsets holds a ball of radius delta / sqrt(3).
const std::vector<Eigen::Vector3d>& offsets() {
  static const std::vector<Eigen::Vector3d> o = [] {
    std::vector<Eigen::Vector3d> v;
    for (int a = 0; a < 3; ++a)
      for (int s : {-1, 1}) v.push_back(Eigen::Vector3d::Unit(a) * s);
    for (int c = 0; c < 8; ++c) v.push_back(Eigen::Vector3d((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1).normalized());
    return v;
  }();
  return o;
}
bool deep_in(const PlacedShape& s, const Eigen::Vector3d& p, double delta) {
  if (!inside(s, p)) return false;
  for (const auto& o : offsets())
    if (!inside(s, p + o * delta)) return false;
  return true;
}
bool far_out(const PlacedShape& s, const Eigen::Vector3d& p, double delta) {
  if (inside(s, p)) return false;
  for (const auto& o : offsets())
    if (inside(s, p + o * delta)) return false;
  return true;
}

}  // namespace

// ------------------------------------------------------------------------------------------------

struct Oracle::Impl {
  std::unique_ptr<frontend::Model> model;
  frontend::ModelInfo info;
  std::vector<const ResolvedProcess*> procs;            // declaration order of the main file
  std::map<std::string, std::string> connections;        // "Q.w" -> "P.v"
  std::map<std::string, std::pair<double, double>> ranges;  // "P.v" -> [lo, hi] (infinite when absent)
  std::vector<std::string> state_keys;                   // every state variable, "P.v"
  std::vector<std::string> input_keys;                   // every input
  std::string load_error;

  const OracleOptions* opt = nullptr;
  std::mt19937_64* rng = nullptr;
  ExecutionResult* result = nullptr;

  // ---------------------------------------------------------------- setup
  bool setup(std::string* error) {
    for (const ResolvedProcess& p : info.processes) {
      (void)p;
    }
    const frontend::ModelFile& main = *model->files.back();
    for (const frontend::ProcessDecl& d : main.processes) {
      const ResolvedProcess* rp = info.process(d.name.text);
      if (!rp) {
        *error = "process " + d.name.text + " not resolved";
        return false;
      }
      procs.push_back(rp);
    }
    for (const frontend::ConnectDecl& c : main.connects) {
      connections[c.to_component.text + "." + c.to_input.text] = c.from_component.text + "." + c.from_var.text;
    }
    ModelEvaluator ev(info, {});
    for (const ResolvedProcess* rp : procs) {
      const std::string& P = rp->decl->name.text;
      for (const frontend::StateDecl* s : rp->type->states) {
        const std::string key = P + "." + s->name.text;
        state_keys.push_back(key);
        double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
        if (s->lower && s->upper) {
          frontend::Diagnostic err;
          const auto l = ev.evaluate(*s->lower, P, &err);
          const auto h = ev.evaluate(*s->upper, P, &err);
          const double* ld = l ? std::get_if<double>(&*l) : nullptr;
          const double* hd = h ? std::get_if<double>(&*h) : nullptr;
          if (!ld || !hd) {
            *error = "range of " + key + " cannot be evaluated: " + frontend::located_message(err);
            return false;
          }
          lo = *ld;
          hi = *hd;
        }
        ranges[key] = {lo, hi};
      }
      for (const frontend::Name* i : rp->type->inputs) input_keys.push_back(P + "." + i->text);
    }
    return true;
  }

  void apply_connections(StateValues& s) const {
    for (const auto& [to, from] : connections) {
      const auto it = s.find(from);
      if (it != s.end()) s[to] = it->second;
    }
  }

  // ---------------------------------------------------------------- formula residuals
  // A residual vector whose zero set is where the formula holds. Its length depends only on the
  // formula's structure (a disjunction keeps every branch's slots and zeroes the ones it does not
  // follow), so the numeric Jacobian of the search is well defined.
  struct RMode {
    double margin = 0.0;   // inequalities aim this far inside (the search); 0 when measuring
    double eq_slack = 0.0; // an equality within this is satisfied (eps when measuring)
    bool signed_eq = true; // the search wants a signed residual; measuring wants |a-b| - slack
  };
  struct RCtx {
    ModelEvaluator* ev;
    std::string process;                       // empty: the top level
    std::map<std::string, Value> bindings;
  };

  static bool names_binding_or_member(const RCtx& c, const ResolvedProcess& rp, const std::string& n) {
    if (c.bindings.count(n)) return true;
    const auto& t = *rp.type;
    return t.state(n) || t.has_input(n) || rp.param_values.count(n) || t.frame_by_name.count(n);
  }

  std::optional<double> scalar(const Expr& e, const RCtx& c) const {
    frontend::Diagnostic err;
    const auto v = c.ev->evaluate(e, c.process, &err, c.bindings);
    if (!v) return std::nullopt;
    if (const double* d = std::get_if<double>(&*v)) return *d;
    return std::nullopt;
  }

  void residuals(const Expr& e, bool neg, const RCtx& c, const RMode& m, std::vector<double>& out) const {
    const ResolvedProcess* rp = c.process.empty() ? nullptr : info.process(c.process);
    switch (e.kind) {
      case ExprKind::Bool: out.push_back(e.boolean != neg ? 0.0 : 1.0); return;
      case ExprKind::Unary:
        if (e.unary_op == UnaryOp::Not) {
          residuals(*e.args[0], !neg, c, m, out);
          return;
        }
        break;
      case ExprKind::Binary: {
        const BinaryOp op = e.binary_op;
        if (op == BinaryOp::And || op == BinaryOp::Or) {
          const bool conj = (op == BinaryOp::And) != neg;
          std::vector<double> a, b;
          residuals(*e.args[0], neg, c, m, a);
          residuals(*e.args[1], neg, c, m, b);
          if (!conj) {
            double na = 0, nb = 0;
            for (double x : a) na += x * x;
            for (double x : b) nb += x * x;
            if (na <= nb) std::fill(b.begin(), b.end(), 0.0);
            else std::fill(a.begin(), a.end(), 0.0);
          }
          out.insert(out.end(), a.begin(), a.end());
          out.insert(out.end(), b.begin(), b.end());
          return;
        }
        if (op == BinaryOp::Lt || op == BinaryOp::Le || op == BinaryOp::Gt || op == BinaryOp::Ge ||
            op == BinaryOp::Eq || op == BinaryOp::Ne) {
          const auto a = scalar(*e.args[0], c);
          const auto b = scalar(*e.args[1], c);
          if (!a || !b || std::isnan(*a) || std::isnan(*b)) {
            if (a && b) {  // NaN: undefined, never satisfied
              out.push_back(1e3);
              return;
            }
            break;  // not scalars (e.g. booleans): evaluate as a whole below
          }
          BinaryOp o = op;
          if (neg) {
            switch (op) {
              case BinaryOp::Lt: o = BinaryOp::Ge; break;
              case BinaryOp::Le: o = BinaryOp::Gt; break;
              case BinaryOp::Gt: o = BinaryOp::Le; break;
              case BinaryOp::Ge: o = BinaryOp::Lt; break;
              case BinaryOp::Eq: o = BinaryOp::Ne; break;
              case BinaryOp::Ne: o = BinaryOp::Eq; break;
              default: break;
            }
          }
          const double x = *a, y = *b;
          auto le = [&](double l, double r) { return std::max(0.0, l - r + m.margin); };
          switch (o) {
            case BinaryOp::Le: out.push_back(le(x, y)); return;
            case BinaryOp::Ge: out.push_back(le(y, x)); return;
            case BinaryOp::Lt: out.push_back(le(x, y) + (m.margin == 0 && x >= y && !m.signed_eq ? 0.0 : 0.0)); return;
            case BinaryOp::Gt: out.push_back(le(y, x)); return;
            case BinaryOp::Eq:
              out.push_back(m.signed_eq ? x - y : std::max(0.0, std::fabs(x - y) - m.eq_slack));
              return;
            case BinaryOp::Ne: out.push_back(std::fabs(x - y) > m.eq_slack ? 0.0 : 1e-3); return;
            default: break;
          }
        }
        break;
      }
      case ExprKind::Ident:
        if (rp && !names_binding_or_member(c, *rp, e.text)) {
          const auto it = rp->type->macros.find(e.text);
          if (it != rp->type->macros.end() && !it->second->is_shape && it->second->params.empty()) {
            RCtx inner{c.ev, c.process, {}};
            residuals(*it->second->body, neg, inner, m, out);
            return;
          }
        }
        break;
      case ExprKind::Field:
        if (e.args[0]->kind == ExprKind::Ident) {
          if (const ResolvedProcess* q = info.process(e.args[0]->text)) {
            RCtx inner{c.ev, e.args[0]->text, {}};
            if (!names_binding_or_member(inner, *q, e.text)) {
              const auto it = q->type->macros.find(e.text);
              if (it != q->type->macros.end() && !it->second->is_shape && it->second->params.empty()) {
                residuals(*it->second->body, neg, inner, m, out);
                return;
              }
            }
          }
        }
        break;
      case ExprKind::Call: {
        if (rp) {
          const auto it = rp->type->macros.find(e.text);
          if (it != rp->type->macros.end() && !it->second->is_shape && it->second->params.size() == e.args.size()) {
            RCtx inner{c.ev, c.process, {}};
            bool ok = true;
            for (std::size_t i = 0; i < e.args.size(); ++i) {
              const auto v = scalar(*e.args[i], c);
              if (!v) {
                ok = false;
                break;
              }
              inner.bindings[it->second->params[i].text] = *v;
            }
            if (ok) {
              residuals(*it->second->body, neg, inner, m, out);
              return;
            }
          }
        }
        if (e.text == "inside" && e.args.size() == 2) {
          frontend::Diagnostic err;
          const auto p = c.ev->evaluate(*e.args[0], c.process, &err, c.bindings);
          const auto s = c.ev->evaluate(*e.args[1], c.process, &err, c.bindings);
          const auto* pp = p ? std::get_if<geometry::PointValue>(&*p) : nullptr;
          const auto* ss = s ? std::get_if<PlacedShape>(&*s) : nullptr;
          if (pp && ss) {
            const bool in = inside(*ss, pp->p);
            const double x = excess(*ss, pp->p);
            if (!neg) out.push_back(in && x <= -m.margin ? 0.0 : std::max(x + m.margin, m.margin > 0 ? m.margin : 1e-300));
            else out.push_back(!in && x >= m.margin ? 0.0 : std::max(-x + m.margin, m.margin > 0 ? m.margin : 1e-300));
            return;
          }
        }
        break;
      }
      default: break;
    }
    // Anything else: evaluate the whole formula; all or nothing.
    frontend::Diagnostic err;
    const auto v = c.ev->evaluate(e, c.process, &err, c.bindings);
    const bool* b = v ? std::get_if<bool>(&*v) : nullptr;
    if (!b) {
      out.push_back(1e3);
      return;
    }
    out.push_back(*b != neg ? 0.0 : 1.0);
  }

  // ---------------------------------------------------------------- goals and the state search
  struct Goal {
    const Expr* e = nullptr;   // null: a range atom lo <= key <= hi
    std::string process;
    std::map<std::string, Value> bindings;
    std::string key;
    double lo = 0, hi = 0;
    std::string label;         // for messages
  };

  std::vector<Goal> invariant_goals() const {
    std::vector<Goal> goals;
    for (const ResolvedProcess* rp : procs) {
      for (const Expr* inv : rp->type->invariants) {
        Goal g;
        g.e = inv;
        g.process = rp->decl->name.text;
        g.label = "invariant of " + g.process;
        goals.push_back(std::move(g));
      }
    }
    for (const auto& [key, r] : ranges) {
      if (std::isinf(r.first) && std::isinf(r.second)) continue;
      Goal g;
      g.key = key;
      g.lo = r.first;
      g.hi = r.second;
      g.label = "range of " + key;
      goals.push_back(std::move(g));
    }
    return goals;
  }

  std::unique_ptr<ModelEvaluator> evaluator(const StateValues& s, const StateValues* start, double eps) const {
    auto ev = std::make_unique<ModelEvaluator>(info, s);
    ev->set_equality_tolerance(eps);
    if (start) ev->set_start_state(*start);
    return ev;
  }

  std::vector<double> goal_residuals(const std::vector<Goal>& goals, const StateValues& s, const StateValues* start,
                                     const RMode& m) const {
    auto ev = evaluator(s, start, 1e-12);
    std::vector<double> r;
    for (const Goal& g : goals) {
      if (!g.e) {
        const double x = s.at(g.key);
        r.push_back(std::max(0.0, g.lo - x + m.margin));
        r.push_back(std::max(0.0, x - g.hi + m.margin));
        continue;
      }
      RCtx c{ev.get(), g.process, g.bindings};
      residuals(*g.e, false, c, m, r);
    }
    for (double& x : r)
      if (!std::isfinite(x)) x = 1e3;
    return r;
  }

  // Whether every goal holds at `s`, by the evaluator (not by the residuals).
  bool goals_hold(const std::vector<Goal>& goals, const StateValues& s, const StateValues* start, double eps,
                  std::string* failed = nullptr) const {
    auto ev = evaluator(s, start, eps);
    for (const Goal& g : goals) {
      bool ok;
      if (!g.e) {
        const double x = s.at(g.key);
        ok = g.lo <= x && x <= g.hi;
      } else {
        frontend::Diagnostic err;
        const auto v = ev->evaluate(*g.e, g.process, &err, g.bindings);
        const bool* b = v ? std::get_if<bool>(&*v) : nullptr;
        ok = b && *b;
      }
      if (!ok) {
        if (failed) *failed = g.label;
        return false;
      }
    }
    return true;
  }

  // Levenberg-Marquardt on the residuals over the free keys, from `x0`. Returns the state reached.
  StateValues levenberg_marquardt(const std::vector<Goal>& goals, StateValues s, const std::vector<std::string>& free,
                                  const StateValues* start, const RMode& m) const {
    const int n = static_cast<int>(free.size());
    auto eval_at = [&](const Eigen::VectorXd& x) {
      for (int i = 0; i < n; ++i) s[free[i]] = x[i];
      apply_connections(s);
      const auto r = goal_residuals(goals, s, start, m);
      return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())));
    };
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = s.at(free[i]);
    Eigen::VectorXd r = eval_at(x);
    double cost = r.squaredNorm();
    double lambda = 1e-3;
    for (int it = 0; it < 100 && cost > 0; ++it) {
      Eigen::MatrixXd J(r.size(), n);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd xh = x;
        // A step well below the distance to the solution: residuals like dist(p, q) are cones, whose
        // finite differences across the apex point the wrong way.
        const double scale = 1.0 + std::fabs(x[i]);
        const double h = std::clamp(1e-3 * std::sqrt(cost), 1e-13 * scale, 1e-7 * scale);
        xh[i] += h;
        J.col(i) = (eval_at(xh) - r) / h;
      }
      const Eigen::MatrixXd JtJ = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * r;
      bool improved = false;
      for (int tries = 0; tries < 8; ++tries) {
        Eigen::MatrixXd A = JtJ;
        A.diagonal().array() += lambda * (JtJ.diagonal().array() + 1e-12);
        const Eigen::VectorXd dx = A.ldlt().solve(-g);
        if (!dx.allFinite()) {
          lambda *= 10;
          continue;
        }
        const Eigen::VectorXd xn = x + dx;
        const Eigen::VectorXd rn = eval_at(xn);
        const double cn = rn.squaredNorm();
        if (cn < cost) {
          x = xn;
          r = rn;
          cost = cn;
          lambda = std::max(lambda / 3, 1e-12);
          improved = true;
          break;
        }
        lambda *= 4;
      }
      if (!improved) break;
    }
    for (int i = 0; i < n; ++i) s[free[i]] = x[i];
    apply_connections(s);
    return s;
  }

  double random_value(const std::string& key, double current) const {
    std::uniform_real_distribution<double> u01(0, 1);
    std::normal_distribution<double> n01(0, 1);
    const auto it = ranges.find(key);
    const double lo = it == ranges.end() ? -INFINITY : it->second.first;
    const double hi = it == ranges.end() ? INFINITY : it->second.second;
    if (std::isfinite(lo) && std::isfinite(hi)) {
      if (u01(*rng) < 0.6) return lo + u01(*rng) * (hi - lo);
      return std::clamp(current + n01(*rng) * 0.1 * (hi - lo + 1e-9), lo, hi);
    }
    const double scale = u01(*rng) < 0.3 ? 10.0 : 1.0;
    double v = current + n01(*rng) * scale;
    if (std::isfinite(lo)) v = std::max(v, lo);
    if (std::isfinite(hi)) v = std::min(v, hi);
    return v;
  }

  // The search lands within ~1e-15 of an exact solution (x == 2.06 gives 2.0600000000000005); a
  // motion that does not move a variable, or a target written with few digits, should give the exact
  // value, or the next inv (min(start(x), tx) <= x) would fail by that dust. So each free variable is
  // tried at its value in `base` (when within 1e-9) and at its value rounded to 12 significant digits,
  // and kept there when every goal still holds.
  StateValues snap(const std::vector<Goal>& goals, StateValues s, const StateValues& base, const std::vector<std::string>& free,
                   const StateValues* start) const {
    for (const std::string& f : free) {
      const double v = s.at(f);
      std::vector<double> candidates;
      if (std::fabs(base.at(f) - v) <= 1e-9 * (1 + std::fabs(v))) candidates.push_back(base.at(f));
      if (v != 0 && std::isfinite(v)) {
        const double scale = std::pow(10.0, 11 - std::floor(std::log10(std::fabs(v))));
        candidates.push_back(std::round(v * scale) / scale);
      }
      for (double c : candidates) {
        if (c == v) break;
        StateValues t = s;
        t[f] = c;
        apply_connections(t);
        if (goals_hold(goals, t, start, 1e-12)) {
          s = std::move(t);
          break;
        }
      }
    }
    return s;
  }

  // A state that differs from `base` only on `free` (and connected inputs) and satisfies every goal by
  // the evaluator at tolerance 1e-12, or nullopt. `seeds` are preferred starting points.
  std::optional<StateValues> find_state(const std::vector<Goal>& goals, const StateValues& base,
                                        const std::vector<std::string>& free, const StateValues* start,
                                        const std::vector<StateValues>& seeds, int restarts) const {
    constexpr double kAccept = 1e-12;
    if (free.empty()) {
      StateValues s = base;
      apply_connections(s);
      return goals_hold(goals, s, start, kAccept) ? std::optional(s) : std::nullopt;
    }
    for (int k = 0; k < restarts; ++k) {
      StateValues s = base;
      if (k < static_cast<int>(seeds.size())) {
        s = seeds[k];
      } else {
        for (const std::string& f : free) s[f] = random_value(f, base.at(f));
      }
      apply_connections(s);
      if (goals_hold(goals, s, start, kAccept)) return snap(goals, s, base, free, start);
      RMode m;
      m.margin = 1e-9;
      s = levenberg_marquardt(goals, s, free, start, m);
      if (goals_hold(goals, s, start, kAccept)) return snap(goals, s, base, free, start);
      m.margin = 0;  // degenerate intervals (lo <= x <= lo) have no interior
      s = levenberg_marquardt(goals, s, free, start, m);
      if (goals_hold(goals, s, start, kAccept)) return snap(goals, s, base, free, start);
      // Dust below the search's resolution: the rounded values may hold where the raw ones do not.
      // Posts such as dist(pos, dst) <= 0 hold only exactly: try the state rounded to 12, 10 and 8
      // significant digits (absolute 1e-9 for values near 0), which hits targets written with few digits.
      for (int digits : {12, 10, 8}) {
        StateValues rounded = s;
        for (const std::string& f : free) {
          const double v = rounded.at(f);
          if (!std::isfinite(v)) continue;
          if (std::fabs(v) < 1e-9) {
            rounded[f] = 0.0;
            continue;
          }
          const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(std::fabs(v))));
          rounded[f] = std::round(v * scale) / scale;
        }
        apply_connections(rounded);
        if (goals_hold(goals, rounded, start, kAccept)) return rounded;
      }
      if (std::getenv("PGCD_ORACLE_DEBUG")) {
        std::string failed;
        goals_hold(goals, s, start, kAccept, &failed);
        RMode dm;
        const auto r = goal_residuals(goals, s, start, dm);
        double worst = 0;
        for (double x : r) worst = std::max(worst, std::fabs(x));
        std::fprintf(stderr, "search restart %d: fails %s, worst residual %g at %s\n", k, failed.c_str(), worst,
                     format_state(s).c_str());
      }
    }
    return std::nullopt;
  }

  // How far a formula that the evaluator finds false is from holding (equalities beyond eps).
  double magnitude(const Expr& e, const std::string& process, const std::map<std::string, Value>& bindings,
                   const StateValues& s, const StateValues* start) const {
    auto ev = evaluator(s, start, opt->eps);
    RMode m;
    m.margin = 0;
    m.signed_eq = false;
    m.eq_slack = opt->eps;
    std::vector<double> r;
    RCtx c{ev.get(), process, bindings};
    residuals(e, false, c, m, r);
    double worst = 0;
    for (double x : r) worst = std::max(worst, std::isfinite(x) ? std::fabs(x) : 1e3);
    return worst;
  }

  // ---------------------------------------------------------------- program interpretation
  std::optional<double> physical(const std::string& name, const StateValues& s) const {
    std::size_t best = 0;
    std::optional<double> value;
    for (const ResolvedProcess* rp : procs) {
      const std::string& P = rp->decl->name.text;
      if (name.size() <= P.size() + 1 || name.compare(0, P.size(), P) != 0 || name[P.size()] != '_') continue;
      const std::string var = name.substr(P.size() + 1);
      if ((rp->type->state(var) || rp->type->has_input(var)) && P.size() > best) {
        best = P.size();
        value = s.at(P + "." + var);
      }
    }
    return value;
  }

  PVal peval(const Expr& e, const Proc& p, const StateValues& s) const {
    switch (e.kind) {
      case ExprKind::Number: return PVal::num(e.number);
      case ExprKind::Bool: return PVal::boolean(e.boolean);
      case ExprKind::String: return PVal{};
      case ExprKind::Ident: {
        if (const auto it = p.locals.find(e.text); it != p.locals.end()) return it->second;
        if (const auto v = physical(e.text, s)) return PVal::num(*v);
        return PVal{};
      }
      case ExprKind::Unary: {
        const PVal a = peval(*e.args[0], p, s);
        if (e.unary_op == UnaryOp::Not) {
          const Truth t = truth(a);
          return t == Truth::Unknown ? PVal{} : PVal::boolean(t == Truth::False);
        }
        if (a.is_number()) return PVal::num(-a.number());
        if (a.spatial()) return PVal::point(-a.v, a.k == PVal::K::Vector);
        return PVal{};
      }
      case ExprKind::Binary: {
        const BinaryOp op = e.binary_op;
        if (op == BinaryOp::And || op == BinaryOp::Or) {
          // Three-valued (SEMANTICS §3): false && e is false, true || e is true.
          const Truth ta = truth(peval(*e.args[0], p, s));
          if (op == BinaryOp::And && ta == Truth::False) return PVal::boolean(false);
          if (op == BinaryOp::Or && ta == Truth::True) return PVal::boolean(true);
          const Truth tb = truth(peval(*e.args[1], p, s));
          if (op == BinaryOp::And) {
            if (tb == Truth::False) return PVal::boolean(false);
            if (ta == Truth::True && tb == Truth::True) return PVal::boolean(true);
          } else {
            if (tb == Truth::True) return PVal::boolean(true);
            if (ta == Truth::False && tb == Truth::False) return PVal::boolean(false);
          }
          return PVal{};
        }
        const PVal a = peval(*e.args[0], p, s);
        const PVal b = peval(*e.args[1], p, s);
        if (op == BinaryOp::Eq || op == BinaryOp::Ne) {
          bool eq;
          if (a.k == PVal::K::Bool && b.k == PVal::K::Bool) eq = a.b == b.b;
          else if (a.is_number() && b.is_number()) eq = a.number() == b.number();
          else if (a.spatial() && b.spatial()) eq = a.v == b.v;
          else return PVal{};
          return PVal::boolean(op == BinaryOp::Eq ? eq : !eq);
        }
        if (a.is_number() && b.is_number()) {
          const double x = a.number(), y = b.number();
          switch (op) {
            case BinaryOp::Add: return PVal::num(x + y);
            case BinaryOp::Sub: return PVal::num(x - y);
            case BinaryOp::Mul: return PVal::num(x * y);
            case BinaryOp::Div: return PVal::num(x / y);
            case BinaryOp::Mod: return PVal::num(floored_mod(x, y));
            case BinaryOp::Pow: return PVal::num(std::pow(x, y));
            case BinaryOp::Lt: return PVal::boolean(x < y);
            case BinaryOp::Le: return PVal::boolean(x <= y);
            case BinaryOp::Gt: return PVal::boolean(x > y);
            case BinaryOp::Ge: return PVal::boolean(x >= y);
            default: return PVal{};
          }
        }
        if (a.spatial() && b.spatial() && (op == BinaryOp::Add || op == BinaryOp::Sub)) {
          const bool vec = op == BinaryOp::Sub ? (a.k == b.k) : (a.k == PVal::K::Vector && b.k == PVal::K::Vector);
          return PVal::point(op == BinaryOp::Add ? Eigen::Vector3d(a.v + b.v) : Eigen::Vector3d(a.v - b.v), vec);
        }
        if (op == BinaryOp::Mul && a.spatial() && b.is_number()) return PVal::point(a.v * b.number(), a.k == PVal::K::Vector);
        if (op == BinaryOp::Mul && b.spatial() && a.is_number()) return PVal::point(b.v * a.number(), b.k == PVal::K::Vector);
        if (op == BinaryOp::Div && a.spatial() && b.is_number()) return PVal::point(a.v / b.number(), a.k == PVal::K::Vector);
        return PVal{};
      }
      case ExprKind::Call: {
        std::vector<PVal> a;
        for (const auto& x : e.args) a.push_back(peval(*x, p, s));
        auto num1 = [&](double (*f)(double)) {
          return a.size() == 1 && a[0].is_number() ? PVal::num(f(a[0].number())) : PVal{};
        };
        const std::string& f = e.text;
        if (f == "sin") return num1([](double x) { return std::sin(x); });
        if (f == "cos") return num1([](double x) { return std::cos(x); });
        if (f == "tan") return num1([](double x) { return std::tan(x); });
        if (f == "abs") return num1([](double x) { return std::fabs(x); });
        if (f == "sqrt") return num1([](double x) { return std::sqrt(x); });
        if (f == "atan2" && a.size() == 2 && a[0].is_number() && a[1].is_number())
          return PVal::num(std::atan2(a[0].number(), a[1].number()));
        if ((f == "Pnt" || f == "Vec") && a.size() == 3 && a[0].is_number() && a[1].is_number() && a[2].is_number())
          return PVal::point(Eigen::Vector3d(a[0].number(), a[1].number(), a[2].number()), f == "Vec");
        return PVal{};
      }
      case ExprKind::Field: {
        const PVal a = peval(*e.args[0], p, s);
        const int i = e.text == "x" ? 0 : e.text == "y" ? 1 : e.text == "z" ? 2 : -1;
        if (a.spatial() && i >= 0) return PVal::num(a.v[i]);
        return PVal{};
      }
    }
    return PVal{};
  }

  static void push_reversed(std::vector<const Stmt*>& stack, const std::vector<frontend::StmtPtr>& stmts) {
    for (auto it = stmts.rbegin(); it != stmts.rend(); ++it) stack.push_back(it->get());
  }

  static void normalize(Proc& p) {
    while (!p.stack.empty() && p.stack.back()->kind == StmtKind::Block) {
      const Stmt* b = p.stack.back();
      p.stack.pop_back();
      push_reversed(p.stack, b->stmts);
    }
    if (p.stack.empty()) p.terminated = true;
  }

  static bool is_local(const Stmt& s) {
    switch (s.kind) {
      case StmtKind::Skip:
      case StmtKind::Assign:
      case StmtKind::If:
      case StmtKind::While:
      case StmtKind::Exit:
      case StmtKind::Print:
      case StmtKind::Checkpoint: return true;
      default: return false;
    }
  }

  bool branch(Truth t) const {
    if (t == Truth::Unknown) return std::bernoulli_distribution(0.5)(*rng);
    return t == Truth::True;
  }

  // One local step of p (its top statement is local).
  std::string local_step(Proc& p, const StateValues& s) {
    const Stmt* st = p.stack.back();
    std::string text = p.name + ": ";
    switch (st->kind) {
      case StmtKind::Skip: p.stack.pop_back(); text += "skip"; break;
      case StmtKind::Print: p.stack.pop_back(); text += "print"; break;
      case StmtKind::Checkpoint: p.stack.pop_back(); text += "checkpoint"; break;
      case StmtKind::Assign: {
        p.stack.pop_back();
        const PVal v = peval(*st->value, p, s);
        if (st->target->kind == ExprKind::Ident) {
          p.locals[st->target->text] = v;
          text += st->target->text + " = " + pval_text(v);
        } else if (st->target->kind == ExprKind::Field && st->target->args[0]->kind == ExprKind::Ident) {
          PVal& obj = p.locals[st->target->args[0]->text];
          const int i = st->target->text == "x" ? 0 : st->target->text == "y" ? 1 : st->target->text == "z" ? 2 : -1;
          if (obj.spatial() && i >= 0 && v.is_number()) obj.v[i] = v.number();
          else obj = PVal{};
          text += "field assignment";
        }
        break;
      }
      case StmtKind::If: {
        p.stack.pop_back();
        const bool t = branch(truth(peval(*st->cond, p, s)));
        if (t && st->body) p.stack.push_back(st->body.get());
        if (!t && st->else_body) p.stack.push_back(st->else_body.get());
        text += std::string("if -> ") + (t ? "then" : "else");
        break;
      }
      case StmtKind::While: {
        const bool t = branch(truth(peval(*st->cond, p, s)));
        if (t) {
          if (st->body) p.stack.push_back(st->body.get());
        } else {
          p.stack.pop_back();
        }
        text += std::string("while -> ") + (t ? "body" : "exit loop");
        break;
      }
      case StmtKind::Exit:
        p.stack.clear();
        p.terminated = true;
        text += "exit";
        break;
      default: break;
    }
    normalize(p);
    if (p.terminated) text += " (terminated)";
    return text;
  }

  // The case of `recv`'s top receive that accepts `label` from `sender`, if it waits for one.
  static const frontend::ReceiveCase* accepting(const Proc& recv, const std::string& sender, const std::string& label) {
    if (recv.terminated || recv.stack.empty()) return nullptr;
    const Stmt* r = recv.stack.back();
    if (r->kind != StmtKind::Receive) return nullptr;
    if (r->sender && *r->sender != sender) return nullptr;
    for (const auto& c : r->cases)
      if (c.message == label) return &c;
    return nullptr;
  }

  // A point or vector of `from`'s root frame in `to`'s root frame (SEMANTICS §3), at state s.
  PVal shift(const PVal& v, const std::string& from, const std::string& to, const StateValues& s) const {
    if (!v.spatial()) return v;
    const ResolvedProcess* a = info.process(from);
    const ResolvedProcess* b = info.process(to);
    if (a->parent == b->parent && a->mount == b->mount) return v;  // the same place: the same frame
    ModelEvaluator ev(info, s);
    frontend::Diagnostic err;
    const auto fa = ev.frame(from, "root", &err);
    const auto fb = ev.frame(to, "root", &err);
    if (!fa || !fb) return PVal{};
    const Eigen::Isometry3d t = fb->inverse() * *fa;
    return PVal::point(v.k == PVal::K::Point ? Eigen::Vector3d(t * v.v) : Eigen::Vector3d(t.linear() * v.v), v.k == PVal::K::Vector);
  }

  // ---------------------------------------------------------------- geometry checks
  std::optional<PlacedShape> own_shape(ModelEvaluator& ev, const ResolvedProcess& rp, const frontend::FootprintDecl* fp) const {
    if (!fp) return std::nullopt;
    frontend::Diagnostic err;
    const auto v = ev.evaluate(*fp->shape, rp.decl->name.text, &err);
    if (!v) return std::nullopt;
    if (const auto* s = std::get_if<PlacedShape>(&*v)) return *s;
    return std::nullopt;
  }

  std::optional<PlacedShape> obstacle_shape(ModelEvaluator& ev, const frontend::ObstacleDecl& o) const {
    frontend::Diagnostic err;
    Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
    if (o.place.component && o.place.component->text != "world") {
      const auto f = ev.frame(o.place.component->text, o.place.mount ? o.place.mount->text : "root", &err);
      if (!f) return std::nullopt;
      root = *f;
    } else if (o.place.mount) {
      const auto f = ev.world_mount(o.place.mount->text, &err);
      if (!f) return std::nullopt;
      root = *f;
    }
    const auto v = ev.evaluate(*o.shape, "", &err, {}, root);
    if (!v) return std::nullopt;
    if (const auto* s = std::get_if<PlacedShape>(&*v)) return *s;
    return std::nullopt;
  }

  // A point in both shapes, found by sampling each and testing membership in the other.
  std::optional<std::pair<Eigen::Vector3d, bool>> common_point(const PlacedShape& a, const PlacedShape& b, bool touching) {
    bool unchecked = false;
    const double delta = touching ? 2 * (opt->eps + 1e-8) : 1e-8;
    std::optional<Eigen::Vector3d> marginal;
    for (int dir = 0; dir < 2; ++dir) {
      const PlacedShape& x = dir == 0 ? a : b;
      const PlacedShape& y = dir == 0 ? b : a;
      for (const Eigen::Vector3d& p : sample_shape(x, *rng, opt->shape_samples, opt->boundary_samples, unchecked)) {
        if (!inside(y, p) || !inside(x, p)) continue;
        if (deep_in(x, p, delta) && deep_in(y, p, delta)) return std::pair{p, true};
        if (!marginal) marginal = p;
      }
    }
    if (unchecked) ++result->unchecked_shapes;
    // Touching pairs may share boundary points (SEMANTICS §5): only a deep point counts.
    if (marginal && !touching) return std::pair{*marginal, false};
    return std::nullopt;
  }

  // A point of `own` outside `outer`.
  std::optional<std::pair<Eigen::Vector3d, bool>> escaping_point(const PlacedShape& own, const PlacedShape& outer) {
    bool unchecked = false;
    std::vector<const PlacedShape*> prims;
    primitives(outer, prims, unchecked);
    if (unchecked) {
      ++result->unchecked_shapes;
      return std::nullopt;
    }
    std::optional<Eigen::Vector3d> marginal;
    for (const Eigen::Vector3d& p : sample_shape(own, *rng, opt->shape_samples, opt->boundary_samples, unchecked)) {
      if (inside(outer, p)) continue;
      if (far_out(outer, p, 1e-8)) return std::pair{p, true};
      if (!marginal) marginal = p;
    }
    if (unchecked) ++result->unchecked_shapes;
    if (marginal) return std::pair{*marginal, false};
    return std::nullopt;
  }

  // Records a violation; returns true when it ends the execution: a robust one, except a containment
  // (a contract between a process's own and motion footprints, reported once per kind of failure and
  // not ending the run, so that an execution of a model whose abstract footprint is too small still
  // goes on to its collisions).
  bool report(Violation v) {
    const bool ends = v.robust && v.kind != "containment";
    if (v.kind == "containment") {
      for (const Violation& old : result->violations)
        if (old.kind == v.kind && old.what == v.what && old.robust == v.robust) return false;
    }
    result->violations.push_back(std::move(v));
    return ends;
  }

  struct Moving {
    Proc* proc;
    const Stmt* stmt;
    const MotionDecl* motion;
    std::map<std::string, Value> bindings;
    bool starts = true;  // the motion starts in this step (pre, annotation, pre footprint)
    bool ends = true;    // and ends at its end (post, post footprint); otherwise inv and inv footprint
    Time left{1};        // a plain motion: the time it still runs at the step's start
  };

  static frontend::FootprintRole role_of(const Moving& m, frontend::FootprintRole role) {
    if ((role == frontend::FootprintRole::Pre && !m.starts) || (role == frontend::FootprintRole::Post && !m.ends))
      return frontend::FootprintRole::Inv;
    return role;
  }

  const Expr* motion_fp(const Moving& m, frontend::FootprintRole role) const {
    if (const Expr* e = frontend::motion_footprint(*m.motion, role)) return e;
    const auto& t = *m.proc->rp->type;
    if (t.abstract) return t.abstract->shape.get();
    return t.own ? t.own->shape.get() : nullptr;
  }

  // Own footprints pairwise and against obstacles, own inside abstract, and (when `role` is set) own
  // inside each moving process's motion footprint of that role. True when a robust violation was found.
  bool check_geometry(const StateValues& s, const StateValues* start, const std::vector<Moving>& moving,
                      std::optional<frontend::FootprintRole> role, int round, const std::string& moment) {
    ++result->states_checked;
    ModelEvaluator ev(info, s);
    ev.set_equality_tolerance(opt->eps);
    std::vector<std::pair<std::string, PlacedShape>> own;
    for (const ResolvedProcess* rp : procs) {
      if (auto sh = own_shape(ev, *rp, rp->type->own)) own.emplace_back(rp->decl->name.text, std::move(*sh));
    }
    auto violation = [&](std::string kind, std::string what, const Eigen::Vector3d& p, bool robust) {
      Violation v;
      v.kind = std::move(kind);
      v.what = std::move(what);
      v.round = round;
      v.moment = moment;
      v.state = s;
      v.point = p;
      v.robust = robust;
      return report(std::move(v));
    };
    for (std::size_t i = 0; i < own.size(); ++i) {
      for (std::size_t j = i + 1; j < own.size(); ++j) {
        const bool touching = info.touching.count({own[i].first, own[j].first}) > 0;
        if (const auto c = common_point(own[i].second, own[j].second, touching)) {
          if (violation("collision", own[i].first + " and " + own[j].first + (touching ? " (touching allowed)" : ""),
                        c->first, c->second))
            return true;
        }
      }
      for (const frontend::ObstacleDecl* o : info.obstacles) {
        const auto obs = obstacle_shape(ev, *o);
        if (!obs) continue;
        const bool touching = info.touching.count({own[i].first, o->name.text}) > 0;
        if (const auto c = common_point(own[i].second, *obs, touching)) {
          if (violation("obstacle", own[i].first + " and obstacle " + o->name.text, c->first, c->second)) return true;
        }
      }
    }
    for (const ResolvedProcess* rp : procs) {
      if (!rp->type->abstract) continue;
      const auto o = own_shape(ev, *rp, rp->type->own);
      const auto a = own_shape(ev, *rp, rp->type->abstract);
      if (!o || !a) continue;
      if (const auto c = escaping_point(*o, *a)) {
        if (violation("containment", rp->decl->name.text + "'s own footprint outside its abstract footprint", c->first,
                      c->second))
          return true;
      }
    }
    if (!role) return false;
    ModelEvaluator ev_start(info, s);
    ev_start.set_equality_tolerance(opt->eps);
    if (start) ev_start.set_start_state(*start);
    for (const Moving& m : moving) {
      const Expr* fp = motion_fp(m, role_of(m, *role));
      if (!fp) continue;
      frontend::Diagnostic err;
      const auto v = ev_start.evaluate(*fp, m.proc->name, &err, m.bindings);
      const auto* outer = v ? std::get_if<PlacedShape>(&*v) : nullptr;
      const auto o = own_shape(ev, *m.proc->rp, m.proc->rp->type->own);
      if (!outer || !o) continue;
      if (const auto c = escaping_point(*o, *outer)) {
        if (violation("containment",
                      m.proc->name + "'s own footprint outside its " + frontend::footprint_role_name(role_of(m, *role)) +
                          " footprint of " + m.motion->name.text,
                      c->first, c->second))
          return true;
      }
    }
    return false;
  }

  // A formula that must hold (annotation or pre) at s; records a violation if not.
  bool check_formula(const Expr& f, const std::string& process, const std::map<std::string, Value>& bindings,
                     const StateValues& s, const std::string& kind, const std::string& what, int round) {
    ModelEvaluator ev(info, s);
    ev.set_equality_tolerance(opt->eps);
    frontend::Diagnostic err;
    const auto v = ev.evaluate(f, process, &err, bindings);
    const bool* b = v ? std::get_if<bool>(&*v) : nullptr;
    if (b && *b) return false;
    Violation viol;
    viol.kind = kind;
    viol.what = what + ": " + frontend::print_expr(f) + (b ? "" : " (cannot be evaluated: " + frontend::located_message(err) + ")");
    viol.round = round;
    viol.moment = "start";
    viol.state = s;
    viol.magnitude = b ? magnitude(f, process, bindings, s, nullptr) : 1e3;
    // The oracle's own states are exact only to ~1e-12 (posts solved numerically): smaller failures
    // beyond eps are marginal.
    viol.robust = viol.magnitude > 1e-10;
    return report(std::move(viol));
  }

  // ---------------------------------------------------------------- the execution
  std::optional<Value> motion_argument(const frontend::MotionParam& mp, const Expr& a, const Proc& p,
                                       const StateValues& s, std::string* why) const {
    ModelEvaluator ev(info, s);
    frontend::Diagnostic err;
    if (mp.sort == frontend::Sort::Scalar) {
      const PVal v = peval(a, p, s);
      if (!v.is_number()) {
        *why = "argument " + mp.name.text + " is not a known number: " + frontend::print_expr(a);
        return std::nullopt;
      }
      return Value(v.number());
    }
    const bool vector = mp.sort == frontend::Sort::Vector;
    Eigen::Isometry3d frame;
    Eigen::Vector3d local;
    if (frontend::is_point_literal(a)) {
      // A point written in the call is read in the parameter's frame (docs/model-language.md §5).
      for (int i = 0; i < 3; ++i) {
        const PVal c = peval(*a.args[i], p, s);
        if (!c.is_number()) {
          *why = "argument " + mp.name.text + " has an unknown coordinate";
          return std::nullopt;
        }
        local[i] = c.number();
      }
      if (mp.frame && mp.frame->text == "world") {
        frame = Eigen::Isometry3d::Identity();
      } else {
        const auto f = ev.frame(p.name, mp.frame ? mp.frame->text : "root", &err);
        if (!f) {
          *why = frontend::located_message(err);
          return std::nullopt;
        }
        frame = *f;
      }
    } else {
      // A value the program holds: in the process's root frame.
      const PVal v = peval(a, p, s);
      if (!v.spatial()) {
        *why = "argument " + mp.name.text + " is not a known point or vector: " + frontend::print_expr(a);
        return std::nullopt;
      }
      local = v.v;
      const auto f = ev.frame(p.name, "root", &err);
      if (!f) {
        *why = frontend::located_message(err);
        return std::nullopt;
      }
      frame = *f;
    }
    if (vector) return Value(geometry::VectorValue{frame.linear() * local});
    return Value(geometry::PointValue{frame * local});
  }

  void end(ExecutionResult::End e, std::string why = "") {
    result->end = e;
    result->end_reason = std::move(why);
  }

  void run(const OracleOptions& options, std::mt19937_64& r, ExecutionResult& out) {
    opt = &options;
    rng = &r;
    result = &out;

    // The initial state: the `initial` values; every other variable and every unconnected input free
    // within the invariant (docs/model-language.md §5).
    std::string err;
    auto init = geometry::initial_state(info, &err);
    if (!init) return end(ExecutionResult::End::Unsupported, err);
    std::set<std::string> given;
    for (const ResolvedProcess* rp : procs) {
      if (!rp->initial) continue;
      for (const auto& a : rp->initial->values) given.insert(rp->decl->name.text + "." + a.var.text);
    }
    std::vector<std::string> free_init;
    for (const auto& k : state_keys)
      if (!given.count(k)) free_init.push_back(k);
    for (const auto& k : input_keys)
      if (!given.count(k) && !connections.count(k)) free_init.push_back(k);
    const std::vector<Goal> invariants = invariant_goals();
    auto state = find_state(invariants, *init, free_init, nullptr, {}, opt->search_restarts);
    if (!state) return end(ExecutionResult::End::Stuck, "no initial state satisfies the invariants");
    StateValues s = *state;
    out.trace.push_back("initial: " + format_state(s));

    std::vector<Proc> ps;
    for (const ResolvedProcess* rp : procs) {
      Proc p;
      p.name = rp->decl->name.text;
      p.rp = rp;
      if (rp->program) push_reversed(p.stack, rp->program->body);
      normalize(p);
      ps.push_back(std::move(p));
    }
    auto index_of = [&](const std::string& n) -> Proc* {
      for (Proc& p : ps)
        if (p.name == n) return &p;
      return nullptr;
    };

    std::vector<std::string> free_inputs;
    for (const auto& k : input_keys)
      if (!connections.count(k)) free_inputs.push_back(k);

    for (int round = 1;; ++round) {
      // Zero-time steps, one at a time, chosen at random among the enabled ones (maximal progress).
      for (int steps = 0;; ++steps) {
        if (steps > opt->max_zero_time_steps) return end(ExecutionResult::End::Zeno, "zero-time steps without end");
        struct Step { Proc* p; Proc* q; const frontend::ReceiveCase* c; };
        std::vector<Step> enabled;
        for (Proc& p : ps) {
          if (p.terminated) continue;
          const Stmt* top = p.stack.back();
          if (is_local(*top)) enabled.push_back({&p, nullptr, nullptr});
          if (top->kind == StmtKind::Send) {
            Proc* q = index_of(top->name);
            if (q && q != &p)
              if (const auto* c = accepting(*q, p.name, top->message)) enabled.push_back({&p, q, c});
          }
        }
        if (enabled.empty()) break;
        const Step st = enabled[std::uniform_int_distribution<std::size_t>(0, enabled.size() - 1)(*rng)];
        if (!st.q) {
          out.trace.push_back(local_step(*st.p, s));
          continue;
        }
        const Stmt* send = st.p->stack.back();
        std::vector<PVal> payload;
        for (const auto& a : send->args) payload.push_back(shift(peval(*a, *st.p, s), st.p->name, st.q->name, s));
        std::string text = st.p->name + " -> " + st.q->name + ": " + send->message + "(";
        for (std::size_t i = 0; i < payload.size(); ++i) text += (i ? ", " : "") + pval_text(payload[i]);
        out.trace.push_back(text + ")");
        st.p->stack.pop_back();
        normalize(*st.p);
        st.q->stack.pop_back();
        for (std::size_t i = 0; i < st.c->params.size(); ++i)
          st.q->locals[st.c->params[i]] = i < payload.size() ? payload[i] : PVal{};
        st.q->stack.push_back(st.c->body.get());
        normalize(*st.q);
      }

      // A round: every process that has not terminated is at a motion point.
      std::vector<Moving> moving;
      for (Proc& p : ps) {
        if (p.terminated) continue;
        const Stmt* top = p.stack.back();
        if (top->kind != StmtKind::Motion && top->kind != StmtKind::Receive)
          return end(ExecutionResult::End::Deadlock, p.name + " blocked at line " + std::to_string(top->range.begin.line));
        const auto it = p.rp->type->motions.find(top->name);
        if (it == p.rp->type->motions.end()) return end(ExecutionResult::End::Unsupported, "no motion " + top->name);
        const MotionDecl* m = it->second;
        if (m->duration_max) return end(ExecutionResult::End::Unsupported, "a duration interval");
        Moving mv{&p, top, m, {}};
        if (p.running == top) {
          // In progress since an earlier step: same arguments, start(v) at its own start.
          mv.bindings = p.bindings;
          mv.starts = false;
          mv.left = p.left;
          moving.push_back(std::move(mv));
          continue;
        }
        if (top->args.size() != m->params.size()) return end(ExecutionResult::End::Unsupported, "arity of " + top->name);
        for (std::size_t i = 0; i < m->params.size(); ++i) {
          std::string why;
          auto v = motion_argument(m->params[i], *top->args[i], p, s, &why);
          if (!v) return end(ExecutionResult::End::Unsupported, p.name + ": " + why);
          mv.bindings[m->params[i].name.text] = std::move(*v);
        }
        if (top->kind == StmtKind::Motion && m->duration_min) {
          ModelEvaluator ev(info, s);
          frontend::Diagnostic err;
          const auto d = ev.evaluate(*m->duration_min, p.name, &err, mv.bindings);
          const double* n = d ? std::get_if<double>(&*d) : nullptr;
          const auto t = n ? time_of(*n) : std::nullopt;
          if (!t) return end(ExecutionResult::End::Unsupported, p.name + ": the duration of " + m->name.text + " is no positive number");
          mv.left = *t;
        }
        moving.push_back(std::move(mv));
      }
      if (moving.empty()) return end(ExecutionResult::End::Terminated);
      // The step lasts until the earliest end of a plain motion (one unit with only waiting motions);
      // a waiting motion runs for the step, starting and ending with it (SEMANTICS §3 "Durations").
      std::optional<Time> length;
      bool timed = false;
      for (const Moving& m : moving) {
        if (m.stmt->kind != StmtKind::Motion) continue;
        if (!length || m.left < *length) length = m.left;
      }
      if (!length) length = Time(1);
      for (Moving& m : moving) {
        if (m.stmt->kind == StmtKind::Motion) m.ends = m.left == *length;
        timed = timed || !m.starts || !m.ends || *length != Time(1);
      }
      if (timed) {
        for (const Moving& m : moving) {
          if (m.stmt->kind == StmtKind::Receive && (!m.motion->modifies || !m.motion->modifies->empty()))
            return end(ExecutionResult::End::Unsupported, "a waiting motion that moves, in a step of another length than 1");
        }
      }
      // What start(v) reads: each motion's own start (the step's start for those that start now).
      StateValues motion_start = s;
      for (const Moving& m : moving)
        if (!m.starts)
          for (const auto& [k, v] : m.proc->motion_start)
            if (k.rfind(m.proc->name + ".", 0) == 0) motion_start[k] = v;

      // At the round's start: the annotation of every motion point, every pre, the geometry.
      std::string combo = "round " + std::to_string(round) + ":";
      for (const Moving& m : moving) {
        combo += " " + m.proc->name + "@" + (m.stmt->label ? *m.stmt->label : "line " + std::to_string(m.stmt->range.begin.line)) +
                 " " + m.motion->name.text + (m.starts ? "" : " (continues)") + (m.ends ? "" : " (goes on)");
      }
      if (timed) combo += " for " + std::to_string(length->numerator()) + "/" + std::to_string(length->denominator());
      out.trace.push_back(combo);
      for (const Moving& m : moving) {
        if (!m.starts || !m.stmt->label || !m.proc->rp->annotations) continue;
        for (const auto& a : m.proc->rp->annotations->annotations) {
          for (const auto& l : a.labels) {
            if (l.text != *m.stmt->label) continue;
            if (check_formula(*a.formula, m.proc->name, {}, s, "annotation",
                              "annotation " + l.text + " of " + m.proc->name, round))
              return end(ExecutionResult::End::Violation);
          }
        }
      }
      if (round > opt->max_rounds) return end(ExecutionResult::End::RoundLimit);
      for (const Moving& m : moving) {
        if (!m.starts || !m.motion->pre) continue;
        if (check_formula(*m.motion->pre, m.proc->name, m.bindings, s, "pre",
                          "pre of " + m.motion->name.text + " (" + m.proc->name + ")", round))
          return end(ExecutionResult::End::Violation);
      }
      if (check_geometry(s, &motion_start, moving, frontend::FootprintRole::Pre, round, "start"))
        return end(ExecutionResult::End::Violation);

      // The end state: each moving process's modified variables and every unconnected input are free;
      // the posts (start(v) = the value at the motion's start) and every invariant hold; a motion that
      // goes on after the step is under its inv there.
      const StateValues start = s;
      std::vector<std::string> free = free_inputs;
      for (const Moving& m : moving) {
        const std::string& P = m.proc->name;
        if (m.motion->modifies) {
          for (const auto& n : *m.motion->modifies) free.push_back(P + "." + n.text);
        } else {
          for (const auto* st : m.proc->rp->type->states) free.push_back(P + "." + st->name.text);
        }
      }
      std::vector<Goal> post_goals = invariants;
      std::vector<Goal> inv_goals = invariants;
      for (const Moving& m : moving) {
        for (auto [e, goals, what] : {std::tuple{m.ends ? m.motion->post.get() : m.motion->inv.get(), &post_goals,
                                                 m.ends ? "post" : "inv"},
                                      std::tuple{m.motion->inv.get(), &inv_goals, "inv"}}) {
          if (!e) continue;
          Goal g;
          g.e = e;
          g.process = m.proc->name;
          g.bindings = m.bindings;
          g.label = std::string(what) + " of " + m.motion->name.text;
          goals->push_back(std::move(g));
        }
      }
      auto end_state = find_state(post_goals, start, free, &motion_start, {}, opt->search_restarts);
      if (!end_state) return end(ExecutionResult::End::Stuck, "no state satisfies the posts of " + combo);

      // Intermediate states: under every inv, seeded between the start and the end.
      std::uniform_real_distribution<double> u01(0, 1);
      std::normal_distribution<double> n01(0, 1);
      for (int k = 0; k < opt->inv_samples; ++k) {
        // Seeds between the start and the end: half of them with one common time fraction (the
        // processes move in step), half with one per process (the VCs cover any combination of the
        // motions' inv states, and so may the oracle).
        std::vector<StateValues> seeds;
        const bool common = u01(*rng) < 0.5;
        for (int j = 0; j < 4; ++j) {
          StateValues seed = start;
          std::map<std::string, double> t;
          const double tc = u01(*rng);
          for (const auto& f : free) {
            const std::string proc = f.substr(0, f.find('.'));
            if (!t.count(proc)) t[proc] = common ? tc : u01(*rng);
            seed[f] = start.at(f) + t[proc] * (end_state->at(f) - start.at(f)) + (j ? 0.01 * j * n01(*rng) : 0.0);
          }
          seeds.push_back(std::move(seed));
        }
        auto mid = find_state(inv_goals, start, free, &motion_start, seeds, 8);
        if (!mid) {
          ++out.inv_samples_missed;
          std::string failed;
          goals_hold(inv_goals, seeds[0], &motion_start, 1e-12, &failed);
          out.trace.push_back("  inv sample " + std::to_string(k + 1) + " not found (seed fails " + failed + ")");
          continue;
        }
        out.trace.push_back("  inv sample " + std::to_string(k + 1) + ": " + format_state(*mid));
        if (check_geometry(*mid, &motion_start, moving, frontend::FootprintRole::Inv, round, "inv sample " + std::to_string(k + 1)))
          return end(ExecutionResult::End::Violation);
      }
      s = *end_state;
      out.trace.push_back("  end: " + format_state(s));
      if (check_geometry(s, &motion_start, moving, frontend::FootprintRole::Post, round, "end"))
        return end(ExecutionResult::End::Violation);
      out.rounds = round;
      // A motion statement that ends completes; one that goes on keeps its start; a receive stays.
      for (Moving& m : moving) {
        if (m.stmt->kind != StmtKind::Motion) continue;
        if (m.ends) {
          m.proc->running = nullptr;
          m.proc->stack.pop_back();
          normalize(*m.proc);
        } else {
          if (m.starts) m.proc->motion_start = start;
          m.proc->running = m.stmt;
          m.proc->left = m.left - *length;
          m.proc->bindings = m.bindings;
        }
      }
    }
  }
};

Oracle::Oracle(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Oracle::~Oracle() = default;

std::unique_ptr<Oracle> Oracle::load(const std::string& path, std::string* error) {
  auto impl = std::make_unique<Impl>();
  frontend::Diagnostics diags;
  auto model = frontend::load_model(path, diags);
  if (!model) {
    std::ostringstream out;
    diags.print(out);
    if (error) *error = "load: " + out.str();
    return nullptr;
  }
  impl->model = std::make_unique<frontend::Model>(std::move(*model));
  auto info = frontend::check_model(*impl->model, diags);
  if (!info) {
    std::ostringstream out;
    diags.print(out);
    if (error) *error = "check: " + out.str();
    return nullptr;
  }
  impl->info = std::move(*info);
  std::string err;
  if (!impl->setup(&err)) {
    if (error) *error = err;
    return nullptr;
  }
  return std::unique_ptr<Oracle>(new Oracle(std::move(impl)));
}

ExecutionResult Oracle::execute(std::mt19937_64& rng, const OracleOptions& options) {
  ExecutionResult r;
  impl_->run(options, rng, r);
  return r;
}

bool Oracle::witness_plausible(const StateValues& witness, std::string* why) const {
  // Variables the witness does not name are free: only what it names is checked, with the invariants
  // whose variables it names completely... the evaluator reads absent variables as 0, so the invariant
  // check is restricted to processes whose every variable appears.
  StateValues s;
  for (const auto& k : impl_->state_keys) s[k] = 0;
  for (const auto& k : impl_->input_keys) s[k] = 0;
  std::set<std::string> named;
  for (const auto& [k, v] : witness) {
    if (k.find('@') != std::string::npos) continue;
    s[k] = v;
    named.insert(k);
  }
  for (const auto& [to, from] : impl_->connections) {
    if (named.count(to) && named.count(from) && std::fabs(s[to] - s[from]) > 1e-9) {
      if (why) *why = "connected input " + to + " differs from " + from;
      return false;
    }
  }
  for (const auto& [key, r] : impl_->ranges) {
    if (named.count(key) && !(r.first - 1e-9 <= s[key] && s[key] <= r.second + 1e-9)) {
      if (why) *why = key + " outside its range";
      return false;
    }
  }
  return true;
}

}  // namespace pgcd::oracle
