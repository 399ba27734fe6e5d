#include "state_origins.h"

namespace pgcd::checker {

namespace {

bool at_local(const Model& m, const State& s, std::size_t p) {
  if (s.loc[p] == kTerminated) return false;
  switch (m.procs[p].locs[s.loc[p]].kind) {
    case LocKind::Local:
    case LocKind::Branch:
    case LocKind::Exit:
    case LocKind::End: return true;
    default: return false;
  }
}

}  // namespace

void StateOrigins::count(const Model& m, const State& s, const Step* steps, std::size_t n_steps,
                         bool proviso_expanded) {
  ++expanded;
  proviso_full += proviso_expanded ? 1 : 0;
  std::size_t locals = 0;
  for (std::size_t p = 0; p < m.procs.size(); ++p) locals += at_local(m, s, p) ? 1 : 0;
  if (locals == 0) ++stable;

  if (n_steps == 0) {
    ++terminal;
    return;
  }
  if (steps[0].kind == StepKind::Round) {
    ++round;
    return;
  }
  bool one_process = true, only_sends = true;
  const std::uint16_t p0 = steps[0].proc, q0 = steps[0].partner;
  for (std::size_t k = 0; k < n_steps; ++k) {
    if (steps[k].proc != p0) one_process = false;
    if (steps[k].kind != StepKind::Send || steps[k].partner != q0) only_sends = false;
  }
  if (only_sends) {
    ++rendezvous;
    return;
  }
  if (!one_process) {
    ++full_mixed;
    full_mixed_steps += n_steps;
    return;
  }
  if (locals > 1) ++local_while_others;
  const MLoc& l = m.procs[p0].locs[s.loc[p0]];
  switch (l.kind) {
    case LocKind::Local: ++local; break;
    case LocKind::Branch: {
      const frontend::Stmt* st = m.procs[p0].cfa.locs[s.loc[p0]].stmt;
      const bool loop = st && st->kind == frontend::StmtKind::While;
      if (n_steps > 1) ++(loop ? branch_loop_nondet : branch_if_nondet);
      else ++(loop ? branch_loop : branch_if);
      break;
    }
    default: ++exit_end; break;
  }
}

}  // namespace pgcd::checker
