// Schema of the --json object (keys in this order):
//   verdict      "ok" | "deadlock" | "zeno" | "unknown"
//   reason       string or null: why unknown (limit, hint), or why the search was incomplete
//   complete     bool: false when a limit stopped the search
//   exhaustive   bool: false with --hash-compact (an ok verdict and the combinations are probabilistic)
//   omission_probability  number: with --hash-compact, a bound on the chance that a state was omitted;
//                else 0
//   states, transitions, rounds   numbers
//   combinations list of combinations; each a list with one entry per process, in command-line order:
//                {process, motion (null when parked), label (or null), file, line, col (line 0: never
//                 moved), waiting (bool: the waiting motion of a receive), starts, ends (bools: the
//                 motion starts in this step, ends at its end; false only with durations), args (numbers, null where
//                 unknown; points flattened), arg_texts (the arguments as written), arg_frames (one per
//                 argument: {width (its entries in args), frame (null: the motion parameter's frame;
//                 else the process in whose root frame the coordinates are, at the round's start),
//                 after_round (bool: a point from another process received before an earlier round)}}
//   discovery_order  indices into combinations, in the order the search first met them
//   trace        list of steps {step (1-based), kind ("local", "branch", "send", "exit", "end", "round"),
//                 process (null for rounds), file, line, col (null for rounds), text, and for a send
//                 partner and message, for a round motions (a combination), time (the time at which
//                 the step happens: a decimal or n/d string, exact)}
//   timed        bool: some motion takes other than one time unit
//   lasso_start  for zeno: the 0-based index in trace where the cycle starts; otherwise null
//   final_state  for deadlock: one entry per process {process, status, file, line, col, text, detail}
//   deadlock_states  number of reachable deadlocked states
//   warnings     list of {kind, message, file, line, col} (file/line/col null when not tied to a place)
//   stats        {states, transitions, rounds, seconds, peak_memory_bytes, bytes_per_state,
//                 states_per_second, store (the store the search ended with: "flat" | "codes" | "tree"
//                 | "hashes")}
//   options      what the check was asked to do: {data ("tracked" | "abstract"), max_states,
//                 max_memory_mib, time_limit_seconds (0: none), max_distinct_values (0: never),
//                 partial_order_reduction, jobs, hash_compact, store ("auto" | "flat" | "codes" | "tree")}
#include "json_report.h"

#include <nlohmann/json.hpp>

#include "options.h"

namespace pgcd::cli {

using json = nlohmann::ordered_json;
using checker::CheckResult;

namespace {

json entry_json(const checker::ComboEntry& e) {
  json j;
  j["process"] = e.process;
  j["motion"] = e.motion ? json(*e.motion) : json(nullptr);
  j["label"] = e.label ? json(*e.label) : json(nullptr);
  j["file"] = e.loc.file;
  j["line"] = e.loc.line;
  j["col"] = e.loc.col;
  j["waiting"] = e.waiting;
  j["starts"] = e.starts;
  j["ends"] = e.ends;
  json args = json::array();
  for (const auto& a : e.args) args.push_back(a ? json(*a) : json(nullptr));
  j["args"] = std::move(args);
  j["arg_texts"] = e.arg_texts;
  json frames = json::array();
  for (const auto& f : e.arg_frames) {
    frames.push_back({{"width", f.width},
                      {"frame", f.process.empty() ? json(nullptr) : json(f.process)},
                      {"after_round", f.after_round}});
  }
  j["arg_frames"] = std::move(frames);
  return j;
}

json combination_json(const checker::Combination& c) {
  json j = json::array();
  for (const auto& e : c) j.push_back(entry_json(e));
  return j;
}

void put_location(json& j, const checker::StmtLocation& l) {
  if (l.line == 0) {
    j["file"] = l.file.empty() ? json(nullptr) : json(l.file);
    j["line"] = nullptr;
    j["col"] = nullptr;
  } else {
    j["file"] = l.file;
    j["line"] = l.line;
    j["col"] = l.col;
  }
}

}  // namespace

std::string json_report(const CheckResult& r) {
  json j;
  j["verdict"] = checker::to_string(r.verdict);
  j["reason"] = r.reason.empty() ? json(nullptr) : json(reason_with_flags(r));
  j["complete"] = r.complete;
  j["exhaustive"] = r.exhaustive;
  j["timed"] = r.timed;
  j["omission_probability"] = r.omission_probability;
  j["states"] = r.stats.states;
  j["transitions"] = r.stats.transitions;
  j["rounds"] = r.stats.rounds;
  json combos = json::array();
  for (const auto& c : r.combinations) combos.push_back(combination_json(c));
  j["combinations"] = std::move(combos);
  j["discovery_order"] = r.discovery_order;
  json trace = json::array();
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    const auto& t = r.trace[i];
    json s;
    s["step"] = i + 1;
    s["kind"] = checker::to_string(t.kind);
    const bool round = t.kind == checker::StepKind::Round;
    s["process"] = round ? json(nullptr) : json(t.process);
    if (round) {
      s["file"] = nullptr;
      s["line"] = nullptr;
      s["col"] = nullptr;
    } else {
      put_location(s, t.loc);
    }
    s["text"] = t.text;
    s["time"] = t.time;
    if (t.kind == checker::StepKind::Send) {
      s["partner"] = t.partner;
      s["message"] = t.message;
    }
    if (round) s["motions"] = combination_json(t.motions);
    trace.push_back(std::move(s));
  }
  j["trace"] = std::move(trace);
  j["lasso_start"] = r.verdict == checker::Verdict::Zeno ? json(r.lasso_start) : json(nullptr);
  json fs = json::array();
  for (const auto& p : r.final_state) {
    json e;
    e["process"] = p.process;
    e["status"] = p.status;
    put_location(e, p.loc);
    e["text"] = p.text;
    e["detail"] = p.detail;
    fs.push_back(std::move(e));
  }
  j["final_state"] = std::move(fs);
  j["deadlock_states"] = r.deadlock_states;
  json warnings = json::array();
  for (const auto& w : r.warnings) {
    json e;
    e["kind"] = w.kind;
    e["message"] = w.message;
    put_location(e, w.loc);
    warnings.push_back(std::move(e));
  }
  j["warnings"] = std::move(warnings);
  j["stats"] = {{"states", r.stats.states},
                {"transitions", r.stats.transitions},
                {"rounds", r.stats.rounds},
                {"seconds", r.stats.seconds},
                {"peak_memory_bytes", r.stats.peak_memory_bytes},
                {"bytes_per_state", r.stats.bytes_per_state},
                {"states_per_second", r.stats.states_per_second},
                {"store", r.stats.store}};
  const checker::CheckOptions& o = r.options;
  j["options"] = {{"data", o.data == checker::DataSemantics::Tracked ? "tracked" : "abstract"},
                  {"max_states", o.max_states},
                  {"max_memory_mib", o.max_memory_mib},
                  {"time_limit_seconds", o.time_limit_seconds},
                  {"max_distinct_values", o.max_distinct_values},
                  {"partial_order_reduction", o.partial_order_reduction},
                  {"jobs", o.jobs},
                  {"hash_compact", o.hash_compact},
                  {"store", checker::CheckOptions::store_name(o.store)}};
  return j.dump();
}

std::string json_input_error(const std::string& reason, const frontend::Diagnostics& diags) {
  json j;
  j["verdict"] = "unknown";
  j["reason"] = reason;
  json d = json::array();
  for (const auto& x : diags.all()) {
    json e;
    e["severity"] = x.severity == frontend::Severity::Error     ? "error"
                    : x.severity == frontend::Severity::Warning ? "warning"
                                                                : "note";
    e["message"] = x.message;
    e["file"] = x.file ? json(x.file->path) : json(nullptr);
    e["line"] = x.pos.line ? json(x.pos.line) : json(nullptr);
    e["col"] = x.pos.line ? json(x.pos.col) : json(nullptr);
    d.push_back(std::move(e));
  }
  j["diagnostics"] = std::move(d);
  return j.dump();
}

}  // namespace pgcd::cli
