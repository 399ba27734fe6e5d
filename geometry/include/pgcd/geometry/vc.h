// The verification conditions of SEMANTICS §5, generated from a model and the motion-primitive
// combinations of the communication check. Every VC is a question to one solver context: a
// logical one ("the hypothesis implies the goal", "the hypothesis is satisfiable") or a footprint one
// ("under the hypothesis, shapes a and b are disjoint", "a lies inside b").
//
// State variables. "P.v" is P's state in the phase the VC speaks of (before the motion for pre VCs,
// during it for inv, after it for post); "P.v@start" is the state at which the round started. In the
// inv and post phases the variables that no motion of the combination modifies are the start values
// themselves, so the annotations constrain them directly; the modified ones are related to the start
// only through the motion's inv or post (the frame rule, §5 item 2: the annotation is weakened by
// `modifies`). The start state satisfies the annotations and the invariants; the preconditions are goals
// of the pre phase only (assuming them would make a round with a false precondition vacuous).
// Unconnected inputs may change during a round; a connected input is its source state's variable.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/check_result.h"
#include "pgcd/checker/motion_paths.h"
#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/symbolic.h"
#include "pgcd/solver/formula.h"

namespace pgcd::geometry {

enum class VcKind {
  Abstraction,      // own footprint inside the abstract one, under the process's invariant
  Precondition,     // annotations imply the motion's precondition
  PreContainment,   // own footprint inside the pre footprint
  PreCollision,     // pre footprints disjoint (pairs of processes, process and obstacle)
  InvSat,           // frame, invariants and the motions' invs are satisfiable together
  InvContainment,
  InvCollision,
  PostSat,
  PostImpliesNext,  // after the round, the annotation of the next motion point holds
  PostContainment,
  PostCollision,
  Initial,          // the initial state satisfies the first annotations
};
const char* vc_kind_name(VcKind kind);  // "abstraction", "precondition", "pre-containment", ...

enum class VcShape { Implication, Satisfiable, Disjoint, Contained };
VcShape vc_shape(VcKind kind);

struct Vc {
  std::string id;     // stable across runs: "c3/pre-collision/Arm/Carrier"
  std::string title;  // "no collision in pre: Arm vs Carrier at (A4: RetractArm, B2: Idle, C1: Idle)"
  VcKind kind = VcKind::Precondition;
  std::size_t combination = 0;  // index in VcSet::combinations; unused for Abstraction and Initial
  solver::FormulaId hypothesis = -1;
  solver::FormulaId goal = -1;  // Implication: the goal (equalities relaxed by eps when solved);
                                // Satisfiable: unused (the hypothesis must be satisfiable)
  // Disjoint: a and b must not share a point (touching allowed when `touching`); Contained: a inside b.
  std::optional<SymShape> a, b;
  std::string first, second;    // the components whose footprints a and b are
  std::string a_role, b_role;   // which footprints: "inv footprint of MoveCart", "own footprint", "obstacle"
  bool touching = false;
  // The footprint point (three free variables) and the membership formulas of a and b in it (-1 for
  // a hull): the witness search and the sampling check of collisions and containments use them.
  SymPoint point;
  solver::FormulaId in_a = -1, in_b = -1;
  // Initial and PostImpliesNext: the branches that the path to the target takes in first's program. The
  // hypothesis assumes those that read only physical state; the witness re-check judges all of them.
  std::vector<checker::PathCondition> path;
  std::string note;             // a one-line remark (e.g. why a term is unconstrained)
  // The index in VcSet::vcs of a VC that is this one up to the names of the process's variables (the
  // abstraction VC of another process of the same type with the same parameters and no inputs): its
  // proof is this VC's proof, so the discharge decides it first and copies a proof. Anything else (a
  // refutation, unknown) is decided again here, so that a witness is always this VC's own.
  std::optional<std::size_t> same_as;
  // Non-empty: the VC could not be built (an expression without a symbolic form, a missing footprint).
  // It is reported unknown with this reason, never skipped (SEMANTICS §5): one of VcSet::errors on one
  // line (frontend::located_message), so that the reason names the place in the model.
  std::string error;
};

// The collision VCs of one phase of one combination, kept as a group rather than one VC per pair: every
// process's footprint must be disjoint from every other's and from every obstacle (obstacles are not
// paired with each other). The broad phase (broad_phase.h) bounds each member once under the hypothesis
// and proves the pairs whose bounds are apart together; only the other pairs become VCs (their ids and
// titles are those a pair VC always had: "c3/inv-collision/C1/C2"). So the cost of a combination is
// linear in its members plus the pairs whose bounds meet, not in all pairs.
struct FootprintGroup {
  struct Member {
    std::string name;                 // a process, or an obstacle
    std::string role;                 // "inv footprint of MoveCart", "own footprint", "obstacle"
    std::optional<SymShape> shape;    // nullopt: not built (error says why)
    solver::FormulaId in = -1;        // membership at VcSet::point (-1: a hull, or no shape)
    std::string error;                // why its footprint could not be built (its pairs are unknown)
    bool obstacle = false;
  };
  std::size_t combination = 0;
  VcKind kind = VcKind::PreCollision;  // PreCollision, InvCollision or PostCollision
  solver::FormulaId hypothesis = -1;
  std::string error;                   // why the hypothesis could not be built (every pair is unknown)
  std::vector<Member> members;         // the processes in the combination's order, then the obstacles
  std::vector<std::pair<std::size_t, std::size_t>> touching;  // member pairs (i < j) that may touch
  std::size_t position = 0;            // the pairs' VCs go before set.vcs[position] (generation order)

  bool pairs(std::size_t i, std::size_t j) const { return i != j && !(members[i].obstacle && members[j].obstacle); }
  std::size_t pair_count() const;
};

// All VCs of one model. The solver context is shared by every VC; it is complete once generate_vcs
// returns, so the VCs can be decided in parallel (reading it only).
struct VcSet {
  std::unique_ptr<solver::Context> ctx;
  std::unique_ptr<SymbolicModel> model;
  std::vector<checker::Combination> combinations;  // in the communication check's discovery order
  std::vector<Vc> vcs;
  std::vector<FootprintGroup> groups;  // the collision pairs, in generation order (see FootprintGroup)
  SymPoint point;                      // the footprint point of every footprint VC (three free variables)
  std::vector<std::pair<std::string, SymShape>> obstacles;  // by name, in the model's order
  std::vector<std::pair<std::string, SymShape>> own_footprints;  // per process, in the model's order
  // Why VCs could not be built, each once: an expression without a symbolic form at its file, line and
  // column, or a step the generator does not handle at its program statement (no place when there is
  // none, e.g. a footprint that is not written). Reported as diagnostics: frontend::format_diagnostic.
  std::vector<frontend::Diagnostic> errors;
  // Variables (indices into ctx->variables()) that stand for motion arguments the checker does not know.
  // They over-approximate: a VC true for all their values is proved, but a witness that picks their
  // values (a collision, or a satisfying state of a satisfiability VC) may not exist for the real ones.
  std::vector<int> unknown_values;
  // The hypotheses of each combination's pre phase (parallel to combinations) and of the initial state
  // (-1 when there is none): a vacuous one means the model contradicts itself there.
  std::vector<solver::FormulaId> combination_hypotheses;
  solver::FormulaId initial_hypothesis = -1;
};

// Generates every VC of SEMANTICS §5, each once, in a stable order: abstraction VCs, the initial-state
// VCs, then per combination (discovery order) pre, inv, post; the collision pairs of each phase are a
// FootprintGroup, whose pairs separate_groups (vc_discharge.h) proves apart or makes VCs of, in their
// place in that order. `info` and the programs must outlive the set.
// `eps` is the equality tolerance: equalities of annotations mean |a - b| <= eps also where they are
// assumed (SEMANTICS §5).
VcSet generate_vcs(const frontend::ModelInfo& info, const checker::CheckResult& communication, double eps);

// The VC of the pair (i, j) of `group` (i < j, group.pairs(i, j)), as generation builds every VC: the
// id, the title, the shapes and membership formulas, or the error that makes it unknown.
Vc pair_vc(const VcSet& set, const FootprintGroup& group, std::size_t i, std::size_t j);

// A one-line description of a combination: "(A4: RetractArm, B2: Idle, C1: Idle)".
std::string describe(const checker::Combination& c);

}  // namespace pgcd::geometry
