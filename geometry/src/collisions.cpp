#include "pgcd/geometry/collisions.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "pgcd/solver/smt2.h"
#include "analysis.h"
#include "verdict_audit.h"
#include "pgcd/geometry/witness_recheck.h"

namespace pgcd::geometry {

CollisionReport check_collisions(const frontend::ModelInfo& info, const checker::CheckResult& communication,
                                 const DischargeOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CollisionReport report;
  report.options = options;
  report.set = generate_vcs(info, communication, options.eps);
  Analysis analysis(*report.set.ctx);  // one set of memos for the three phases
  report.groups = separate_groups(report.set, options, analysis);
  // The time limit bounds both phases together: the discharge gets what the broad phase left.
  DischargeOptions rest = options;
  if (options.time_limit_seconds > 0)
    rest.time_limit_seconds = std::max(1e-3, options.time_limit_seconds -
                                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  report.results = discharge(report.set, rest, analysis);
  recheck_witnesses(info, report.set, report.results, options.eps);
  CollisionSummary& s = report.summary;
  // The VCs that could not be built are not warnings: their reasons are report.set.errors, diagnostics
  // at their place in the model, which the reports print as the model checks' errors.
  s.warnings = audit_verdicts(report.set, report.results, report.groups, options, analysis).warnings;
  for (const GroupResult& g : report.groups) {
    s.pairs_apart += g.apart;
    if (g.vacuous) s.pairs_apart_vacuous += g.apart;
  }
  s.vcs = report.results.size();
  for (const VcResult& r : report.results) {
    switch (r.verdict) {
      case VcVerdict::Proved:
        ++s.proved;
        if (r.vacuous) ++s.vacuous;
        break;
      case VcVerdict::Refuted: ++s.refuted; break;
      case VcVerdict::Unknown: ++s.unknown; break;
    }
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

bool write_smt2(CollisionReport& report, const std::string& dir, std::string* error) {
  const double eps = report.options.eps;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (error) *error = "cannot create '" + dir + "': " + ec.message();
    return false;
  }
  solver::Context& ctx = *report.set.ctx;
  for (const Vc& vc : report.set.vcs) {
    if (!vc.error.empty()) continue;  // not generated: no query to write
    solver::FormulaId q = -1;
    std::string expect;
    switch (vc_shape(vc.kind)) {
      case VcShape::Implication:
        q = ctx.vc(vc.hypothesis, vc.goal, eps);
        expect = "unsat means proved";
        break;
      case VcShape::Satisfiable:
        q = ctx.loosen(vc.hypothesis, eps);
        expect = "sat means proved (every atom loosened by eps: satisfiable within eps)";
        break;
      case VcShape::Disjoint:
        if (vc.in_a >= 0 && vc.in_b >= 0) q = ctx.conj({vc.hypothesis, vc.in_a, vc.in_b});
        expect = vc.touching ? "unsat means proved (touching is allowed for this pair: sat may be a shared boundary)"
                             : "unsat means proved (a point in both footprints)";
        break;
      case VcShape::Contained:
        if (vc.in_a >= 0 && vc.in_b >= 0) q = ctx.conj({vc.hypothesis, vc.in_a, ctx.negate(vc.in_b)});
        expect = "unsat means proved (a point in the first footprint outside the second)";
        break;
    }
    if (q < 0) continue;
    std::string name = vc.id;
    for (char& c : name) {
      if (c == '/' || c == ':' || c == ' ') c = '_';
    }
    std::ofstream out(std::filesystem::path(dir) / (name + ".smt2"));
    if (!out) {
      if (error) *error = "cannot write to '" + dir + "'";
      return false;
    }
    out << "; " << vc.id << ": " << vc.title << "\n; " << expect << "\n" << solver::to_smt2(ctx, q, ctx.domain());
  }
  return true;
}

}  // namespace pgcd::geometry
