// Bounded least squares over the atoms' violations with Ceres (see ceres_search.h). The only translation
// unit that includes Ceres: its headers (Eigen, glog) stay out of the public interface.
#include "ceres_search.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "sub_dag.h"

namespace pgcd::solver::detail {
namespace {

// Value part of a scalar: the double itself, or a Jet's real part (branching looks at values only).
inline double value(double x) { return x; }
template <class S, int N>
double value(const ceres::Jet<S, N>& j) {
  return j.a;
}

template <class T>
T ipow(const T& a, int n) {
  if (n < 0) return T(1.0) / ipow(a, -n);
  T r(1.0);
  T base = a;
  while (n > 0) {  // square-and-multiply keeps the operation count (and error) low
    if ((n & 1) != 0) r = r * base;
    n >>= 1;
    if (n > 0) base = base * base;
  }
  return r;
}

// One operator on real (or dual) operands: the templated counterpart of apply() over TermNode. `la` and
// `lb` are the operands' places in `v` (a SubDag's local indices).
template <class T>
T eval_node(const TermNode& n, std::int32_t la, std::int32_t lb, const std::vector<T>& v, const std::vector<T>& x) {
  using std::abs;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  using std::tan;
  const auto a = [&]() -> const T& { return v[static_cast<std::size_t>(la)]; };
  const auto b = [&]() -> const T& { return v[static_cast<std::size_t>(lb)]; };
  switch (n.op) {
    case Op::Const: return T(n.value);
    case Op::Var: return x[static_cast<std::size_t>(n.n)];
    case Op::Neg: return -a();
    case Op::Add: return a() + b();
    case Op::Sub: return a() - b();
    case Op::Mul: return a() * b();
    case Op::Div: return a() / b();
    case Op::Pow: return ipow(a(), n.n);
    case Op::Sqrt: return value(a()) > 1e-300 ? sqrt(a()) : T(0.0);  // steer away, no infinite slope
    case Op::Sin: return sin(a());
    case Op::Cos: return cos(a());
    case Op::Tan: return tan(a());
    case Op::Atan2:
      return (value(a()) == 0 && value(b()) == 0) ? T(0.0) : atan2(a(), b());
    case Op::Abs: return value(a()) < 0 ? -a() : a();
    case Op::Min: return value(a()) <= value(b()) ? a() : b();
    case Op::Max: return value(a()) >= value(b()) ? a() : b();
  }
  return T(0.0);
}

// The residual functor: variables not fixed by the box are the parameters; one residual per conjunct of
// the top-level conjunction.
class Violations {
 public:
  Violations(const Context& ctx, FormulaId f, const Box& box, std::vector<std::size_t> free,
             double margin)
      : ctx_(ctx), free_(std::move(free)), margin_(margin) {
    for (const Interval& d : box) fixed_.push_back(d.mid());
    flatten(f);
    dag_ = sub_dag_of_formula(ctx, f);  // the cone of every atom, in ascending (topological) order
  }

  [[nodiscard]] std::size_t residuals() const { return items_.size(); }

  template <class T>
  bool operator()(T const* const* p, T* r) const {
    std::vector<T> x;
    x.reserve(fixed_.size());
    for (double c : fixed_) x.emplace_back(c);
    for (std::size_t j = 0; j < free_.size(); ++j) x[free_[j]] = p[0][j];
    std::vector<T> v(dag_.terms.size(), T(0.0));
    for (std::size_t i = 0; i < dag_.terms.size(); ++i) v[i] = eval_node(ctx_.term(dag_.terms[i]), dag_.a[i], dag_.b[i], v, x);
    for (std::size_t i = 0; i < items_.size(); ++i) {
      r[i] = violation(items_[i], v);
      if (!std::isfinite(value(r[i]))) return false;  // Ceres rejects the step
    }
    return true;
  }

 private:
  void flatten(FormulaId f) {
    const FormulaNode& n = ctx_.formula(f);
    if (n.kind == FKind::And) {
      for (FormulaId c : n.children) flatten(c);
    } else if (n.kind != FKind::True) {
      items_.push_back(f);
    }
  }

  template <class T>
  T violation(FormulaId f, const std::vector<T>& v) const {
    const FormulaNode& n = ctx_.formula(f);
    switch (n.kind) {
      case FKind::True: return T(0.0);
      case FKind::False: return T(1.0);
      case FKind::Atom: {
        const std::int32_t l = dag_.local(n.term);
        if (l < 0) return T(0.0);
        const T& t = v[static_cast<std::size_t>(l)];
        switch (n.rel) {
          case Rel::Lt:
          case Rel::Le: {
            const T s = t + T(margin_);
            return value(s) > 0 ? s : T(0.0);
          }
          case Rel::Eq: return t;
          case Rel::Ne: {
            const T at = value(t) < 0 ? -t : t;
            return value(at) < margin_ ? T(margin_) - at : T(0.0);
          }
        }
        return T(0.0);
      }
      case FKind::And: {
        T sum(0.0);
        for (FormulaId c : n.children) {
          const T e = violation(c, v);
          sum = sum + (value(e) < 0 ? -e : e);
        }
        return sum;
      }
      case FKind::Or: {
        T best(0.0);
        double best_v = std::numeric_limits<double>::infinity();
        for (FormulaId c : n.children) {
          T e = violation(c, v);
          if (value(e) < 0) e = -e;
          if (value(e) < best_v) {
            best_v = value(e);
            best = e;
          }
        }
        return best;
      }
    }
    return T(0.0);
  }

  const Context& ctx_;
  std::vector<std::size_t> free_;
  double margin_;
  std::vector<double> fixed_;
  std::vector<FormulaId> items_;
  SubDag dag_;  // the terms the atoms read, with local indices
};

}  // namespace

std::optional<LocalSearchResult> local_search(const Context& ctx, FormulaId f, const Box& box,
                                              const LocalSearchOptions& options) {
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (box[i].is_empty()) return std::nullopt;
    if (box[i].lo < box[i].hi) free.push_back(i);
  }
  if (free.empty()) return std::nullopt;  // a point box: the caller's midpoint check covers it
  auto functor = std::make_unique<Violations>(ctx, f, box, free, options.margin);
  const std::size_t m = functor->residuals();
  if (m == 0) return std::nullopt;

  std::vector<double> p;
  for (std::size_t i : free) p.push_back(box[i].mid());  // the box centre
  auto* cost = new ceres::DynamicAutoDiffCostFunction<Violations, 4>(functor.release());
  cost->AddParameterBlock(static_cast<int>(free.size()));
  cost->SetNumResiduals(static_cast<int>(m));
  ceres::Problem problem;  // owns the cost function
  problem.AddResidualBlock(cost, nullptr, p.data());
  for (std::size_t j = 0; j < free.size(); ++j) {
    const Interval& d = box[free[j]];
    if (std::isfinite(d.lo)) problem.SetParameterLowerBound(p.data(), static_cast<int>(j), d.lo);
    if (std::isfinite(d.hi)) problem.SetParameterUpperBound(p.data(), static_cast<int>(j), d.hi);
  }

  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  so.function_tolerance = 1e-16;  // equalities must get well below eps
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  LocalSearchResult r;
  for (const Interval& d : box) r.point.push_back(d.mid());
  for (std::size_t j = 0; j < free.size(); ++j) {
    r.point[free[j]] = std::clamp(p[j], box[free[j]].lo, box[free[j]].hi);
  }
  r.cost = summary.final_cost;
  return r;
}

}  // namespace pgcd::solver::detail
