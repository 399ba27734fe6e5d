// The runtime property of issue 14: pgcd-run as a second, independent oracle of `pgcd-mc --collisions`.
//
// For a model that pgcd-mc proves, every seeded run of the embedded simulator (`pgcd-run MODEL --json
// --keep-going --seed S --until T`) in which every motion stayed within its own inv and post must show
// no collision, no obstacle hit, no violated pre, annotation or footprint containment, and no deadlock
// (`--collisions` runs the communication check first and proves nothing for a model that can deadlock).
//
// A run in which the simulator's chosen behaviour leaves a motion's inv or post, or a state's range or
// invariant, is *ineligible*: that behaviour is not one the model allows, so the run says nothing about
// pgcd-mc's verdict. Only eligible runs can disagree.
//
// The classifier reads pgcd-run's JSON (cli/src/run_simulator.cpp: status, violations[{time, t, check,
// components, message, state}], undecided, deadlocked) and its exit code (0 clean, 1 violation, deadlock
// or idle forever, 2 input error, 3 a limit or an undecided check). It does not run anything, so a test
// can feed it fabricated runs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pgcd::oracle {

struct RunVerdict {
  enum class Class {
    Clean,         // eligible, nothing wrong, the run ended (all terminated or --until reached)
    Disagreement,  // eligible and a violation (or a deadlock) that a proved model must not have
    Ineligible,    // some motion left its inv or post (or a state its range / invariant): says nothing
    IdleForever,   // eligible, every process left waits in a receive nothing serves (pgcd-mc only warns)
    Limit,         // eligible, pgcd-run hit a limit (--max-steps, a zero-time cycle)
    Undecided,     // eligible, clean, but some monitor check had no exact answer (exit 3)
    InputError,    // pgcd-run cannot run the model (exit 2)
    Error,         // no JSON, a crash, or the time bound of the run (timeout)
  };
  Class cls = Class::Error;
  std::string status;  // pgcd-run's status ("completed", "until-reached", "violation", "deadlock", ...)
  // Why the run is ineligible: the checks "inv", "post", "invariant" and how many violations of each.
  std::map<std::string, int> ineligible;
  // Eligible runs: one line per violation that disagrees ("collision", "obstacle", "pre", "annotation",
  // "containment", "deadlock", or another check name pgcd-run may add), with its time and message.
  struct Finding {
    std::string kind;
    std::string line;
  };
  std::vector<Finding> disagreements;
  // Ineligible runs: what would disagree and happened strictly before the first inv/post violation (the
  // run up to then stayed within every inv and post). Not a disagreement (the simulator's behaviour is
  // already on its way out of the model), but worth a look: it is reported, never counted as one.
  std::vector<Finding> before_ineligible;
  bool deadlock = false;
  bool undecided = false;
  std::string message;  // pgcd-run's one line on how the run ended, or what went wrong reading it
};

const char* to_string(RunVerdict::Class c);

// The kind of a pgcd-run violation for the counts: its check, except a collision with an obstacle is
// "obstacle".
std::string violation_kind(const nlohmann::json& violation);

// Classifies one run from its JSON and pgcd-run's exit code (124: the time bound of `timeout`).
RunVerdict classify_run(const nlohmann::json& run, int exit_code);

// A short fingerprint of a run (its events and violations), to count how many of a model's seeds gave
// different runs.
std::string run_fingerprint(const nlohmann::json& run);

}  // namespace pgcd::oracle
