#include "local_chains.h"

#include <algorithm>
#include <utility>

namespace pgcd::checker {

namespace {

struct Walker {
  const Model& m;
  const PartialOrder& por;
  std::vector<ChainSuccessor>& out;
  std::vector<Step> steps;
  std::vector<std::uint16_t> froms;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> visited;  // (process, location) on the path

  // `s` is reached by `steps` (non-empty) and has not been judged yet.
  void reach(State s) {
    const std::size_t p = por.local_process(s);
    const std::pair<std::uint16_t, std::uint16_t> at{static_cast<std::uint16_t>(p),
                                                     p < m.procs.size() ? s.loc[p] : std::uint16_t{0}};
    if (p == m.procs.size() || std::find(visited.begin(), visited.end(), at) != visited.end()) {
      out.push_back({steps, froms, std::move(s)});
      return;
    }
    walk(s, p);
  }

  // Follows every step of process p (the Local kind ample set of s).
  void walk(const State& s, std::size_t p) {
    visited.push_back({static_cast<std::uint16_t>(p), s.loc[p]});
    std::vector<Successor> succs;
    zero_time_steps_of(m, s, p, succs);
    for (auto& sc : succs) {
      steps.push_back(sc.step);
      froms.push_back(s.loc[p]);
      reach(std::move(sc.state));
      steps.pop_back();
      froms.pop_back();
    }
    visited.pop_back();
  }
};

}  // namespace

bool merged_successors(const Model& m, const PartialOrder& por, const State& s, std::vector<ChainSuccessor>& out) {
  const std::size_t p = por.local_process(s);
  if (p == m.procs.size()) return false;
  Walker w{m, por, out, {}, {}, {}};
  w.walk(s, p);
  return true;
}

void extend_chain(const Model& m, const PartialOrder& por, const Step& first, std::uint16_t first_from, State t,
                  std::vector<ChainSuccessor>& out) {
  Walker w{m, por, out, {first}, {first_from}, {}};
  w.reach(std::move(t));
}

void merged_edges(const Model& m, const PartialOrder& por, const State& s, EdgeSet set,
                  std::vector<ChainSuccessor>& out) {
  if (merged_successors(m, por, s, out)) return;
  std::vector<Successor> succs;
  if (set == EdgeSet::Ample) por.ample_steps(s, succs);
  else zero_time_steps(m, s, succs);
  for (auto& sc : succs)
    extend_chain(m, por, sc.step, sc.step.proc < m.procs.size() ? s.loc[sc.step.proc] : std::uint16_t{0},
                 std::move(sc.state), out);
  if (set == EdgeSet::Ample && succs.empty() && round_ready(m, s)) {
    const RoundPlan plan = plan_round(m, s);
    if (!plan.error.empty()) return;
    extend_chain(m, por, Step{StepKind::Round, kNoProcess, kNoProcess, 0}, 0, round_successor(m, s, plan), out);
  }
}

}  // namespace pgcd::checker
