// The zero-time paths of one program between its motion points (SEMANTICS §5, items 4 and 5): which
// motion points a process can reach next after a motion, or first from its entry, and the branch
// conditions along each path. The verification conditions use them for "post implies the next
// annotation" and "the initial state satisfies the first annotations".
#pragma once

#include <optional>
#include <set>
#include <tuple>
#include <string>
#include <vector>

#include "pgcd/checker/check_result.h"
#include "pgcd/frontend/ast.h"

namespace pgcd::checker {

// A branch taken on the way: `cond` evaluated to `value`. Conditions that a later assignment on the same
// path could change are left out (so the list only ever weakens what is known about the path).
struct PathCondition {
  const frontend::Expr* cond = nullptr;
  bool value = true;
};

// One motion point reached by zero-time steps, or the end of the program (`terminates`).
struct MotionTarget {
  bool terminates = false;
  StmtLocation loc;                   // the motion or receive statement (unset when terminating)
  std::optional<std::string> label;   // its user label
  std::string motion;                 // the motion (a receive's waiting motion)
  std::vector<PathCondition> conditions;
  bool receives = false;              // the path starts by receiving a message at the origin receive
  std::vector<StmtLocation> through;  // receives on the way that took a message before any round
};

// The receives of one process that may take a message before any round of their waiting motion, as the
// communication check found them (CheckResult::receives_before_round): (the receive statement's line
// and column, the index of the case taken). A path that reaches such a receive also goes on through that case in zero
// time. Empty: every path stops at the first motion point.
using ReceivesBeforeRound = std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>>;
ReceivesBeforeRound receives_before_round(const CheckResult& result, const std::string& process);

// The motion statement of `program` at `loc` (a motion or receive statement), with its motion name and
// argument expressions; nullopt when there is none at that location.
struct MotionStatement {
  std::string motion;
  std::vector<const frontend::Expr*> args;
  std::optional<std::string> label;
  bool is_receive = false;
};
std::optional<MotionStatement> motion_statement(const frontend::Program& program, const StmtLocation& loc);

// The motion points reachable after one round of the motion at `from`: for a motion statement, every
// point reachable from its successor; for a receive (its waiting motion ran), the receive itself and
// every point reachable through one of its cases. A path that reaches a receive in `before_round` yields
// it and also goes on through the listed cases. Zero-time cycles are cut (they are Zeno cycles, which
// the communication check reports). Literal `true`/`false` conditions prune their dead branch.
std::vector<MotionTarget> next_motion_points(const frontend::Program& program, const StmtLocation& from,
                                             const ReceivesBeforeRound& before_round = {});

// The motion points reachable from the program's entry.
std::vector<MotionTarget> first_motion_points(const frontend::Program& program,
                                              const ReceivesBeforeRound& before_round = {});

}  // namespace pgcd::checker
