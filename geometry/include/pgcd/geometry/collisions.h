// `pgcd-mc --collisions` as a library call: the VCs of a model generated from the combinations of
// its communication check, decided, and summed up. The CLI only formats the report.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/check_result.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/geometry/vc.h"
#include "pgcd/geometry/vc_discharge.h"

namespace pgcd::geometry {

struct CollisionSummary {
  std::size_t vcs = 0, proved = 0, refuted = 0, unknown = 0;
  std::size_t vacuous = 0;  // of the proved: those whose hypotheses are unsatisfiable (SEMANTICS §5)
  // Pairs of footprints proved disjoint by the broad phase, not VCs (CollisionReport::groups lists the
  // bounds that prove them): with the VCs, every pair of every combination's phases is accounted for.
  std::size_t pairs_apart = 0;
  std::size_t pairs_apart_vacuous = 0;  // of those: in groups whose hypotheses are unsatisfiable
  // The model contradicts itself: a vacuous initial state, vacuous combinations. (The expressions
  // without a symbolic form, each making the VCs built from it unknown, are the set's errors.)
  std::vector<std::string> warnings;
  double seconds = 0;  // generation and discharge, wall clock
};

struct CollisionReport {
  VcSet set;
  std::vector<VcResult> results;  // parallel to set.vcs
  std::vector<GroupResult> groups;  // parallel to set.groups: the broad phase's bounds and pairs apart
  CollisionSummary summary;
  DischargeOptions options;       // what the VCs were generated and decided with (eps among them)
};

// `communication` must be complete and ok (the caller stops on a deadlock or an incomplete search).
CollisionReport check_collisions(const frontend::ModelInfo& info, const checker::CheckResult& communication,
                                 const DischargeOptions& options);

// The two footprints of footprint VC `vc` (its a, then its b) placed at its witness state; nullopt without
// a witness or without the shapes. show.h's shape_text prints them.
std::optional<std::array<PlacedShape, 2>> witness_footprints(const CollisionReport& report, std::size_t vc);

// Writes every VC's query (with the report's eps) as SMT-LIB2 to DIR/<id with '/' as '_'>.smt2 (unsat means proved for
// implications and footprint VCs; sat means proved for the satisfiability VCs, which the file's header
// comment says). Returns false and sets `error` when the directory cannot be written.
bool write_smt2(CollisionReport& report, const std::string& dir, std::string* error);

// Writes DIR/<id>.svg for every refuted VC with a witness state (svg.h): for a footprint VC its two
// footprints, otherwise every process's own footprint, at the witness state, with the obstacles. With
// `all`, also DIR/combination-<k>.svg per combination: the post footprints at a state satisfying the
// posts (the witness of its post-sat VC). Returns the number of files written, or -1 and `error`.
int write_svgs(const CollisionReport& report, const std::string& dir, bool all, std::string* error);

}  // namespace pgcd::geometry
