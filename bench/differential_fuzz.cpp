// differential_fuzz: runs the differential oracle (check_communication vs SPIN on emit_promela's
// model, tests/differential) on many generated program sets and reports every disagreement with its
// seed and programs.
//
//   differential_fuzz [--seeds N] [--first S] [--jobs J] [--batch B] [--data alternate|tracked|abstract|both]
//                     [--keep-going | --stop] [--show SEED] [--mutation-percent P]
//
// Defaults: 10000 seeds from 1, 2 jobs, 8 cases per SPIN run, data semantics alternating by seed.
// --show SEED prints that case's programs and both tools' answers (and keeps SPIN's files).
// Exit status: 0 all agree, 1 some disagreement or error, 2 usage.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "differential_case.h"
#include "pgcd/checker/promela.h"
#include "pgcd/frontend/parser.h"
#include "program_generator.h"
#include "spin_runner.h"

namespace {

using pgcd::checker::DataSemantics;
using namespace pgcd::differential;

struct Args {
  std::uint64_t seeds = 10000;
  std::uint64_t first = 1;
  unsigned jobs = 2;
  std::uint64_t batch = 8;
  std::string data = "alternate";
  bool stop = false;
  std::optional<std::uint64_t> show;
  GeneratorOptions gen;
};

int usage(const std::string& why) {
  std::cerr << "differential_fuzz: " << why
            << "\nusage: differential_fuzz [--seeds N] [--first S] [--jobs J] [--batch B]"
               " [--data alternate|tracked|abstract|both] [--stop] [--show SEED]"
               " [--mutation-percent P]\n";
  return 2;
}

const char* name(DataSemantics d) { return d == DataSemantics::Tracked ? "tracked" : "abstract"; }

std::vector<DataSemantics> semantics_for(const std::string& mode, std::uint64_t seed) {
  if (mode == "tracked") return {DataSemantics::Tracked};
  if (mode == "abstract") return {DataSemantics::Abstract};
  if (mode == "both") return {DataSemantics::Tracked, DataSemantics::Abstract};
  return {seed % 2 == 0 ? DataSemantics::Tracked : DataSemantics::Abstract};
}

int show(std::uint64_t seed, const std::string& mode, const GeneratorOptions& gen) {
  GeneratedCase gc = generate_case(seed, gen);
  std::cout << gc.describe();
  int status = 0;
  for (DataSemantics d : semantics_for(mode == "alternate" ? "both" : mode, seed)) {
    SpinOptions o;
    o.keep_files = true;
    CaseOutcome out = run_differential(gc.programs, d, o);
    std::cout << "==== " << name(d) << " data: "
              << (out.status == CaseOutcome::Status::Agree       ? "agree"
                  : out.status == CaseOutcome::Status::Disagree ? "DISAGREE"
                  : out.status == CaseOutcome::Status::Skipped  ? "skipped"
                                                                 : "ERROR")
              << "\n"
              << describe(out);
    for (const auto& c : out.checker_combos) std::cout << "  checker: " << c << "\n";
    for (const auto& c : out.spin_combos) std::cout << "  SPIN:    " << c << "\n";
    if (out.status == CaseOutcome::Status::Disagree || out.status == CaseOutcome::Status::Error) status = 1;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) return {};
      return argv[++i];
    };
    try {
      if (arg == "--seeds") a.seeds = std::stoull(value());
      else if (arg == "--first") a.first = std::stoull(value());
      else if (arg == "--jobs") a.jobs = static_cast<unsigned>(std::stoul(value()));
      else if (arg == "--batch") a.batch = std::stoull(value());
      else if (arg == "--data") a.data = value();
      else if (arg == "--stop") a.stop = true;
      else if (arg == "--keep-going") a.stop = false;
      else if (arg == "--show") a.show = std::stoull(value());
      else if (arg == "--mutation-percent") a.gen.mutation_percent = std::stoi(value());
      else return usage("unknown option " + arg);
    } catch (const std::exception&) {
      return usage("bad value for " + arg);
    }
  }
  if (a.data != "alternate" && a.data != "tracked" && a.data != "abstract" && a.data != "both") {
    return usage("bad --data " + a.data);
  }
  if (a.jobs == 0 || a.batch == 0) return usage("--jobs and --batch must be positive");
  std::string why;
  if (!spin_available({}, &why)) {
    std::cerr << "differential_fuzz: " << why << "\n";
    return 1;
  }
  if (a.show) return show(*a.show, a.data, a.gen);

  std::atomic<std::uint64_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::uint64_t done = 0, agree = 0, disagree = 0, errors = 0, skipped = 0, deadlocks = 0, zenos = 0, combos = 0;
  double spin_seconds = 0.0, checker_seconds = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  auto worker = [&] {
    while (!stop) {
      const std::uint64_t begin = next.fetch_add(a.batch);
      if (begin >= a.seeds) return;
      const std::uint64_t end = std::min(a.seeds, begin + a.batch);
      std::vector<GeneratedCase> gcs;
      std::vector<DifferentialInput> inputs;
      std::vector<std::size_t> case_of;
      for (std::uint64_t i = begin; i < end; ++i) {
        const std::uint64_t seed = a.first + i;
        gcs.push_back(generate_case(seed, a.gen));
        for (DataSemantics d : semantics_for(a.data, seed)) {
          inputs.push_back({gcs.back().programs, d});
          case_of.push_back(gcs.size() - 1);
        }
      }
      std::vector<CaseOutcome> outcomes = run_differential_batch(inputs);
      std::lock_guard<std::mutex> lock(mu);
      for (std::size_t j = 0; j < outcomes.size(); ++j) {
        const CaseOutcome& o = outcomes[j];
        ++done;
        spin_seconds += o.spin_seconds;
        checker_seconds += o.checker_seconds;
        if (o.status == CaseOutcome::Status::Skipped) {
          ++skipped;
          continue;
        }
        if (o.status == CaseOutcome::Status::Agree) {
          ++agree;
          deadlocks += o.spin_deadlock ? 1 : 0;
          zenos += o.verdict == pgcd::checker::Verdict::Zeno ? 1 : 0;
          combos += o.spin_combos.size();
          continue;
        }
        (o.status == CaseOutcome::Status::Disagree ? disagree : errors) += 1;
        std::cout << "==== " << (o.status == CaseOutcome::Status::Disagree ? "DISAGREEMENT" : "ERROR") << " seed "
                  << gcs[case_of[j]].seed << " (" << name(inputs[j].data) << " data)\n"
                  << gcs[case_of[j]].describe() << describe(o) << std::flush;
        if (a.stop) stop = true;
      }
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_report).count() > 10.0) {
        last_report = now;
        std::cerr << "[" << static_cast<int>(elapsed()) << " s] " << done << " cases, " << disagree
                  << " disagreements, " << errors << " errors\n";
      }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < a.jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  const double wall = elapsed();
  std::cout << "differential_fuzz: " << done << " cases (seeds " << a.first << ".." << a.first + a.seeds - 1 << ", "
            << a.data << " data) in " << wall << " s on " << a.jobs << " jobs, batch " << a.batch << ": " << agree
            << " agree, " << disagree << " disagree, " << errors << " errors, " << skipped
            << " skipped (too big); " << deadlocks << " deadlock, " << zenos
            << " zeno, " << combos << " combinations; per case " << (done ? spin_seconds / static_cast<double>(done) : 0)
            << " s SPIN, " << (done ? checker_seconds / static_cast<double>(done) : 0) << " s checker\n";
  return disagree == 0 && errors == 0 ? 0 : 1;
}
