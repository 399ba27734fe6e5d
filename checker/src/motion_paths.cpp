#include "pgcd/checker/motion_paths.h"

#include <algorithm>
#include <set>

#include "cfa.h"

namespace pgcd::checker {

namespace {

std::optional<std::uint32_t> find_loc(const Cfa& cfa, const StmtLocation& where) {
  for (std::uint32_t i = 0; i < cfa.locs.size(); ++i) {
    const CfaLoc& l = cfa.locs[i];
    if (Cfa::is_motion_point(l.kind) && l.where.line == where.line && l.where.col == where.col) return i;
  }
  return std::nullopt;
}

// Depth-first over zero-time locations; `on_path` cuts cycles, `assigned` drops conditions that an
// assignment after them may have invalidated.
class PathWalker {
 public:
  PathWalker(const Cfa& cfa, const ReceivesBeforeRound& before_round) : cfa_(cfa), before_round_(before_round) {}

  void walk(std::uint32_t at, std::vector<PathCondition> conds, bool receives, std::vector<MotionTarget>& out) {
    std::set<std::uint32_t> on_path;
    walk(at, conds, receives, on_path, out);
  }

 private:
  void walk(std::uint32_t at, std::vector<PathCondition>& conds, bool receives, std::set<std::uint32_t>& on_path,
            std::vector<MotionTarget>& out) {
    if (at == kNoLoc) {
      finish_terminating(conds, receives, out);
      return;
    }
    const CfaLoc& l = cfa_.locs[at];
    if (Cfa::is_motion_point(l.kind)) {
      MotionTarget t;
      t.loc = l.where;
      t.label = l.label;
      t.motion = l.motion;
      t.conditions = conds;
      t.receives = receives;
      t.through = through_;
      out.push_back(std::move(t));
      if (l.kind == LocKind::Receive) through_receive(at, conds, receives, on_path, out);
      return;
    }
    if (l.kind == LocKind::Exit || l.kind == LocKind::End) {
      finish_terminating(conds, receives, out);
      return;
    }
    if (!on_path.insert(at).second) return;  // a zero-time cycle
    switch (l.kind) {
      case LocKind::Branch: {
        const bool literal = l.cond && l.cond->kind == frontend::ExprKind::Bool;
        for (const bool value : {true, false}) {
          if (literal && l.cond->boolean != value) continue;
          conds.push_back(PathCondition{l.cond, value});
          walk(value ? l.next : l.next_false, conds, receives, on_path, out);
          conds.pop_back();
        }
        break;
      }
      case LocKind::Local: {
        if (l.assign_var) {
          // The conditions taken so far may read the variable assigned here: forget them.
          std::vector<PathCondition> kept = not_reading(conds, {*l.assign_var});
          walk(l.next, kept, receives, on_path, out);
        } else {
          walk(l.next, conds, receives, on_path, out);
        }
        break;
      }
      default: walk(l.next, conds, receives, on_path, out); break;  // Send
    }
    on_path.erase(at);
  }

  // The conditions of `conds` that read none of `vars` (those a step overwrites).
  static std::vector<PathCondition> not_reading(const std::vector<PathCondition>& conds,
                                                const std::vector<std::string>& vars) {
    std::vector<PathCondition> kept;
    for (const PathCondition& c : conds) {
      std::vector<std::string> reads;
      collect_reads(*c.cond, reads);
      const bool overwritten = std::any_of(vars.begin(), vars.end(), [&](const std::string& v) {
        return std::find(reads.begin(), reads.end(), v) != reads.end();
      });
      if (!overwritten) kept.push_back(c);
    }
    return kept;
  }

  // The cases of the receive at `at` that may fire before any round, each with the conditions that do
  // not read the variables it binds.
  void through_receive(std::uint32_t at, const std::vector<PathCondition>& conds, bool receives,
                       std::set<std::uint32_t>& on_path, std::vector<MotionTarget>& out) {
    const CfaLoc& l = cfa_.locs[at];
    if (on_path.count(at)) return;  // a zero-time cycle through this receive
    bool any = false;
    for (std::uint32_t c = 0; c < l.cases.size(); ++c) any = any || before_round_.count({l.where.line, l.where.col, c});
    if (!any) return;
    on_path.insert(at);
    through_.push_back(l.where);
    for (std::uint32_t c = 0; c < l.cases.size(); ++c) {
      if (!before_round_.count({l.where.line, l.where.col, c})) continue;
      std::vector<PathCondition> kept = not_reading(conds, l.cases[c].params);
      walk(l.cases[c].target, kept, receives, on_path, out);
    }
    through_.pop_back();
    on_path.erase(at);
  }

  void finish_terminating(const std::vector<PathCondition>& conds, bool receives, std::vector<MotionTarget>& out) {
    MotionTarget t;
    t.terminates = true;
    t.conditions = conds;
    t.receives = receives;
    t.through = through_;
    out.push_back(std::move(t));
  }

  const Cfa& cfa_;
  const ReceivesBeforeRound& before_round_;
  std::vector<StmtLocation> through_;  // the receives passed before any round on the current path
};

}  // namespace

std::optional<MotionStatement> motion_statement(const frontend::Program& program, const StmtLocation& loc) {
  const Cfa cfa = build_cfa("", program);
  const auto at = find_loc(cfa, loc);
  if (!at) return std::nullopt;
  const CfaLoc& l = cfa.locs[*at];
  return MotionStatement{l.motion, l.motion_args, l.label, l.kind == LocKind::Receive};
}

ReceivesBeforeRound receives_before_round(const CheckResult& result, const std::string& process) {
  ReceivesBeforeRound out;
  for (const auto& [p, where, c] : result.receives_before_round)
    if (p == process) out.emplace(where.line, where.col, c);
  return out;
}

std::vector<MotionTarget> next_motion_points(const frontend::Program& program, const StmtLocation& from,
                                             const ReceivesBeforeRound& before_round) {
  const Cfa cfa = build_cfa("", program);
  std::vector<MotionTarget> out;
  const auto at = find_loc(cfa, from);
  if (!at) return out;
  const CfaLoc& l = cfa.locs[*at];
  PathWalker walker(cfa, before_round);
  if (l.kind == LocKind::Motion) {
    walker.walk(l.next, {}, false, out);
    return out;
  }
  // A receive whose waiting motion ran: it may wait again, or take a message.
  MotionTarget again;
  again.loc = l.where;
  again.label = l.label;
  again.motion = l.motion;
  out.push_back(std::move(again));
  for (const CfaCase& c : l.cases) walker.walk(c.target, {}, true, out);
  return out;
}

std::vector<MotionTarget> first_motion_points(const frontend::Program& program,
                                              const ReceivesBeforeRound& before_round) {
  const Cfa cfa = build_cfa("", program);
  std::vector<MotionTarget> out;
  PathWalker walker(cfa, before_round);
  walker.walk(cfa.entry, {}, false, out);
  return out;
}

}  // namespace pgcd::checker
