#include "transitions.h"
#include "pgcd/frontend/internal_error.h"

#include <optional>

#include "pgcd/frontend/motion_duration.h"

namespace pgcd::checker {

namespace {

const Value* slots_of(const Model& m, const State& s, std::size_t p) {
  return s.slots.data() + m.procs[p].slot_base;
}

std::uint16_t loc16(std::uint32_t l) { return static_cast<std::uint16_t>(l); }

// A payload as the receiver holds it (SEMANTICS §3): scalars unchanged; a point between processes attached
// at different places keeps the sender's coordinates, marked with the sender (value.h).
Value received(const Model& m, std::size_t sender, std::size_t receiver, Value v) {
  if (v.kind == Value::Kind::Point && !v.in_sender_frame() && m.procs[sender].place != m.procs[receiver].place)
    v.sender_frame = static_cast<std::uint16_t>(sender + 1);
  return v;
}

// Appends to a std::vector<Successor> (the interface of zero_time_steps_of).
struct VectorOut {
  std::vector<Successor>& v;
  Successor& add(const Step& step, const State& s) {
    v.push_back({step, s});
    return v.back();
  }
  std::size_t size() const { return v.size(); }
  Successor& operator[](std::size_t i) { return v[i]; }
};

// The moves of zero_time_steps_of, before the `waited` bits are cleared. `Out` is VectorOut or
// SuccessorBuffer: add(step, s) appends a successor with a copy of s and returns it.
template <class Out>
void zero_time_moves_of(const Model& m, const State& s, std::size_t p, Out& out) {
  const std::uint16_t at = s.loc[p];
  if (at == kTerminated) return;
  const ProcessModel& pm = m.procs[p];
  const MLoc& l = pm.locs[at];
  const auto pid = static_cast<std::uint16_t>(p);
  switch (l.kind) {
    case LocKind::Local: {
      Successor& succ = out.add({StepKind::Local, pid, kNoProcess, 0}, s);
      if (l.assign_slot >= 0)
        succ.state.slots[pm.slot_base + static_cast<std::size_t>(l.assign_slot)] =
            eval(l.assign_value, slots_of(m, s, p));
      succ.state.loc[p] = loc16(l.next);
      return;
    }
    case LocKind::Branch: {
      Truth t = Truth::Unknown;
      if (!l.nondet) t = truth_of(eval(l.cond, slots_of(m, s, p)));
      if (t != Truth::False) {
        out.add({StepKind::Branch, pid, kNoProcess, 0}, s).state.loc[p] = loc16(l.next);
      }
      if (t != Truth::True) {
        out.add({StepKind::Branch, pid, kNoProcess, 1}, s).state.loc[p] = loc16(l.next_false);
      }
      return;
    }
    case LocKind::Exit:
    case LocKind::End: {
      out.add({l.kind == LocKind::Exit ? StepKind::Exit : StepKind::End, pid, kNoProcess, 0}, s).state.loc[p] =
          kTerminated;
      return;
    }
    case LocKind::Send: {
      const auto q = static_cast<std::size_t>(l.dest);
      const std::uint16_t qat = s.loc[q];
      if (qat == kTerminated) return;
      const ProcessModel& qm = m.procs[q];
      const MLoc& r = qm.locs[qat];
      if (r.kind != LocKind::Receive) return;
      if (r.sender != kAnySender && r.sender != static_cast<int>(p)) return;
      for (std::size_t c = 0; c < r.cases.size(); ++c) {
        const MCase& mc = r.cases[c];
        if (mc.message != l.message) continue;
        Successor& succ =
            out.add({StepKind::Send, pid, static_cast<std::uint16_t>(q), static_cast<std::uint16_t>(c)}, s);
        for (std::size_t j = 0; j < mc.param_slots.size(); ++j) {
          if (mc.param_slots[j] < 0) continue;
          succ.state.slots[qm.slot_base + static_cast<std::size_t>(mc.param_slots[j])] =
              j < l.payload.size() ? received(m, p, q, eval(l.payload[j], slots_of(m, s, p))) : Value::unknown();
        }
        succ.state.loc[p] = loc16(l.next);
        succ.state.loc[q] = loc16(mc.target);
      }
      return;
    }
    case LocKind::Receive:
    case LocKind::Motion: return;  // motion points: they move in rounds (a receive also as partner)
  }
}

template <class Out>
void steps_of(const Model& m, const State& s, std::size_t p, Out& out) {
  const std::size_t first = out.size();
  zero_time_moves_of(m, s, p, out);
  // Every zero-time step moves its processes: none of them has waited at where it stands now.
  for (std::size_t k = first; k < out.size(); ++k) {
    out[k].state.waited[p] = 0;
    if (out[k].step.partner != kNoProcess) out[k].state.waited[out[k].step.partner] = 0;
  }
}

}  // namespace

Successor& SuccessorBuffer::add(const Step& step, const State& s) {
  if (n_ == items_.size()) {
    items_.push_back({step, s});
  } else {
    items_[n_].step = step;
    items_[n_].state = s;  // copy-assignment: the state's vectors keep their storage
  }
  return items_[n_++];
}

void zero_time_steps_of(const Model& m, const State& s, std::size_t p, std::vector<Successor>& out) {
  VectorOut o{out};
  steps_of(m, s, p, o);
}

void zero_time_steps(const Model& m, const State& s, std::vector<Successor>& out) {
  VectorOut o{out};
  for (std::size_t p = 0; p < m.procs.size(); ++p) steps_of(m, s, p, o);
}

void zero_time_steps(const Model& m, const State& s, SuccessorBuffer& out) {
  for (std::size_t p = 0; p < m.procs.size(); ++p) steps_of(m, s, p, out);
}

bool round_ready(const Model& m, const State& s) {
  bool someone = false;
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    if (s.loc[p] == kTerminated) continue;
    someone = true;
    if (!Cfa::is_motion_point(m.procs[p].locs[s.loc[p]].kind)) return false;
  }
  return someone;
}

namespace {

// The duration of the motion statement at `at` for process p in state s, or an error text.
std::optional<ExactTime> duration_at(const Model& m, const State& s, std::size_t p, std::uint16_t at,
                                     std::string& error) {
  const ProcessModel& pm = m.procs[p];
  const MLoc& l = pm.locs[at];
  if (!l.timed) return l.duration;
  std::vector<std::optional<double>> args(l.timed->params.size());
  for (const std::size_t i : l.duration_params) {
    if (i >= l.motion_args.size() || i >= args.size()) continue;
    const Value v = eval(l.motion_args[i], slots_of(m, s, p));
    if (v.kind == Value::Kind::Number) args[i] = v.v[0];
    else if (v.kind == Value::Kind::Bool) args[i] = v.boolean ? 1.0 : 0.0;
  }
  const CfaLoc& cl = pm.cfa.locs[at];
  // Only for the error messages: not built on the path of every timed step.
  auto where = [&] { return cl.where.file + ":" + std::to_string(cl.where.line) + ":" + std::to_string(cl.where.col); };
  for (const std::size_t i : l.duration_params) {
    if (i < args.size() && !args[i]) {
      error = "the duration of motion '" + cl.motion + "' at " + where() + " reads its parameter '" +
              l.timed->params[i].name.text + "', whose argument is not known in a reachable state";
      return std::nullopt;
    }
  }
  const auto d = frontend::evaluate_duration(*pm.info, *pm.resolved, *l.timed, args);
  const auto exact = d ? exact_time_of(*d) : std::nullopt;
  if (!exact || exact->is_zero()) {
    error = "the duration of motion '" + cl.motion + "' at " + where() + " is not a positive number that exact time can hold (a fraction of 64-bit integers)" +
            (d ? " (" + std::to_string(*d) + ")" : std::string(" here"));
    return std::nullopt;
  }
  return exact;
}

}  // namespace

RoundPlan plan_round(const Model& m, const State& s) {
  PGCD_CHECK(round_ready(m, s), "a time step from a state that is not ready for one");
  const std::size_t n = m.procs.size();
  RoundPlan plan;
  plan.starts.assign(n, 0);
  plan.ends.assign(n, 0);
  plan.running.assign(n, ExactTime::zero());
  std::optional<ExactTime> shortest;
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint16_t at = s.loc[p];
    if (at == kTerminated) continue;
    if (m.procs[p].locs[at].kind == LocKind::Receive) {
      plan.starts[p] = plan.ends[p] = 1;
      continue;
    }
    if (!m.timed || s.remaining[p].is_zero()) {
      plan.starts[p] = 1;
      const auto d = m.timed ? duration_at(m, s, p, at, plan.error) : std::optional<ExactTime>(ExactTime::one());
      if (!d) return plan;
      plan.running[p] = *d;
    } else {
      plan.running[p] = s.remaining[p];
    }
    if (!shortest || plan.running[p] < *shortest) shortest = plan.running[p];
  }
  if (shortest) plan.length = *shortest;
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint16_t at = s.loc[p];
    if (at != kTerminated && m.procs[p].locs[at].kind == LocKind::Motion) plan.ends[p] = plan.running[p] == plan.length;
  }
  return plan;
}

State round_successor(const Model& m, const State& s, const RoundPlan& plan) {
  State t = s;
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const std::uint16_t at = s.loc[p];
    if (at == kTerminated) continue;
    const MLoc& l = m.procs[p].locs[at];
    t.last[p] = at;
    t.waited[p] = l.kind == LocKind::Receive ? 1 : 0;
    if (l.kind != LocKind::Motion) continue;
    if (plan.ends[p]) {
      t.loc[p] = loc16(l.next);
      t.remaining[p] = ExactTime::zero();
    } else {
      // Positive: the step lasts no longer than any running motion.
      t.remaining[p] = subtract(plan.running[p], plan.length).value_or(ExactTime::zero());
    }
  }
  // The frames may move in the round: the shift of a point received before it is no longer known (value.h).
  for (Value& v : t.slots)
    if (v.in_sender_frame()) v.after_round = true;
  return t;
}

State round_successor(const Model& m, const State& s) { return round_successor(m, s, plan_round(m, s)); }

bool all_terminated(const State& s) {
  for (auto l : s.loc)
    if (l != kTerminated) return false;
  return true;
}

}  // namespace pgcd::checker
