#include "pgcd/frontend/motion_duration.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "model_constants.h"
#include "pgcd/frontend/ast.h"

namespace pgcd::frontend {

namespace {

void names_read(const Expr& e, std::vector<std::string>& out) {
  if (e.kind == ExprKind::Ident) out.push_back(e.text);
  for (const auto& a : e.args) names_read(*a, out);
}

}  // namespace

MotionDuration motion_duration(const ModelInfo& info, const ResolvedProcess& process, const MotionDecl& motion) {
  MotionDuration d;
  if (!motion.duration_min) {
    d.constant = 1.0;
    return d;
  }
  std::vector<std::string> reads;
  names_read(*motion.duration_min, reads);
  for (std::size_t i = 0; i < motion.params.size(); ++i) {
    if (std::find(reads.begin(), reads.end(), motion.params[i].name.text) != reads.end()) d.params_read.push_back(i);
  }
  if (d.params_read.empty()) {
    d.constant = evaluate_duration(info, process, motion, {});
    if (!d.constant) d.constant = std::nan("");  // the model checks reject it before any command runs
  }
  return d;
}

std::optional<double> evaluate_duration(const ModelInfo& info, const ResolvedProcess& process,
                                        const MotionDecl& motion, const std::vector<std::optional<double>>& args) {
  if (!motion.duration_min) return 1.0;
  ConstantEvaluator ev(&info, process.type, &process.param_values);
  for (std::size_t i = 0; i < motion.params.size(); ++i) {
    ConstValue v;
    if (i < args.size() && args[i]) {
      v.kind = ConstValue::Kind::Number;
      v.number = *args[i];
    } else {
      v.reads = "the motion parameter '" + motion.params[i].name.text + "'";
    }
    ev.bind(motion.params[i].name.text, v);
  }
  const ConstValue v = ev.eval(*motion.duration_min);
  if (!v.is_number() || !std::isfinite(v.number) || v.number <= 0) return std::nullopt;
  return v.number;
}

}  // namespace pgcd::frontend
