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
                          "witnesses_plausible"}) {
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

CliResult run_cli(const std::string& cli, const std::string& model, double timeout, const fs::path& tmp) {
  CliResult r;
  const fs::path out = tmp / "cli.json";
  const std::string cmd = "timeout " + std::to_string(static_cast<int>(timeout)) + " " + shell_quote(cli) + " --collisions " +
                          shell_quote(model) + " --json -q > " + shell_quote(out.string()) + " 2>/dev/null";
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
                   "  --keep            keep temporary files           --verbose       every execution's log\n";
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
      const std::string text = pgcd::oracle::generate_model(seed, &features);
      path = (gen_dir / ("random-" + std::to_string(seed) + ".pgcdm")).string();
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
    const CliResult verdict = run_cli(cli, path, timeout, tmp);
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
    if (model_violates) counts.add("violating_models");
    if (model_disagrees) disagreeing.push_back(path);
    if (verbose || m < static_cast<long>(models.size()))
      std::cout << "MODEL " << path << ": pgcd-mc " << verdict_name << ", oracle " << (model_violates ? "violation" : "no violation")
                << "\n";
    if (generated && !keep && !model_disagrees) fs::remove(path);
    // Long runs: the counts so far, so that an interrupted run still says what it did.
    if ((m + 1) % 50 == 0) std::cout << "PROGRESS " << counts.line().substr(8) << std::endl;
  }
  fs::remove_all(tmp);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "oracle: " << counts.c["models"] << " models, " << counts.c["executions"] << " executions in " << seconds << " s; "
            << counts.c["proved"] << " proved, " << counts.c["violations_in_proved"] << " violations in proved models ("
            << counts.c["known_in_proved"] << " known bugs), " << counts.c["stuck"] << " stuck executions\n";
  for (const auto& d : disagreeing) std::cout << "disagreeing model: " << d << "\n";
  std::cout << counts.line() << "\n";
  return unknown_disagreements > 0 ? 1 : 0;
}
