#include "pgcd/cli/run_simulator.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include <unistd.h>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "inputs.h"
#include "pgcd/cli/run.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/model_state.h"
#include "pgcd/runtime/ros_backend.h"
#include "pgcd/runtime/simulation.h"
// --html: the recorder is runtime-private (runtime/src), used by this command only.
#include "pgcd/runtime/html_report.h"

namespace pgcd::cli {

namespace po = boost::program_options;
using runtime::RunStatus;

namespace {

const char* const kUsage = R"(Usage: pgcd-run MODEL.pgcdm [options]

Runs the programs of a model in the embedded simulator: the rendezvous, durations and parked processes
of SEMANTICS §3, each motion following its trajectory (or moving linearly to the post-state nearest to
its start), and a monitor that checks every sample and event (pre, inv, post, annotations, invariants,
footprint containment, collisions, exactly on the concrete shapes). Prints the event log.

With --backend ros the programs run instead as one ROS 1 node per process (rendezvous on topics, tf2
frames, sensor_msgs/JointState, --bag to record), on the master of ROS_MASTER_URI or on one of its own.

Exit codes: 0 the run ended with no violation, 1 a violation, a deadlock or waiting forever,
2 usage or input error, 3 a limit, or a monitor check without an exact answer.

Options)";

int usage_error(std::ostream& err, const std::string& message) {
  err << "pgcd-run: " << message << "\n(see pgcd-run --help)\n";
  return kExitInputError;
}

std::string padded(const std::string& s, std::size_t width) { return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' '); }

nlohmann::json state_json(const geometry::StateValues& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : s) j[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  return j;
}

const char* event_kind(runtime::EventKind k) {
  switch (k) {
    case runtime::EventKind::Step: return "step";
    case runtime::EventKind::MotionStart: return "motion-start";
    case runtime::EventKind::MotionEnd: return "motion-end";
    case runtime::EventKind::Print: return "print";
    case runtime::EventKind::Terminate: return "terminate";
    case runtime::EventKind::Violation: return "violation";
    case runtime::EventKind::Undecided: return "undecided";
    case runtime::EventKind::Deadlock: return "deadlock";
  }
  return "?";
}

// The steps of a trace: the "trace" array of a `pgcd-mc --deadlock --json` result, or that array alone.
std::optional<std::vector<runtime::ReplayStep>> read_replay(const std::string& path, std::string& why) {
  std::ifstream in(path);
  if (!in) {
    why = "cannot read the file";
    return std::nullopt;
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    why = "not JSON";
    return std::nullopt;
  }
  const nlohmann::json* trace = j.is_array() ? &j : (j.is_object() && j.contains("trace") ? &j["trace"] : nullptr);
  if (!trace || !trace->is_array()) {
    why = "no \"trace\" array (write it with pgcd-mc --deadlock MODEL --json)";
    return std::nullopt;
  }
  std::vector<runtime::ReplayStep> steps;
  for (const nlohmann::json& st : *trace) {
    if (!st.is_object() || !st.contains("kind") || !st["kind"].is_string() || !st.contains("text") || !st["text"].is_string()) {
      why = "step " + std::to_string(steps.size() + 1) + " has no \"kind\" and \"text\"";
      return std::nullopt;
    }
    runtime::ReplayStep r;
    r.kind = st["kind"];
    r.text = st["text"];
    if (st.contains("process") && st["process"].is_string()) r.process = st["process"];
    if (st.contains("line") && st["line"].is_number_unsigned()) r.line = st["line"];
    if (st.contains("col") && st["col"].is_number_unsigned()) r.col = st["col"];
    steps.push_back(std::move(r));
  }
  return steps;
}

// The end of a run, as the exit code says it: the event log (or one JSON result) and the verdict.
int report(const runtime::SimulationResult& r, const std::string& model, bool json, bool quiet, std::ostream& out, std::ostream& err) {
  int code = kExitOk;
  switch (r.status) {
    case RunStatus::Completed:
    case RunStatus::UntilReached: code = r.undecided.empty() ? kExitOk : kExitUnknown; break;
    case RunStatus::Violation:
    case RunStatus::Deadlock:
    case RunStatus::IdleForever: code = kExitViolation; break;
    case RunStatus::Limit:
    case RunStatus::ReplayDiverged: code = kExitUnknown; break;
    case RunStatus::ReplayEnded: code = r.undecided.empty() ? kExitOk : kExitUnknown; break;
    case RunStatus::InputError: code = kExitInputError; break;
  }
  r.diagnostics.print(err);
  if (json) {
    nlohmann::json j;
    j["model"] = model;
    j["status"] = runtime::to_string(r.status);
    j["exit"] = code;
    j["message"] = r.message;
    j["end_time"] = r.end_time;
    j["samples"] = r.samples;
    j["time_steps"] = r.time_steps;
    nlohmann::json events = nlohmann::json::array();
    for (const runtime::Event& e : r.events)
      events.push_back({{"kind", event_kind(e.kind)}, {"time", e.time}, {"t", e.t}, {"process", e.process}, {"what", e.what}, {"where", e.where}});
    j["events"] = events;
    nlohmann::json violations = nlohmann::json::array();
    for (const runtime::Violation& v : r.violations)
      violations.push_back({{"time", v.time}, {"t", v.t}, {"check", v.check}, {"components", v.components}, {"message", v.message}, {"state", state_json(v.state)}});
    j["violations"] = violations;
    j["undecided"] = r.undecided;
    nlohmann::json stuck = nlohmann::json::array();
    for (const checker::ProcessStatus& p : r.deadlocked)
      stuck.push_back({{"process", p.process}, {"status", p.status}, {"statement", p.text}, {"line", p.loc.line}, {"detail", p.detail}});
    j["deadlocked"] = stuck;
    j["final_state"] = state_json(r.final_state);
    out << j.dump(2) << "\n";
    return code;
  }
  if (!quiet) {
    for (const runtime::Event& e : r.events) {
      out << padded("t=" + e.time, 10) << padded(e.process.empty() ? "-" : e.process, 8) << e.what;
      if (!e.where.empty()) out << "   [" << e.where << "]";
      out << "\n";
    }
  }
  for (const runtime::Violation& v : r.violations) {
    out << "violation at t=" << v.time << ": " << v.check << ": " << v.message << "\n";
    out << "  state:";
    for (const auto& [k, x] : v.state) out << " " << k << "=" << x;
    out << "\n";
  }
  for (const checker::ProcessStatus& p : r.deadlocked) {
    out << "  " << p.process << ": " << p.status;
    if (!p.text.empty()) out << " at " << p.text << " (line " << p.loc.line << ")";
    if (!p.detail.empty()) out << ": " << p.detail;
    out << "\n";
  }
  if (!r.deadlocked.empty()) {
    out << "  state:";
    for (const auto& [k, x] : r.final_state) out << " " << k << "=" << x;
    out << "\n";
  }
  for (const std::string& u : r.undecided) out << "undecided: " << u << "\n";
  out << "pgcd-run: " << runtime::to_string(r.status) << ": " << r.message << " (t=" << r.end_time << ", " << r.samples
      << " samples, " << r.violations.size() << " violation(s), " << r.undecided.size() << " undecided check(s))\n";
  return code;
}

}  // namespace

int run_simulator(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, const std::string& node_program) {
  po::options_description visible(kUsage);
  double dt = 0.01, eps = 1e-9, until = 0;
  std::uint64_t seed = 0, max_steps = 1000000;
  std::vector<std::string> sets;
  std::string html_path;
  std::string backend = "sim", trace_path, replay_path, bag_path, ros_node;
  double time_scale = 1.0, ros_timeout = 600;
  visible.add_options()
      ("help,h", "this help")
      ("dt", po::value<double>(&dt), "time between two samples of the monitor (default 0.01 time units)")
      ("until", po::value<double>(&until), "stop the run at this time (exit 0 if nothing went wrong until then)")
      ("seed", po::value<std::uint64_t>(&seed), "pick among concurrent zero-time steps at random (default: declaration order)")
      ("keep-going", "list every violation instead of stopping at the first")
      ("set", po::value<std::vector<std::string>>(&sets), "P.v=VALUE: the initial value of a state variable or input (repeatable)")
      ("eps", po::value<double>(&eps), "equalities hold within eps (default 1e-9, as pgcd-mc)")
      ("max-steps", po::value<std::uint64_t>(&max_steps), "stop after this many time steps (exit 3; default 1000000)")
      ("trace", po::value<std::string>(&trace_path), "write every sample as one JSON line (time, state, root frames) to FILE")
      ("html", po::value<std::string>(&html_path), "write one self-contained HTML page to FILE that animates the run (top and side views, time slider, the violations marked)")
      ("replay", po::value<std::string>(&replay_path), "follow the trace of `pgcd-mc --deadlock --json` in FILE step by step and show where it ends")
      ("backend", po::value<std::string>(&backend), "sim (the embedded simulator, the default) or ros (one ROS 1 node per process)")
      ("time-scale", po::value<double>(&time_scale), "--backend ros: wall seconds per time unit (default 1)")
      ("bag", po::value<std::string>(&bag_path), "--backend ros: record every topic of the run to this rosbag FILE")
      ("ros-timeout", po::value<double>(&ros_timeout), "--backend ros: give up after this many wall seconds (exit 3; default 600)")
      ("json", "print one JSON result on stdout instead of the event log")
      ("quiet,q", "print only how the run ended");
  po::options_description hidden;
  std::vector<std::string> positional;
  hidden.add_options()("model", po::value<std::vector<std::string>>(&positional))
      // One node of --backend ros: started by the coordinator, never by hand (ros_backend.h).
      ("ros-node", po::value<std::string>(&ros_node));
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description pos;
  pos.add("model", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return usage_error(err, e.what());
  }
  if (vm.count("help")) {
    out << visible << "\n";
    return kExitOk;
  }
  if (positional.size() != 1) return usage_error(err, positional.empty() ? "no model given" : "give one model");
  if (!(dt > 0) || !std::isfinite(dt)) return usage_error(err, "--dt must be a positive number");
  if (!(eps >= 0) || !std::isfinite(eps)) return usage_error(err, "--eps must be a number >= 0");
  if (vm.count("until") && !(until >= 0 && std::isfinite(until))) return usage_error(err, "--until must be a number >= 0");
  if (backend != "sim" && backend != "ros") return usage_error(err, "unknown --backend '" + backend + "' (sim or ros)");
  const bool ros = backend == "ros";
  if (ros) {
    if (!runtime::ros_backend_built())
      return usage_error(err, "--backend ros: this pgcd-run was built without the ROS backend (configure with -DPGCD_WITH_ROS=ON)");
    for (const char* only_sim : {"seed", "replay", "html", "trace", "max-steps"})
      if (vm.count(only_sim))
        return usage_error(err, std::string("--") + only_sim + " is an option of the embedded simulator, not of --backend ros" +
                                    (std::string(only_sim) == "seed" ? " (the nodes run concurrently: no scheduler picks the order)" : "") +
                                    (std::string(only_sim) == "html" || std::string(only_sim) == "trace" ? " (record the run with --bag)" : ""));
    if (!(time_scale > 0) || !std::isfinite(time_scale)) return usage_error(err, "--time-scale must be a positive number");
    if (!(ros_timeout > 0) || !std::isfinite(ros_timeout)) return usage_error(err, "--ros-timeout must be a positive number");
  } else {
    for (const char* only_ros : {"time-scale", "bag", "ros-timeout", "ros-node"})
      if (vm.count(only_ros)) return usage_error(err, std::string("--") + only_ros + " is an option of --backend ros");
  }
  const bool json = vm.count("json") > 0;
  const bool quiet = vm.count("quiet") > 0;

  LoadedModel loaded;
  frontend::Diagnostics diags;
  std::string error;
  const LoadStatus status = load_model_system(positional[0], loaded, diags, error);
  if (status == LoadStatus::UsageError) return usage_error(err, error);
  if (status != LoadStatus::Ok) {
    diags.print(err);
    return kExitInputError;
  }
  runtime::SimulationOptions opt;
  opt.dt = dt;
  opt.eps = eps;
  opt.keep_going = vm.count("keep-going") > 0;
  opt.max_time_steps = max_steps;
  if (vm.count("until")) opt.until = until;
  if (vm.count("seed")) opt.seed = seed;
  frontend::Diagnostic init_error;
  const auto initial = geometry::initial_state(*loaded.info, &init_error);
  if (!initial) {
    err << frontend::format_diagnostic(init_error);
    return kExitInputError;
  }
  opt.initial = *initial;
  for (const std::string& s : sets) {
    if (!geometry::apply_assignment(*loaded.info, s, opt.initial, &error)) return usage_error(err, "--set " + s + ": " + error);
  }

  if (ros) {
    runtime::RosOptions ro;
    ro.dt = dt;
    ro.eps = eps;
    ro.time_scale = time_scale;
    ro.timeout = ros_timeout;
    ro.until = opt.until;
    ro.keep_going = opt.keep_going;
    ro.bag = bag_path;
    ro.initial = opt.initial;
    if (!ros_node.empty()) return runtime::run_ros_node(*loaded.info, loaded.system, ros_node, ro, std::cin, out);
    if (node_program.empty())
      return usage_error(err, "--backend ros starts the pgcd-run program once per process; run it as pgcd-run");
    ro.executable = node_program;
    std::ostringstream num;
    num.precision(17);
    auto text = [&num](double x) {
      num.str("");
      num << x;
      return num.str();
    };
    ro.node_arguments = {positional[0], "--backend", "ros", "--dt", text(dt), "--eps", text(eps), "--time-scale", text(time_scale)};
    for (const std::string& a : sets) {
      ro.node_arguments.push_back("--set");
      ro.node_arguments.push_back(a);
    }
    std::ostringstream progress;
    const runtime::SimulationResult r = runtime::run_over_ros(loaded.system, ro, quiet || json ? progress : err);
    return report(r, positional[0], json, quiet, out, err);
  }

  if (!replay_path.empty()) {
    std::string why;
    auto steps = read_replay(replay_path, why);
    if (!steps) return usage_error(err, "--replay " + replay_path + ": " + why);
    opt.replay = std::move(*steps);
  }

  std::ofstream trace;
  if (!trace_path.empty()) {
    trace.open(trace_path);
    if (!trace) return usage_error(err, "cannot write --trace file '" + trace_path + "'");
  }
  std::ofstream html_file;
  if (!html_path.empty()) {
    html_file.open(html_path);
    if (!html_file) return usage_error(err, "cannot write --html file '" + html_path + "'");
  }
  const frontend::ModelInfo& info = *loaded.info;
  runtime::SampleSink sink;
  if (trace.is_open()) {
    sink = [&](double t, const geometry::StateValues& state) {
      nlohmann::json line{{"t", t}, {"state", state_json(state)}};
      geometry::ModelEvaluator ev(info, state);
      nlohmann::json frames = nlohmann::json::object();
      for (const frontend::ResolvedProcess& p : info.processes) {
        frontend::Diagnostic e;
        const auto f = ev.frame(p.decl->name.text, std::string(frontend::kRootFrame), &e);
        if (!f) continue;
        const Eigen::Quaterniond q(f->linear());
        frames[p.decl->name.text] = {{"xyz", {f->translation().x(), f->translation().y(), f->translation().z()}},
                                     {"qwxyz", {q.w(), q.x(), q.y(), q.z()}}};
      }
      line["frames"] = frames;
      trace << line.dump() << "\n";
    };
  }
  std::optional<runtime::HtmlRecorder> html;
  if (html_file.is_open()) {
    html.emplace(info);
    sink = [&html, trace_sink = std::move(sink)](double t, const geometry::StateValues& state) {
      if (trace_sink) trace_sink(t, state);
      html->sample(t, state);
    };
  }
  const runtime::SimulationResult r = runtime::simulate(info, loaded.system, opt, sink);
  if (html) {
    html_file << html->page(r, positional[0]);
    html_file.close();
    if (!html_file) return usage_error(err, "cannot write --html file '" + html_path + "'");
  }

  return report(r, positional[0], json, quiet, out, err);
}

int run_simulator(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // This program's own path: the ROS backend starts it once per process (--ros-node).
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  const std::string self = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string(argv[0]);
  try {
    return run_simulator(args, std::cout, std::cerr, self);
  } catch (const std::exception& e) {
    std::cerr << "pgcd-run: internal error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

}  // namespace pgcd::cli
