// The post-state nearest to the start (see nearest_post.h). The only translation unit of the runtime that
// sees Ceres.
#include "nearest_post.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

namespace pgcd::runtime {
namespace {

using geometry::ModelEvaluator;
using geometry::StateValues;
using geometry::Value;

constexpr double kPull = 1e-3;                              // weight of the pull to the start, per variable
constexpr double kPenalties[] = {1.0, 1e2, 1e4, 1e6};       // the growing weights of the post's violations
constexpr int kRandomStarts = 4;
constexpr std::uint32_t kSeed = 20240501u;                  // fixed: the results are deterministic
constexpr double kSnapToStart = 1e-6;                       // relative: a variable this close goes back
constexpr int kFinestGrid = 15;                             // the decimal grids of the polish: 1e-15 ...
constexpr int kCoarsestGrid = 6;                            // ... to 1e-6

// The search over the modified variables of one motion run.
struct Search {
  const frontend::ModelInfo& info;
  const std::string& process;
  const frontend::Expr& post;
  const StateValues& start;
  const std::map<std::string, Value>& bindings;
  double eps = 0.0;
  std::vector<std::string> keys;  // "P.v" of each modified state variable
  std::vector<double> lo, hi;     // its range (infinite where none is declared)
  std::vector<double> x0;         // its value at the start
  std::size_t terms = 0;          // the number of the post's conjuncts

  StateValues state_at(const double* x) const {
    StateValues s = start;
    for (std::size_t i = 0; i < keys.size(); ++i) s[keys[i]] = x[i];
    return s;
  }

  // The conjuncts' violations, equalities aimed at exactly (tolerance 0; the confirmation uses eps).
  std::optional<std::vector<double>> violations(const double* x) const {
    ModelEvaluator evaluator(info, state_at(x));
    evaluator.set_start_state(start);
    return evaluator.violations(post, process, nullptr, bindings);
  }

  double total_violation(const std::vector<double>& x) const {
    const auto v = violations(x.data());
    if (!v) return std::numeric_limits<double>::infinity();
    double sum = 0.0;
    for (const double t : *v) sum += t;
    return sum;
  }

  // The confirmation: inside the ranges, and the post true as evaluate() judges it, at tolerance eps.
  bool holds(const std::vector<double>& x) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(lo[i] <= x[i] && x[i] <= hi[i])) return false;
    }
    ModelEvaluator evaluator(info, state_at(x.data()));
    evaluator.set_equality_tolerance(eps);
    evaluator.set_start_state(start);
    const std::optional<Value> v = evaluator.evaluate(post, process, nullptr, bindings);
    const bool* b = v ? std::get_if<bool>(&*v) : nullptr;
    return b && *b;
  }
};

// The residuals: the conjuncts' violations, weighted, then the pull of each variable to its start value.
class Residuals {
 public:
  Residuals(const Search& search, double weight) : search_(search), weight_(weight) {}

  bool operator()(double const* const* parameters, double* residuals) const {
    const double* x = parameters[0];
    const std::optional<std::vector<double>> v = search_.violations(x);
    if (!v || v->size() != search_.terms) return false;
    for (std::size_t k = 0; k < v->size(); ++k) {
      residuals[k] = weight_ * (*v)[k];
      if (!std::isfinite(residuals[k])) return false;
    }
    for (std::size_t i = 0; i < search_.keys.size(); ++i) residuals[search_.terms + i] = kPull * (x[i] - search_.x0[i]);
    return true;
  }

 private:
  const Search& search_;
  double weight_;
};

// The penalty sequence from `x` (moved in place, within the bounds).
void minimise(const Search& search, std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  for (const double weight : kPenalties) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<Residuals, ceres::CENTRAL>(new Residuals(search, weight));
    cost->AddParameterBlock(n);
    cost->SetNumResiduals(static_cast<int>(search.terms) + n);
    ceres::Problem problem;  // owns the cost function
    problem.AddResidualBlock(cost, nullptr, x.data());
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(search.lo[i])) problem.SetParameterLowerBound(x.data(), i, search.lo[i]);
      if (std::isfinite(search.hi[i])) problem.SetParameterUpperBound(x.data(), i, search.hi[i]);
    }
    ceres::Solver::Options options;
    options.max_num_iterations = 100;
    options.linear_solver_type = ceres::DENSE_QR;
    // Levenberg's isotropic damping, unscaled: with fewer residuals than variables (one conjunct, several
    // variables) the steps are then the least-norm ones, towards the nearest solution; Marquardt's scaling
    // by diag(J'J) would bend them away from it.
    options.jacobi_scaling = false;
    options.min_lm_diagonal = 1.0;
    options.max_lm_diagonal = 1.0;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.num_threads = 1;
    options.function_tolerance = 1e-16;
    options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-16;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], search.lo[i], search.hi[i]);
    if (summary.termination_type == ceres::FAILURE) return;  // e.g. the post cannot be evaluated here
    const auto v = search.violations(x.data());
    if (v && std::all_of(v->begin(), v->end(), [](double t) { return t == 0.0; })) return;
  }
}

double round_to(double v, int digits) {
  const double scale = std::pow(10.0, digits);
  const double r = std::round(v * scale) / scale;
  return std::isfinite(r) ? r : v;
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

// The polish and the confirmation (see nearest_post.h): among the candidates near `x` that hold, the one
// whose violation at tolerance 0 is least (an equality met exactly rather than within eps), then the one
// nearest to the start; when that one meets the post exactly, it is moved on the segment towards the start
// as far as the post still holds exactly (bisection: a hinge `x >= 1` overshot by the search ends at 1).
std::optional<std::vector<double>> polish(const Search& search, const std::vector<double>& x) {
  std::vector<double> snapped = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::fabs(x[i] - search.x0[i]) <= kSnapToStart * std::max(1.0, std::fabs(search.x0[i]))) {
      snapped[i] = search.x0[i];
    }
  }
  std::vector<std::vector<double>> candidates;
  for (const std::vector<double>& base : {snapped, x}) {
    candidates.push_back(base);
    for (int digits = kFinestGrid; digits >= kCoarsestGrid; --digits) {
      std::vector<double> rounded = base;
      for (std::size_t i = 0; i < rounded.size(); ++i) {
        if (base[i] != search.x0[i]) rounded[i] = round_to(base[i], digits);  // one back at its start stays
      }
      candidates.push_back(rounded);
    }
  }
  std::optional<std::vector<double>> best;
  double best_violation = 0.0, best_distance = 0.0;
  for (const std::vector<double>& c : candidates) {
    if (!search.holds(c)) continue;
    const double v = search.total_violation(c);
    const double d = distance(c, search.x0);
    if (!best || v < best_violation || (v == best_violation && d < best_distance)) {
      best = c;
      best_violation = v;
      best_distance = d;
    }
  }
  if (!best || best_violation != 0.0) return best;
  auto at = [&](double t) {
    std::vector<double> p = *best;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i] != search.x0[i]) p[i] = search.x0[i] + t * ((*best)[i] - search.x0[i]);
    }
    return p;
  };
  double lo = 0.0, hi = 1.0;  // the post fails at the start (t = 0) and holds exactly at t = 1
  for (int k = 0; k < 64 && lo < hi; ++k) {
    const double mid = lo + (hi - lo) / 2;
    if (mid <= lo || mid >= hi) break;
    const std::vector<double> p = at(mid);
    if (search.holds(p) && search.total_violation(p) == 0.0) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi < 1.0 ? at(hi) : best;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out;
}

}  // namespace

PostSearch nearest_post(const frontend::ModelInfo& info, const std::string& process, const frontend::MotionDecl& motion,
                        const geometry::StateValues& start, const std::map<std::string, geometry::Value>& bindings,
                        double eps) {
  const std::string who = "motion '" + motion.name.text + "' of process '" + process + "'";
  PostSearch result;
  if (!motion.post) {
    result.end = start;
    return result;
  }
  const frontend::ResolvedProcess* p = info.process(process);
  if (!p) {
    result.error = who + ": the model has no process '" + process + "'";
    return result;
  }
  ModelEvaluator at_start(info, start);
  at_start.set_equality_tolerance(eps);
  at_start.set_start_state(start);
  frontend::Diagnostic error;
  const std::optional<Value> now = at_start.evaluate(*motion.post, process, &error, bindings);
  if (!now) {
    result.error = who + ": cannot evaluate its post: " + frontend::located_message(error);
    return result;
  }
  const bool* holds_now = std::get_if<bool>(&*now);
  if (!holds_now) {
    result.error = who + ": its post is not a formula";
    return result;
  }
  if (*holds_now) {
    result.end = start;
    return result;
  }

  Search search{info, process, *motion.post, start, bindings, eps, {}, {}, {}, {}, 0};
  std::vector<std::string> names;
  for (const std::string& name : frontend::modified_states(*p->type, motion)) {
    const frontend::StateDecl* decl = p->type->state(name);
    if (!decl) continue;  // the model check allows only state variables in `modifies`
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (const auto& [bound, value] : {std::pair{decl->lower.get(), &lo}, std::pair{decl->upper.get(), &hi}}) {
      if (!bound) continue;
      const std::optional<Value> v = at_start.evaluate(*bound, process, &error);
      const double* d = v ? std::get_if<double>(&*v) : nullptr;
      if (!d) {
        result.error = who + ": cannot evaluate the range of '" + name + "': " + frontend::located_message(error);
        return result;
      }
      *value = *d;
    }
    const std::string key = process + "." + name;
    const auto it = start.find(key);
    names.push_back(name);
    search.keys.push_back(key);
    search.lo.push_back(lo);
    search.hi.push_back(hi);
    search.x0.push_back(it == start.end() ? 0.0 : it->second);
  }
  if (search.keys.empty()) {
    result.error = who + ": its post does not hold at the start, and the motion modifies no state variable";
    return result;
  }
  const auto terms = at_start.violations(*motion.post, process, &error, bindings);
  if (!terms) {
    result.error = who + ": cannot evaluate its post: " + frontend::located_message(error);
    return result;
  }
  search.terms = terms->size();

  // The starts: the start state, the ranges' midpoints, fixed pseudo-random points (within the ranges,
  // or within max(1, |start|) of the start where a variable has none).
  const std::size_t n = search.keys.size();
  std::vector<std::vector<double>> starts;
  std::vector<double> first(n), middle(n);
  for (std::size_t i = 0; i < n; ++i) {
    first[i] = std::clamp(search.x0[i], search.lo[i], search.hi[i]);
    middle[i] = std::isfinite(search.lo[i]) && std::isfinite(search.hi[i]) ? (search.lo[i] + search.hi[i]) / 2 : first[i];
  }
  starts.push_back(first);
  if (middle != first) starts.push_back(middle);
  std::mt19937 generator(kSeed);  // std::mt19937's sequence is fixed by the standard
  for (int k = 0; k < kRandomStarts; ++k) {
    std::vector<double> point(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = static_cast<double>(generator()) / 4294967296.0;  // [0, 1)
      const bool bounded = std::isfinite(search.lo[i]) && std::isfinite(search.hi[i]);
      const double spread = std::max(1.0, std::fabs(first[i]));
      point[i] = bounded ? search.lo[i] + u * (search.hi[i] - search.lo[i])
                         : std::clamp(first[i] + (2 * u - 1) * spread, search.lo[i], search.hi[i]);
    }
    starts.push_back(point);
  }

  double least = std::numeric_limits<double>::infinity();
  for (std::vector<double> x : starts) {
    minimise(search, x);
    if (const std::optional<std::vector<double>> found = polish(search, x)) {
      result.end = search.state_at(found->data());
      return result;
    }
    least = std::min(least, search.total_violation(x));
  }
  std::ostringstream message;
  message << who << ": found no state that satisfies its post changing " << quoted_list(names) << " (from "
          << starts.size() << " starts; the least violation found is " << least << ")";
  if (least < 1e-6) {
    message << "; it holds only approximately there: a comparison that pins a value exactly (`dist(p, q) <= 0`) "
               "may have no solution in floating point, where `== 0` (within eps) has";
  }
  result.error = message.str();
  return result;
}

}  // namespace pgcd::runtime
