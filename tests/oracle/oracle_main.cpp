// pgcd-oracle: runs `pgcd-mc --collisions` and the semantic oracle on models and compares them.
// A model that pgcd-mc proves (exit 0) must show no robust violation in any execution; each
// one is a DISAGREEMENT, printed with the model's path, the execution's trace and the violation.
//
//   pgcd-oracle --cli PATH/pgcd-mc [options] [MODEL.pgcdm ...]
//     --random N        also N random models (model_generator.h), seeds from --first-seed
//     --first-seed K    (default 1)
//     --executions N    random executions per model (default 8)
//     --rounds R        rounds per execution (default 8)
//     --timeout S       seconds for pgcd-mc per model (default 60); a timeout is no verdict
//     --seed S          seed of the executions (default 1)
//     --out DIR         where random models are written (default: a temporary folder); kept only when
//                       they disagree, unless --keep
//     --found DIR       copies every disagreeing model here with a comment saying what is wrong
//     --known FILE      known_bugs.txt: disagreements of the models it lists do not fail the run
//     --profile NAME    the generator's profile for --random: default, provable (model_generator.h)
//     --cli-jobs N      passes `-j N` to pgcd-mc (default: none, pgcd-mc's own default)
//
// The runtime property (issue 14, run_oracle.h): with --run PATH/pgcd-run, every model that pgcd-mc
// proves is also run K times in pgcd-run's embedded simulator, each with its own seed; an eligible run
// (no motion left its inv or post) that shows a collision, an obstacle hit, a violated pre, annotation
// or containment, or a deadlock is a RUN DISAGREEMENT, printed with the command that reproduces it.
//     --run PATH        pgcd-run            --run-seeds K      runs per proved model (3)
//     --run-first-seed S  seeds S..S+K-1 (1)  --run-until T      simulated time bound (30)
//     --run-timeout SEC wall-clock bound per run (60)  --run-dt DT   the monitor's sample period (pgcd-run's)
//     --run-refuted     the control: also run the models pgcd-mc refutes and count (control_*) how many of
//                       their eligible runs show a violation; never a disagreement
//
// The last line is a summary, `SUMMARY key=value ...`, which bench/oracle/run.sh adds up.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model_generator.h"
#include "oracle.h"
#include "run_oracle.h"

namespace fs = std::filesystem;
using pgcd::oracle::ExecutionResult;

namespace {

struct Counts {
  std::map<std::string, long> c;
  void add(const std::string& k, long n = 1) { c[k] += n; }
  std::string line() const {
    std::string s = "SUMMARY";
    for (const char* k : {"models", "proved", "refuted", "unknown", "input_error", "timeout", "deadlock_verdict", "rejected",
                          "executions", "rounds", "states", "stuck", "deadlock", "zeno", "unsupported", "violations",
                          "violating_models", "violations_in_proved", "known_in_proved", "marginal", "witnesses",
                          "witnesses_plausible",
                          // The runtime property (--run): run_models proved models run, runs in all; every run
                          // is exactly one of clean, disagreement, ineligible, idle_forever, limit, undecided,
                          // input_error, error; run_eligible = runs - ineligible - input_error - error.
                          "run_models", "runs", "run_distinct", "run_eligible", "run_clean", "run_disagreements",
                          "run_disagreeing_models", "run_known", "run_ineligible", "run_ineligible_inv",
                          "run_ineligible_post", "run_ineligible_invariant", "run_before_ineligible", "run_idle_forever",
                          "run_limit", "run_undecided", "run_input_error", "run_error", "run_dis_collision",
                          "run_dis_obstacle", "run_dis_pre", "run_dis_annotation", "run_dis_containment",
                          "run_dis_deadlock", "run_dis_other", "control_models", "control_runs", "control_ineligible",
                          "control_violating_runs", "control_violating_models", "cli_ms", "run_ms"}) {
      const auto it = c.find(k);
      s += std::string(" ") + k + "=" + std::to_string(it == c.end() ? 0 : it->second);
    }
    return s;
  }
};

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char ch : s) r += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return r + "'";
}

struct CliResult {
  int rc = -1;
  bool timeout = false;
  nlohmann::json json;
  bool json_ok = false;
};

CliResult run_cli(const std::string& cli, const std::string& model, double timeout, const fs::path& tmp, const std::string& extra) {
  CliResult r;
  const fs::path out = tmp / "cli.json";
  const std::string cmd = "timeout " + std::to_string(static_cast<int>(timeout)) + " " + shell_quote(cli) + " --collisions " +
                          shell_quote(model) + extra + " --json -q > " + shell_quote(out.string()) + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.timeout = r.rc == 124;
  std::ifstream in(out);
  try {
    in >> r.json;
    r.json_ok = true;
  } catch (...) {
    r.json_ok = false;
  }
  return r;
}

struct RunOptions {
  std::string exe;  // pgcd-run; empty: no runs
  int seeds = 3;
  std::uint64_t first_seed = 1;
  double until = 30;
  double timeout = 60;
  std::string dt;  // empty: pgcd-run's default
  bool refuted = false;  // also run refuted models, as a control
};

// The pgcd-run command of one run (also printed with a disagreement, to reproduce it).
std::string run_command(const RunOptions& o, const std::string& model, std::uint64_t seed) {
  std::ostringstream until;
  until << o.until;
  return shell_quote(o.exe) + " " + shell_quote(model) + " --json --keep-going --seed " + std::to_string(seed) + " --until " +
         until.str() + (o.dt.empty() ? "" : " --dt " + o.dt);
}

struct RunResult {
  int rc = -1;
  nlohmann::json json;
};

RunResult run_sim(const RunOptions& o, const std::string& model, std::uint64_t seed, const fs::path& tmp) {
  RunResult r;
  const fs::path out = tmp / "run.json";
  fs::remove(out);
  const std::string cmd = "timeout " + std::to_string(static_cast<int>(o.timeout)) + " " + run_command(o, model, seed) + " > " +
                          shell_quote(out.string()) + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  r.json = nlohmann::json::parse(in, nullptr, false);
  return r;
}

struct Known {
  std::map<std::string, std::string> entries;  // model name -> "item N: ..."
  void load(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      std::string name;
      ls >> name;
      std::string rest;
      std::getline(ls, rest);
      entries[name] = rest;
    }
  }
  const std::string* find(const std::string& model) const {
    const std::string base = fs::path(model).filename().string();
    const auto it = entries.find(base);
    return it == entries.end() ? nullptr : &it->second;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string cli;
  long random_models = 0;
  std::uint64_t first_seed = 1;
  std::uint64_t exec_seed = 1;
  double timeout = 60;
  std::string out_dir, found_dir, known_file;
  bool keep = false, verbose = false;
  pgcd::oracle::OracleOptions options;
  options.max_rounds = 8;
  pgcd::oracle::GeneratorProfile profile;
  std::string cli_extra;
  RunOptions run;
  int executions = 8;
  std::vector<std::string> models;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "pgcd-oracle: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << "usage: pgcd-oracle --cli PGCD_MC [options] [MODEL.pgcdm...]\n"
                   "  Checks each model (and --random N generated ones) with `PGCD_MC --collisions --json`, then runs\n"
                   "  random concrete executions of it; a model that pgcd-mc proves and an execution violates is a\n"
                   "  DISAGREEMENT (exit 1). A SUMMARY line closes the output.\n"
                   "  --random N        generate N random models      --first-seed S  their first seed (1)\n"
                   "  --executions K    executions per model (8)       --rounds R      rounds per execution (8)\n"
                   "  --timeout SEC     per pgcd-mc run (60)           --seed S        the executions' seed (1)\n"
                   "  --out DIR         keep generated models there    --found DIR     copy disagreements there\n"
                   "  --known FILE      known disagreements (tests/oracle/known_bugs.txt)\n"
                   "  --keep            keep temporary files           --verbose       every execution's log\n"
                   "  --profile NAME    generator profile: default, provable\n"
                   "  --cli-jobs N      pass -j N to pgcd-mc\n"
                   "  --run PGCD_RUN    also run every proved model in pgcd-run (issue 14): an eligible run with a\n"
                   "                    collision, obstacle, pre, annotation, containment or deadlock disagrees\n"
                   "  --run-seeds K     runs per proved model (3)      --run-first-seed S  seeds S.. (1)\n"
                   "  --run-until T     simulated time bound (30)      --run-timeout SEC   per run (60)\n"
                   "  --run-dt DT       pgcd-run --dt (its default)\n"
                   "  --run-refuted     also run refuted models, as a control (control_* counts, never a disagreement)\n";
      return 0;
    }
    if (a == "--cli") cli = next();
    else if (a == "--random") random_models = std::stol(next());
    else if (a == "--first-seed") first_seed = std::stoull(next());
    else if (a == "--executions") executions = std::stoi(next());
    else if (a == "--rounds") options.max_rounds = std::stoi(next());
    else if (a == "--timeout") timeout = std::stod(next());
    else if (a == "--seed") exec_seed = std::stoull(next());
    else if (a == "--out") out_dir = next();
    else if (a == "--found") found_dir = next();
    else if (a == "--known") known_file = next();
    else if (a == "--keep") keep = true;
    else if (a == "--verbose") verbose = true;
    else if (a == "--profile") {
      const std::string name = next();
      const auto p = pgcd::oracle::generator_profile(name);
      if (!p) {
        std::cerr << "pgcd-oracle: unknown --profile " << name << " (default, provable)\n";
        return 2;
      }
      profile = *p;
    } else if (a == "--cli-jobs") cli_extra = " -j " + std::to_string(std::stoi(next()));
    else if (a == "--run") run.exe = next();
    else if (a == "--run-refuted") run.refuted = true;
    else if (a == "--run-seeds") run.seeds = std::stoi(next());
    else if (a == "--run-first-seed") run.first_seed = std::stoull(next());
    else if (a == "--run-until") run.until = std::stod(next());
    else if (a == "--run-timeout") run.timeout = std::stod(next());
    else if (a == "--run-dt") {
      run.dt = next();
      (void)std::stod(run.dt);
    }
    else if (!a.empty() && a[0] == '-') {
      std::cerr << "pgcd-oracle: unknown option " << a << "\n";
      return 2;
    } else models.push_back(a);
  }
  if (cli.empty()) {
    std::cerr << "pgcd-oracle: --cli PATH is required\n";
    return 2;
  }
  const fs::path tmp = fs::temp_directory_path() / ("pgcd-oracle-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const fs::path gen_dir = out_dir.empty() ? tmp : fs::path(out_dir);
  fs::create_directories(gen_dir);
  if (!found_dir.empty()) fs::create_directories(found_dir);
  Known known;
  if (!known_file.empty()) known.load(known_file);

  Counts counts;
  long unknown_disagreements = 0;
  std::vector<std::string> disagreeing;
  const auto t0 = std::chrono::steady_clock::now();

  const long total = static_cast<long>(models.size()) + random_models;
  for (long m = 0; m < total; ++m) {
    std::string path;
    bool generated = false;
    std::string features;
    if (m < static_cast<long>(models.size())) {
      path = models[m];
    } else {
      const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(m - static_cast<long>(models.size()));
      const std::string text = pgcd::oracle::generate_model(seed, profile, &features);
      const std::string prefix = profile.name == "default" ? "random-" : profile.name + "-";
      path = (gen_dir / (prefix + std::to_string(seed) + ".pgcdm")).string();
      std::ofstream(path) << "# seed " << seed << ": " << features << "\n" << text;
      generated = true;
    }
    counts.add("models");
    std::string error;
    auto oracle = pgcd::oracle::Oracle::load(path, &error);
    if (!oracle) {
      counts.add("rejected");
      std::cout << "REJECTED " << path << ": " << error.substr(0, 400) << "\n";
      if (generated && !keep) continue;  // kept: a generator bug to look at
      continue;
    }
    const auto cli_t0 = std::chrono::steady_clock::now();
    const CliResult verdict = run_cli(cli, path, timeout, tmp, cli_extra);
    const auto ms_since = [](std::chrono::steady_clock::time_point t) {
      return static_cast<long>(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    };
    const long cli_ms = ms_since(cli_t0);
    counts.add("cli_ms", cli_ms);
    const bool proved = verdict.rc == 0;
    std::string verdict_name;
    if (verdict.timeout) verdict_name = "timeout";
    else if (verdict.rc == 0) verdict_name = "proved";
    else if (verdict.rc == 1) verdict_name = verdict.json_ok && verdict.json.value("communication", nlohmann::json::object()).value("verdict", "") != "ok"
                                                 ? "deadlock_verdict"
                                                 : "refuted";
    else if (verdict.rc == 2) verdict_name = "input_error";
    else verdict_name = "unknown";
    counts.add(verdict_name);

    // Refuted witnesses: best effort, are they states the model can be in?
    if (verdict.json_ok && verdict.json.contains("vcs")) {
      for (const auto& vc : verdict.json["vcs"]) {
        if (vc.value("verdict", "") != "refuted" || !vc.contains("witness")) continue;
        pgcd::geometry::StateValues w;
        const nlohmann::json state = vc["witness"].value("state", nlohmann::json::object());
        for (const auto& [k, v] : state.items())
          if (v.is_number()) w[k] = v.get<double>();
        counts.add("witnesses");
        std::string why;
        if (oracle->witness_plausible(w, &why)) counts.add("witnesses_plausible");
        else if (verbose) std::cout << "IMPLAUSIBLE WITNESS " << path << " " << vc.value("id", "") << ": " << why << "\n";
      }
    }

    std::mt19937_64 rng(exec_seed * 1000003 + std::hash<std::string>{}(fs::path(path).filename().string()));
    bool model_violates = false, model_disagrees = false;
    for (int e = 0; e < executions; ++e) {
      const ExecutionResult r = oracle->execute(rng, options);
      counts.add("executions");
      counts.add("rounds", r.rounds);
      counts.add("states", r.states_checked);
      switch (r.end) {
        case ExecutionResult::End::Stuck: counts.add("stuck"); break;
        case ExecutionResult::End::Deadlock: counts.add("deadlock"); break;
        case ExecutionResult::End::Zeno: counts.add("zeno"); break;
        case ExecutionResult::End::Unsupported: counts.add("unsupported"); break;
        default: break;
      }
      if (verbose && e == 0) {
        for (const auto& t : r.trace) std::cout << "    " << t << "\n";
        std::cout << "    end: " << to_string(r.end) << " " << r.end_reason << "\n";
      }
      if (verbose && (r.end == ExecutionResult::End::Stuck || r.end == ExecutionResult::End::Unsupported))
        std::cout << "  " << path << ": " << to_string(r.end) << ": " << r.end_reason << "\n";
      for (const auto& v : r.violations) {
        if (!v.robust) {
          counts.add("marginal");
          if (verbose) std::cout << "  MARGINAL " << path << ": " << format_violation(v) << "\n";
          continue;
        }
        counts.add("violations");
        model_violates = true;
        if (!proved) continue;
        const std::string* k = known.find(path);
        if (k) {
          counts.add("known_in_proved");
          std::cout << "KNOWN DISAGREEMENT (" << *k << ") " << path << ": " << format_violation(v) << "\n";
        } else {
          counts.add("violations_in_proved");
          ++unknown_disagreements;
          std::cout << "DISAGREEMENT: pgcd-mc proves " << path << " (" << features << ") but an execution shows\n  "
                    << format_violation(v) << "\n  trace:\n";
          for (const auto& t : r.trace) std::cout << "    " << t << "\n";
        }
        if (!model_disagrees && !found_dir.empty() && !k) {
          const fs::path dst = fs::path(found_dir) / fs::path(path).filename();
          std::ifstream in(path);
          std::ofstream o(dst);
          o << "# pgcd-mc --collisions proves this model (exit 0), but the semantic oracle (tests/oracle) found:\n";
          std::istringstream vs(format_violation(v));
          for (std::string line; std::getline(vs, line);) o << "#   " << line << "\n";
          o << in.rdbuf();
        }
        model_disagrees = true;
      }
    }
    // The runtime property (issue 14): a proved model's eligible runs must be clean.
    bool model_run_disagrees = false;
    // The control (--run-refuted): the same runs of models pgcd-mc refutes, to see that pgcd-run finds what
    // is wrong in this population. Counted apart (control_*), never a disagreement.
    if (verdict_name == "refuted" && run.refuted && !run.exe.empty()) {
      counts.add("control_models");
      bool violating = false;
      for (int e = 0; e < run.seeds; ++e) {
        const std::uint64_t seed = run.first_seed + static_cast<std::uint64_t>(e);
        const RunResult rr = run_sim(run, path, seed, tmp);
        const pgcd::oracle::RunVerdict rv = pgcd::oracle::classify_run(rr.json, rr.rc);
        counts.add("control_runs");
        using C = pgcd::oracle::RunVerdict::Class;
        if (rv.cls == C::Ineligible) counts.add("control_ineligible");
        if (rv.cls == C::Disagreement) {
          counts.add("control_violating_runs");
          violating = true;
        }
        if (verbose)
          std::cout << "CONTROL " << path << " seed " << seed << ": " << to_string(rv.cls)
                    << (rv.disagreements.empty() ? "" : ": " + rv.disagreements.front().line.substr(0, 200)) << "\n";
      }
      if (violating) counts.add("control_violating_models");
    }
    if (proved && !run.exe.empty()) {
      counts.add("run_models");
      std::set<std::string> fingerprints;
      const std::string* k = known.find(path);
      for (int e = 0; e < run.seeds; ++e) {
        const std::uint64_t seed = run.first_seed + static_cast<std::uint64_t>(e);
        const auto run_t0 = std::chrono::steady_clock::now();
        const RunResult rr = run_sim(run, path, seed, tmp);
        counts.add("run_ms", ms_since(run_t0));
        const pgcd::oracle::RunVerdict rv = pgcd::oracle::classify_run(rr.json, rr.rc);
        counts.add("runs");
        using C = pgcd::oracle::RunVerdict::Class;
        if (rv.cls != C::Error && rv.cls != C::InputError) fingerprints.insert(pgcd::oracle::run_fingerprint(rr.json));
        switch (rv.cls) {
          case C::Clean: counts.add("run_clean"); break;
          case C::Disagreement: break;  // below
          case C::Ineligible:
            counts.add("run_ineligible");
            for (const auto& [check, n] : rv.ineligible) counts.add("run_ineligible_" + check);
            break;
          case C::IdleForever: counts.add("run_idle_forever"); break;
          case C::Limit: counts.add("run_limit"); break;
          case C::Undecided: counts.add("run_undecided"); break;
          case C::InputError: counts.add("run_input_error"); break;
          case C::Error: counts.add("run_error"); break;
        }
        if (rv.cls != C::Ineligible && rv.cls != C::InputError && rv.cls != C::Error) counts.add("run_eligible");
        const std::string command = run_command(run, path, seed);
        if (rv.cls == C::InputError || rv.cls == C::Error || rv.cls == C::Limit || rv.cls == C::Undecided)
          std::cout << "RUN " << to_string(rv.cls) << " " << path << " (seed " << seed << ", exit " << rr.rc << "): " << rv.message
                    << "\n";
        if (!rv.before_ineligible.empty()) {
          counts.add("run_before_ineligible");
          std::cout << "RUN NOTE: pgcd-mc proves " << path << "; `" << command << "` leaves an inv/post (";
          for (const auto& [check, n] : rv.ineligible) std::cout << check << " x" << n << " ";
          std::cout << "), and before that shows\n";
          for (const auto& f : rv.before_ineligible) std::cout << "  " << f.kind << ": " << f.line << "\n";
        }
        if (rv.cls != C::Disagreement) continue;
        if (k) {
          counts.add("run_known");
          std::cout << "KNOWN RUN DISAGREEMENT (" << *k << ") " << path << " seed " << seed << ": " << rv.disagreements.front().line
                    << "\n";
          continue;
        }
        counts.add("run_disagreements");
        ++unknown_disagreements;
        std::cout << "RUN DISAGREEMENT: pgcd-mc proves " << path << (features.empty() ? "" : " (" + features + ")")
                  << " but an eligible run\n  " << command
                  << "\n  ends " << rv.status << " (" << rv.message << ") and shows\n";
        for (const auto& f : rv.disagreements) {
          static const std::set<std::string> kinds{"collision", "obstacle", "pre", "annotation", "containment", "deadlock"};
          counts.add("run_dis_" + (kinds.count(f.kind) ? f.kind : std::string("other")));
          std::cout << "  " << f.kind << ": " << f.line << "\n";
        }
        if (!model_run_disagrees && !model_disagrees && !found_dir.empty()) {
          const fs::path dst = fs::path(found_dir) / fs::path(path).filename();
          std::ifstream in(path);
          std::ofstream o(dst);
          o << "# pgcd-mc --collisions proves this model (exit 0), but an eligible pgcd-run run (every motion within its\n"
               "# inv and post; tests/oracle/run_oracle.h) shows, with pgcd-run MODEL --json --keep-going --seed "
            << seed << " --until " << run.until << (run.dt.empty() ? "" : " --dt " + run.dt) << ":\n";
          for (const auto& f : rv.disagreements) {
            std::istringstream vs(f.line);
            for (std::string line; std::getline(vs, line);) o << "#   " << line << "\n";
          }
          o << in.rdbuf();
        }
        model_run_disagrees = true;
      }
      counts.add("run_distinct", static_cast<long>(fingerprints.size()));
      if (model_run_disagrees) counts.add("run_disagreeing_models");
    }
    if (model_run_disagrees) model_disagrees = true;
    if (model_violates) counts.add("violating_models");
    if (model_disagrees) disagreeing.push_back(path);
    if (verbose || m < static_cast<long>(models.size()))
      std::cout << "MODEL " << path << ": pgcd-mc " << verdict_name << ", oracle " << (model_violates ? "violation" : "no violation")
                << " (pgcd-mc " << cli_ms << " ms)\n";
    if (generated && !keep && !model_disagrees) fs::remove(path);
    // Long runs: the counts so far, so that an interrupted run still says what it did.
    if ((m + 1) % 50 == 0) std::cout << "PROGRESS " << counts.line().substr(8) << std::endl;
  }
  fs::remove_all(tmp);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "oracle: " << counts.c["models"] << " models, " << counts.c["executions"] << " executions in " << seconds << " s; "
            << counts.c["proved"] << " proved, " << counts.c["violations_in_proved"] << " violations in proved models ("
            << counts.c["known_in_proved"] << " known bugs), " << counts.c["stuck"] << " stuck executions\n";
  if (!run.exe.empty())
    std::cout << "runtime property: " << counts.c["runs"] << " pgcd-run runs of " << counts.c["run_models"] << " proved models, "
              << counts.c["run_eligible"] << " eligible, " << counts.c["run_ineligible"] << " ineligible, "
              << counts.c["run_disagreements"] << " disagreements (" << counts.c["run_known"] << " known), "
              << counts.c["run_input_error"] << " input errors, " << counts.c["run_error"] << " errors, "
              << counts.c["run_limit"] + counts.c["run_undecided"] << " limits/undecided\n";
  for (const auto& d : disagreeing) std::cout << "disagreeing model: " << d << "\n";
  std::cout << counts.line() << "\n";
  return unknown_disagreements > 0 ? 1 : 0;
}
