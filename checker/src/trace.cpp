#include "trace.h"
#include "pgcd/frontend/internal_error.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>

#include "combinations.h"
#include "local_chains.h"
#include "por.h"
#include "transitions.h"

namespace pgcd::checker {

namespace {

std::string at(const StmtLocation& l) {
  return l.file + ":" + std::to_string(l.line) + ":" + std::to_string(l.col);
}

}  // namespace

TraceStep describe_step(const Model& m, const State& before, const Step& step) {
  TraceStep t;
  t.kind = step.kind;
  if (step.kind == StepKind::Round) {
    t.motions = make_combination(m, before);
    t.text = "round: " + describe_combination(t.motions);
    return t;
  }
  const ProcessModel& pm = m.procs[step.proc];
  const CfaLoc& l = pm.cfa.locs[before.loc[step.proc]];
  t.process = pm.name;
  t.loc = l.where;
  t.text = l.text;
  switch (step.kind) {
    case StepKind::Branch: t.text += step.choice == 0 ? " -> true" : " -> false"; break;
    case StepKind::Send: {
      const ProcessModel& qm = m.procs[step.partner];
      const CfaLoc& r = qm.cfa.locs[before.loc[step.partner]];
      t.partner = qm.name;
      t.message = l.message;
      t.text += " -> " + qm.name + " " + r.text + " at " + std::to_string(r.where.line) + ":" +
                std::to_string(r.where.col);
      break;
    }
    default: break;
  }
  return t;
}

namespace {

// The successor of `from` stored as `to`: its step and state (a `hint` step is preferred).
void step_to(const Model& m, const Exploration& x, const PartialOrder* por, const State& from, StateId to,
             const Step* hint, Step& step, State& after) {
  std::vector<Successor> succs;
  std::string bytes;
  auto pick = [&](bool hinted_only) {
    for (const auto& sc : succs) {
      if (hinted_only && !(sc.step == *hint)) continue;
      bytes.clear();
      encode_state(m, sc.state, bytes);
      if (x.store.matches(to, bytes)) {
        step = sc.step;
        after = sc.state;
        return true;
      }
    }
    return false;
  };
  if (por) {
    por->ample_steps(from, succs);
    if ((hint && pick(true)) || pick(false)) return;
    succs.clear();
  }
  zero_time_steps(m, from, succs);
  if ((hint && pick(true)) || pick(false)) return;
  if (succs.empty() && round_ready(m, from)) {
    succs.push_back({Step{StepKind::Round, kNoProcess, kNoProcess, 0}, round_successor(m, from)});
    if (pick(false)) return;
  }
  internal_error("trace replay: no successor matches the stored state", __FILE__, __LINE__);
}

// With merged chains (local_chains.h): the merged transition of merged_edges(`set`) from the stored
// state `from` to the stored state `to`, each of its steps appended to `out` with the state it is taken
// from; `after` receives the state reached.
void merged_step_to(const Model& m, const Exploration& x, const PartialOrder& por, const State& from, StateId to,
                    EdgeSet set, std::vector<std::pair<State, Step>>& out, State& after) {
  std::vector<ChainSuccessor> chains;
  merged_edges(m, por, from, set, chains);
  std::string bytes;
  for (const auto& ch : chains) {
    bytes.clear();
    encode_state(m, ch.state, bytes);
    if (!x.store.matches(to, bytes)) continue;
    State cur = from;
    std::vector<Successor> succs;
    for (const Step& step : ch.steps) {
      out.emplace_back(cur, step);
      if (step.kind == StepKind::Round) {
        cur = round_successor(m, cur);
        continue;
      }
      succs.clear();
      zero_time_steps_of(m, cur, step.proc, succs);
      const auto it = std::find_if(succs.begin(), succs.end(), [&](const Successor& sc) { return sc.step == step; });
      if (it == succs.end()) internal_error("trace replay: a merged step is not enabled", __FILE__, __LINE__);
      cur = std::move(it->state);
    }
    after = std::move(cur);
    return;
  }
  internal_error("trace replay: no merged transition matches the stored state", __FILE__, __LINE__);
}

// The steps from the stored state `from` to the stored state `to` (one, or a merged transition's).
void steps_to(const Model& m, const Exploration& x, const PartialOrder* por, const State& from, StateId to,
              const Step* hint, std::vector<std::pair<State, Step>>& out, State& after) {
  out.clear();
  if (x.merged && por) {
    merged_step_to(m, x, *por, from, to, EdgeSet::Ample, out, after);
    return;
  }
  Step step;
  step_to(m, x, por, from, to, hint, step, after);
  out.emplace_back(from, step);
}

}  // namespace

std::vector<TraceStep> path_to(const Model& m, const Exploration& x, StateId target, State* end,
                               ExactTime* end_time) {
  std::vector<StateId> ids;
  for (StateId id = target; id != 0; id = x.parents.parent_of(id)) ids.push_back(id);
  std::reverse(ids.begin(), ids.end());
  std::optional<PartialOrder> por;
  if (x.reduced) por.emplace(m);
  std::vector<TraceStep> out;
  State s = initial_state(m), next;
  std::vector<std::pair<State, Step>> steps;
  ExactTime now = ExactTime::zero();
  for (StateId id : ids) {
    steps_to(m, x, por ? &*por : nullptr, s, id, nullptr, steps, next);
    for (const auto& [before, step] : steps) {
      out.push_back(describe_step(m, before, step));
      out.back().time = to_text(now);
      if (step.kind == StepKind::Round) now = add(now, plan_round(m, before).length).value_or(now);
    }
    s = std::move(next);
  }
  if (end) *end = std::move(s);
  if (end_time) *end_time = now;
  return out;
}

std::vector<TraceStep> lasso_cycle(const Model& m, const Exploration& x, const Lasso& lasso, const State& entry,
                                   const ExactTime& time) {
  std::vector<TraceStep> out;
  State s = entry, next;
  std::optional<PartialOrder> por;
  if (x.merged) por.emplace(m);
  std::vector<std::pair<State, Step>> steps;
  for (std::size_t i = 0; i < lasso.cycle.size(); ++i) {
    const StateId to = i + 1 < lasso.cycle.size() ? lasso.cycle[i + 1].first : lasso.entry;
    const Step hint = lasso.cycle[i].second;
    // Zeno cycles use every zero-time step (find_zeno), not only the ample sets; with merged chains,
    // the merged transitions that begin with them (merged_edges, EdgeSet::AllZeroTime).
    steps.clear();
    if (por) {
      merged_step_to(m, x, *por, s, to, EdgeSet::AllZeroTime, steps, next);
    } else {
      Step step;
      step_to(m, x, nullptr, s, to, hint.proc == kNoProcess ? nullptr : &hint, step, next);
      steps.emplace_back(s, step);
    }
    for (const auto& [before, step] : steps) {
      out.push_back(describe_step(m, before, step));
      out.back().time = to_text(time);
    }
    s = std::move(next);
  }
  return out;
}

std::vector<ProcessStatus> describe_state(const Model& m, const State& s) {
  std::vector<ProcessStatus> out;
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const ProcessModel& pm = m.procs[p];
    ProcessStatus ps;
    ps.process = pm.name;
    if (s.loc[p] == kTerminated) {
      ps.status = "terminated";
      ps.text = "terminated";
      ps.loc.file = pm.cfa.program->file ? pm.cfa.program->file->path : std::string();
      if (s.last[p] != kNoMotion) {
        ps.loc = pm.cfa.locs[s.last[p]].where;
        ps.detail = "parked after " + pm.cfa.locs[s.last[p]].text;
      } else {
        ps.detail = "parked, never moved";
      }
      out.push_back(std::move(ps));
      continue;
    }
    const CfaLoc& l = pm.cfa.locs[s.loc[p]];
    ps.loc = l.where;
    ps.text = l.text;
    switch (l.kind) {
      case LocKind::Send: {
        ps.status = "send-blocked";
        const auto q = static_cast<std::size_t>(pm.locs[s.loc[p]].dest);
        const ProcessModel& qm = m.procs[q];
        if (s.loc[q] == kTerminated) {
          ps.detail = qm.name + " has terminated";
          break;
        }
        const CfaLoc& r = qm.cfa.locs[s.loc[q]];
        const MLoc& mr = qm.locs[s.loc[q]];
        if (r.kind == LocKind::Receive) {
          if (mr.sender != kAnySender && mr.sender != static_cast<int>(p)) {
            ps.detail = qm.name + "'s receive at " + at(r.where) + " accepts only messages from " +
                        r.sender.value_or("?");
          } else {
            ps.detail = qm.name + "'s receive at " + at(r.where) + " has no case '" + l.message + "'";
          }
        } else if (r.kind == LocKind::Motion) {
          ps.detail = qm.name + " is in a motion (" + r.text + " at " + at(r.where) +
                      "), not waiting in a receive";
        } else {
          ps.detail = qm.name + " is not waiting in a receive (it is at " + r.text + ", " + at(r.where) + ")";
        }
        break;
      }
      case LocKind::Receive:
        ps.status = "receiving";
        ps.detail = "waits for a message";
        break;
      case LocKind::Motion:
        ps.status = "in-motion";
        ps.detail = "ready to move, but no round can start while a process is blocked";
        break;
      default:
        ps.status = "ready";
        ps.detail = "can take a step";
        break;
    }
    out.push_back(std::move(ps));
  }
  return out;
}

}  // namespace pgcd::checker
