#include "text_report.h"

#include <algorithm>
#include <cstdio>

#include "options.h"
#include "pgcd/frontend/printer.h"

namespace pgcd::cli {

using checker::CheckResult;
using checker::StmtLocation;
using checker::Verdict;

namespace {

std::string where(const StmtLocation& l) {
  if (l.line == 0) return l.file.empty() ? "-" : l.file;
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.col);
}

std::string pad(std::string s, std::size_t w) {
  if (s.size() < w) s.append(w - s.size(), ' ');
  return s;
}

std::string verdict_line(const CheckResult& r) {
  if (!r.exhaustive && r.verdict == Verdict::Ok) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", r.omission_probability);
    return std::string("verdict: no deadlock, no Zeno cycle found (probabilistic: not exhaustive, hash compaction; "
                       "omission probability <= ") + buf + ")";
  }
  switch (r.verdict) {
    case Verdict::Ok: return "verdict: no deadlock, no Zeno cycle (ok)";
    case Verdict::Deadlock:
      return "verdict: deadlock (" + std::to_string(r.deadlock_states) +
             " deadlocked state(s) reachable; a shortest trace follows)";
    case Verdict::Zeno: return "verdict: Zeno cycle: a reachable cycle of zero-time steps (zeno)";
    case Verdict::Unknown: return "verdict: unknown: " + reason_with_flags(r);
  }
  return "verdict: unknown";
}

std::string entry_text(const checker::ComboEntry& e) {
  std::string s;
  if (!e.motion) {
    s = e.process + ": parked";
    s += e.loc.line ? " after " + (e.label ? *e.label + " " : std::string()) + "[" + where(e.loc) + "]"
                    : " (never moved)";
    return s;
  }
  s = (e.label ? *e.label : e.process) + ": " + *e.motion;
  if (!e.args.empty()) {
    s += '(';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string
    s += describe_args(e);
    s += ')';
  }
  s += checker::step_flags_text(e);
  return s + " [" + where(e.loc) + "]";
}

}  // namespace

void print_text_report(const CheckResult& r, std::ostream& out) {
  out << verdict_line(r) << "\n";
  out << "states: " << r.stats.states << "\n";
  out << "transitions: " << r.stats.transitions << "\n";
  out << "rounds: " << r.stats.rounds << "\n";
  out << "combinations: " << r.combinations.size()
      << (!r.complete ? " (incomplete)" : !r.exhaustive ? " (probabilistic: hash compaction)" : "") << "\n";
  // Listed in the order the search met them, which follows the programs' progress.
  for (std::size_t i = 0; i < r.combinations.size(); ++i) {
    out << "  " << (i + 1) << ". ";
    const auto& c = r.combinations[i < r.discovery_order.size() ? r.discovery_order[i] : i];
    for (std::size_t k = 0; k < c.size(); ++k) out << (k ? " | " : "") << entry_text(c[k]);
    out << "\n";
  }
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.3f s (%.0f states/s, %.1f bytes/state, peak %.1f MiB)", r.stats.seconds,
                r.stats.states_per_second, r.stats.bytes_per_state,
                static_cast<double>(r.stats.peak_memory_bytes) / 1048576.0);
  out << "time: " << buf << "\n";

  if (!r.trace.empty() || r.verdict == Verdict::Deadlock) {
    out << "\n" << (r.verdict == Verdict::Zeno ? "trace (a lasso; the cycle repeats forever):" : "trace:") << "\n";
    std::size_t wp = 7, wl = 8;
    for (const auto& t : r.trace) {
      wp = std::max(wp, t.process.size());
      wl = std::max(wl, where(t.loc).size());
    }
    // With durations every step shows its time; with unit rounds the time is the number of rounds before.
    std::size_t wt = 4;
    for (const auto& t : r.trace) wt = std::max(wt, t.time.size());
    out << "  " << pad("step", 5) << " " << (r.timed ? pad("time", wt) + " " : std::string()) << pad("process", wp)
        << "  " << pad("location", wl) << "  " << "statement\n";
    if (r.trace.empty()) out << "  (the initial state is deadlocked)\n";
    for (std::size_t i = 0; i < r.trace.size(); ++i) {
      if (r.verdict == Verdict::Zeno && i == r.lasso_start) out << "  -- cycle start --\n";
      const auto& t = r.trace[i];
      const bool round = t.kind == checker::StepKind::Round;
      out << "  " << pad(std::to_string(i + 1), 5) << " " << (r.timed ? pad(t.time, wt) + " " : std::string())
          << pad(round ? "(all)" : t.process, wp) << "  " << pad(round ? "-" : where(t.loc), wl) << "  ";
      if (round) {
        out << "round:";
        for (std::size_t k = 0; k < t.motions.size(); ++k) out << (k ? " |" : "") << " " << entry_text(t.motions[k]);
      } else {
        out << t.text;
        if (!t.message.empty()) out << "  [message " << t.message << "]";
      }
      out << "\n";
    }
    if (r.verdict == Verdict::Zeno) out << "  -- back to step " << (r.lasso_start + 1) << " --\n";
  }
  if (!r.final_state.empty()) {
    out << "\ndeadlocked state:\n";
    for (const auto& p : r.final_state) {
      out << "  " << p.process << ": " << p.status << " at " << where(p.loc) << "  " << p.text;
      if (!p.detail.empty()) out << "  (" << p.detail << ")";
      out << "\n";
    }
  }
  if (!r.warnings.empty()) {
    out << "\nwarnings:\n";
    for (const auto& w : r.warnings)
      out << "  " << (w.loc.line ? where(w.loc) + ": " : std::string()) << "warning: " << w.message << " ["
          << w.kind << "]\n";
  }
}

}  // namespace pgcd::cli
