#include "collisions_report.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/printer.h"
#include "pgcd/geometry/show.h"

namespace pgcd::cli {

using geometry::VcResult;
using geometry::VcVerdict;

namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3fs", s);
  return buf;
}

std::string num(double v) { return frontend::format_number(v); }

std::string witness_text(const geometry::VcWitness& w) {
  std::string out;
  for (const auto& [name, value] : w.state) {
    if (!out.empty()) out += ", ";
    out += name + " = " + num(value);
  }
  if (out.empty()) out = "(no state variable involved)";
  if (w.point) out += "; point (" + num((*w.point)[0]) + ", " + num((*w.point)[1]) + ", " + num((*w.point)[2]) + ")";
  return out;
}

const char* overall(const geometry::CollisionSummary& s) {
  if (s.refuted > 0) return "refuted";
  if (s.unknown > 0) return "unknown";
  return "proved";
}

const char* tag_of(const VcResult& r) {
  if (r.verdict == VcVerdict::Refuted) return "REFUTED";
  if (r.verdict == VcVerdict::Unknown) return "unknown";
  return r.vacuous ? "vacuous" : "proved ";
}

}  // namespace

void print_collisions_text(const checker::CheckResult& communication, const geometry::CollisionReport& report,
                           std::ostream& out) {
  const double eps = report.options.eps;
  out << "communication: ok (" << communication.stats.states << " states, " << communication.combinations.size()
      << " motion-primitive combinations)\n";
  // The VCs that could not be built say why in the model checks' form: FILE:LINE:COL: error: with the
  // source line and a caret.
  for (const frontend::Diagnostic& e : report.set.errors) out << frontend::format_diagnostic(e);
  for (const std::string& w : report.summary.warnings) out << "warning: " << w << "\n";
  const auto& vcs = report.set.vcs;
  for (std::size_t i = 0; i < vcs.size(); ++i) {
    const VcResult& r = report.results[i];
    out << tag_of(r) << "  " << seconds(r.seconds) << "  " << vcs[i].id << "  " << vcs[i].title << "\n";
    if (r.verdict == VcVerdict::Proved && !r.vacuous) continue;
    out << "         " << r.how << "\n";
    if (r.witness && (r.verdict == VcVerdict::Refuted)) {
      out << "         witness: " << witness_text(*r.witness) << "\n";
      if (const auto fps = geometry::witness_footprints(report, i)) {
        out << "         footprints at the witness:\n";
        out << "           " << vcs[i].first << " (" << vcs[i].a_role << "):\n" << geometry::shape_text((*fps)[0], "             ");
        out << "           " << vcs[i].second << " (" << vcs[i].b_role << "):\n" << geometry::shape_text((*fps)[1], "             ");
      }
    }
    if (!vcs[i].note.empty()) out << "         " << vcs[i].note << "\n";
  }
  const geometry::CollisionSummary& s = report.summary;
  out << "summary: " << s.vcs << " VCs, " << s.proved << " proved (" << s.vacuous << " of them vacuous), " << s.refuted
      << " refuted, " << s.unknown << " unknown, " << seconds(s.seconds) << ", eps = " << num(eps) << "\n";
  if (s.pairs_apart > 0)
    out << "broad phase: " << s.pairs_apart << " more pair" << (s.pairs_apart == 1 ? "" : "s")
        << " of footprints proved disjoint by their bounding boxes over every state (not VCs; --json lists the boxes)"
        << (s.pairs_apart_vacuous > 0 ? ", " + std::to_string(s.pairs_apart_vacuous) +
                                             " of them vacuously (their combination's hypotheses are unsatisfiable)"
                                       : std::string())
        << "\n";
  out << "verdict: " << overall(s);
  if (s.refuted > 0) out << " (a VC is false: see the witnesses above)";
  else if (s.unknown > 0) out << " (some VCs could not be decided; nothing is claimed for them)";
  else if (s.vcs == 0 && s.pairs_apart == 0) out << " (the model has no VC: nothing to prove, no footprint, annotation or motion contract was checked)";
  else if (s.vacuous == s.vcs) out << " (every VC is vacuous: the model contradicts itself)";
  else if (s.vacuous > 0) out << " (every VC proved; " << s.vacuous << " vacuously: their hypotheses are unsatisfiable, listed above)";
  else out << " (every VC proved)";
  out << "\n";
}

std::string collisions_json(const checker::CheckResult& communication, const geometry::CollisionReport& report) {
  const double eps = report.options.eps;
  using nlohmann::json;
  json j;
  j["command"] = "collisions";
  j["verdict"] = overall(report.summary);
  j["eps"] = eps;
  j["communication"] = {{"verdict", checker::to_string(communication.verdict)},
                        {"states", communication.stats.states},
                        {"combinations", communication.combinations.size()}};
  j["summary"] = {{"vcs", report.summary.vcs},         {"proved", report.summary.proved},
                  {"refuted", report.summary.refuted}, {"unknown", report.summary.unknown},
                  {"vacuous", report.summary.vacuous}, {"pairs_apart", report.summary.pairs_apart},
                  {"pairs_apart_vacuous", report.summary.pairs_apart_vacuous},
                  {"seconds", report.summary.seconds}};
  json errors = json::array();
  for (const frontend::Diagnostic& e : report.set.errors) {
    // As the input errors' diagnostics: null where the error has no file or no position.
    errors.push_back({{"file", e.file ? json(e.file->path) : json(nullptr)},
                      {"line", e.pos.line ? json(e.pos.line) : json(nullptr)},
                      {"col", e.pos.line ? json(e.pos.col) : json(nullptr)},
                      {"message", e.message}});
  }
  j["errors"] = std::move(errors);
  j["warnings"] = report.summary.warnings;
  json list = json::array();
  for (std::size_t i = 0; i < report.set.vcs.size(); ++i) {
    const geometry::Vc& vc = report.set.vcs[i];
    const VcResult& r = report.results[i];
    json v{{"id", vc.id},
           {"title", vc.title},
           {"kind", geometry::vc_kind_name(vc.kind)},
           {"verdict", geometry::to_string(r.verdict)},
           {"how", r.how},
           {"vacuous", r.vacuous},
           {"seconds", r.seconds},
           {"boxes", r.boxes}};
    if (!vc.first.empty()) v["first"] = vc.first;
    if (!vc.second.empty() && vc.second != vc.first) v["second"] = vc.second;
    if (vc_shape(vc.kind) == geometry::VcShape::Implication || vc_shape(vc.kind) == geometry::VcShape::Satisfiable) {
      // nothing more
    } else {
      v["touching_allowed"] = vc.touching;
    }
    if (r.witness) {
      json state = json::object();
      for (const auto& [name, value] : r.witness->state) state[name] = value;
      v["witness"] = {{"state", state}};
      if (r.witness->point) v["witness"]["point"] = {(*r.witness->point)[0], (*r.witness->point)[1], (*r.witness->point)[2]};
      const auto fps = r.verdict == VcVerdict::Refuted ? geometry::witness_footprints(report, i) : std::nullopt;
      if (fps) {
        v["witness"]["footprints"] = json::array({{{"of", vc.first}, {"role", vc.a_role}, {"shape", geometry::shape_text((*fps)[0], "")}},
                                                  {{"of", vc.second}, {"role", vc.b_role}, {"shape", geometry::shape_text((*fps)[1], "")}}});
      }
    }
    if (!vc.note.empty()) v["note"] = vc.note;
    list.push_back(std::move(v));
  }
  j["vcs"] = std::move(list);
  // The broad phase's argument for the pairs that are not VCs: per combination and phase, each member's
  // bounding box over every state of the hypothesis; every pair of members (not two obstacles) whose boxes
  // are apart is proved, and every other pair is one of the VCs above.
  json groups = json::array();
  for (std::size_t g = 0; g < report.set.groups.size(); ++g) {
    const geometry::FootprintGroup& group = report.set.groups[g];
    const geometry::GroupResult& result = report.groups[g];
    json members = json::array();
    for (std::size_t i = 0; i < group.members.size(); ++i) {
      json m{{"name", group.members[i].name}, {"role", group.members[i].role}};
      if (const auto& b = result.bounds[i]) {
        m["bounds"] = {{(*b)[0][0], (*b)[0][1], (*b)[0][2]}, {(*b)[1][0], (*b)[1][1], (*b)[1][2]}};
      } else {
        m["bounds"] = nullptr;
      }
      members.push_back(std::move(m));
    }
    groups.push_back({{"combination", group.combination + 1},
                      {"kind", geometry::vc_kind_name(group.kind)},
                      {"pairs_apart", result.apart},
                      {"vcs", result.vcs.size()},
                      {"vacuous", result.vacuous},
                      {"members", std::move(members)}});
  }
  j["broad_phase"] = std::move(groups);
  return j.dump();
}

}  // namespace pgcd::cli
