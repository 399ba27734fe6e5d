#include "combinations.h"

#include "pgcd/frontend/printer.h"

namespace pgcd::checker {

namespace {

void put_u16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xFF));
  out.push_back(static_cast<char>(v >> 8));
}

}  // namespace

void combination_key(const Model& m, const State& s, const RoundPlan& plan, std::string& out) {
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& pm = m.procs[p];
    put_u16(out, s.loc[p]);
    if (m.timed) out.push_back(static_cast<char>(plan.starts[p] | (plan.ends[p] << 1)));
    if (s.loc[p] == kTerminated) {
      put_u16(out, s.last[p]);
      continue;
    }
    const Value* slots = s.slots.data() + pm.slot_base;
    for (const auto& a : pm.locs[s.loc[p]].motion_args) encode_value(eval(a, slots), out);
  }
}

Combination make_combination(const Model& m, const State& s) { return make_combination(m, s, plan_round(m, s)); }

Combination make_combination(const Model& m, const State& s, const RoundPlan& plan) {
  Combination combo;
  for (std::size_t p = 0; p < m.procs.size(); ++p) {
    const auto& pm = m.procs[p];
    ComboEntry e;
    e.process = pm.name;
    if (s.loc[p] == kTerminated) {
      // Parked: the process stays where its last motion left it (SEMANTICS §3).
      e.loc.file = pm.cfa.program->file ? pm.cfa.program->file->path : std::string();
      if (s.last[p] != kNoMotion) {
        const CfaLoc& last = pm.cfa.locs[s.last[p]];
        e.loc = last.where;
        e.label = last.label;
      }
    } else {
      const CfaLoc& l = pm.cfa.locs[s.loc[p]];
      e.motion = l.motion;
      e.label = l.label;
      e.loc = l.where;
      e.waiting = l.kind == LocKind::Receive;
      e.starts = plan.starts[p] != 0;
      e.ends = plan.ends[p] != 0;
      const Value* slots = s.slots.data() + pm.slot_base;
      const auto& compiled = pm.locs[s.loc[p]].motion_args;
      for (std::size_t i = 0; i < compiled.size(); ++i) {
        const Value v = eval(compiled[i], slots);
        const std::size_t before = e.args.size();
        flatten_args(v, e.args);
        ArgFrame f;
        f.width = static_cast<std::uint32_t>(e.args.size() - before);
        const bool literal = i < l.motion_args.size() && frontend::is_point_literal(*l.motion_args[i]);
        if (v.kind == Value::Kind::Point && !literal) {
          f.process = v.in_sender_frame() ? m.procs[v.sender_frame - 1u].name : pm.name;
          f.after_round = v.after_round;
        }
        e.arg_frames.push_back(std::move(f));
      }
      e.arg_texts = l.arg_texts;
    }
    combo.push_back(std::move(e));
  }
  return combo;
}

std::string describe_combination(const Combination& c) {
  std::string out;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const ComboEntry& e = c[i];
    if (i) out += " | ";
    if (!e.motion) {
      out += e.process + ": parked";
      if (e.loc.line != 0) out += " after " + (e.label ? *e.label : std::to_string(e.loc.line) + ":" + std::to_string(e.loc.col));
      else out += " (never moved)";
      continue;
    }
    out += e.label ? *e.label + ": " : e.process + ": ";
    out += *e.motion;
    if (!e.args.empty()) {
      out += '(';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string
      out += describe_args(e);
      out += ')';
    }
    out += step_flags_text(e);
  }
  return out;
}

}  // namespace pgcd::checker
