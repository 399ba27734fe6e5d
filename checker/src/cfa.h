// The control-flow automaton of one process (SEMANTICS.md §2-3), built from its AST.
//
// One location per statement that takes a step: a local step (assignment, skip, print, checkpoint), a
// branch (the condition of an if or while), a send, a receive, a motion, an exit, and one End location
// for falling off the end of the program. Blocks and labels produce no location of their own. The edges are
// implicit in the fields: a local step, a send and a motion go to `next`; a branch to `next` (true)
// or `next_false`; a receive case to its `target`; the waiting motion of a receive is a time self-loop
// and exit/End lead to termination (not a location).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/check_result.h"
#include "pgcd/frontend/ast.h"

namespace pgcd::checker {

inline constexpr std::uint32_t kNoLoc = 0xFFFFFFFFu;

enum class LocKind : std::uint8_t { Local, Branch, Send, Receive, Motion, Exit, End };

struct CfaCase {
  const frontend::ReceiveCase* ast = nullptr;
  std::string message;
  std::vector<std::string> params;
  std::uint32_t target = kNoLoc;  // the first location of the case body (or what follows the receive)
};

struct CfaLoc {
  LocKind kind = LocKind::Local;
  const frontend::Stmt* stmt = nullptr;  // null for End
  StmtLocation where;                    // the statement's start (not its label)
  std::string text;                      // one-line statement summary for traces
  std::optional<std::string> label;      // the user's label of the statement

  std::uint32_t next = kNoLoc;        // Local, Send, Motion; Branch: the true target
  std::uint32_t next_false = kNoLoc;  // Branch

  // Local: an assignment `assign_var = assign_value`. With a field target (`p.x = e`) the whole
  // variable is overwritten by an unknown value: assign_value is null.
  std::optional<std::string> assign_var;
  const frontend::Expr* assign_value = nullptr;

  const frontend::Expr* cond = nullptr;  // Branch

  std::string dest;                              // Send: destination process name
  std::string message;                           // Send: label
  std::vector<const frontend::Expr*> payload;    // Send

  std::optional<std::string> sender;  // Receive: only this sender is accepted
  std::vector<CfaCase> cases;         // Receive

  std::string motion;                              // Motion; Receive: the waiting motion
  std::vector<const frontend::Expr*> motion_args;  // Motion; Receive: the waiting motion's arguments
  std::vector<std::string> arg_texts;              // canonical text of motion_args
};

struct Cfa {
  std::string process;
  const frontend::Program* program = nullptr;
  std::vector<CfaLoc> locs;
  std::uint32_t entry = kNoLoc;

  // True for locations at which the process stands at a motion point (SEMANTICS §3).
  static bool is_motion_point(LocKind k) { return k == LocKind::Motion || k == LocKind::Receive; }
};

Cfa build_cfa(std::string process, const frontend::Program& program);

// Every identifier read by `e` (callee names of calls are not variables).
void collect_reads(const frontend::Expr& e, std::vector<std::string>& out);

}  // namespace pgcd::checker
