#include "trace.h"

#include <algorithm>

#include "combinations.h"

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

std::vector<TraceStep> path_to(const Model& m, const Exploration& x, StateId target) {
  std::vector<StateId> ids;
  for (StateId id = target; id != 0; id = x.parents[id].parent) ids.push_back(id);
  std::reverse(ids.begin(), ids.end());
  std::vector<TraceStep> out;
  State before;
  for (StateId id : ids) {
    const ParentLink& link = x.parents[id];
    decode_state(m, x.store.bytes(link.parent), before);
    out.push_back(describe_step(m, before, link.step));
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
