// explorer_states: where the explorer's stored states come from (issue 16), on programs given as
// `NAME=FILE` like `pgcd-mc --deadlock`. Runs the explorer (checker/src/explorer.h) directly and prints
// its StateOrigins counters (checker/src/state_origins.h) as one JSON object per configuration.
//
//   explorer_states [--no-por] [--no-merge] [--proviso] [--abstract-data] NAME=FILE...
//
// --proviso turns on the explorer's BFS cycle proviso (not used by pgcd-mc, see por.h) to count how
// often it expands a state fully (it runs without merged chains); --no-merge: POR without merging the
// chains of local steps (local_chains.h), as pgcd-mc did before. Exit status: 0, or 2 on a usage or input error.
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "explorer.h"
#include "model.h"
#include "pgcd/frontend/parser.h"

namespace {

using namespace pgcd;

int usage() {
  std::cerr << "usage: explorer_states [--no-por] [--no-merge] [--proviso] [--abstract-data] NAME=FILE...\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool por = true, proviso = false, merge = true;
  checker::DataSemantics data = checker::DataSemantics::Tracked;
  std::deque<frontend::Program> programs;
  checker::SystemSpec system;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-por") por = false;
    else if (a == "--proviso") proviso = true;
    else if (a == "--no-merge") merge = false;
    else if (a == "--abstract-data") data = checker::DataSemantics::Abstract;
    else {
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0) return usage();
      std::ifstream in(a.substr(eq + 1));
      if (!in) return usage();
      std::stringstream text;
      text << in.rdbuf();
      frontend::Diagnostics diags;
      auto prog = frontend::parse_program_text(text.str(), a.substr(eq + 1), diags);
      if (!prog) {
        std::cerr << "explorer_states: cannot parse " << a.substr(eq + 1) << "\n";
        return 2;
      }
      programs.push_back(std::move(*prog));
      system.push_back({a.substr(0, eq), &programs.back()});
    }
  }
  if (system.empty()) return usage();
  frontend::Diagnostics diags;
  std::vector<checker::Warning> warnings;
  const checker::Model m = checker::build_model(system, data, diags, warnings);
  if (diags.has_errors()) {
    std::cerr << "explorer_states: input errors\n";
    return 2;
  }
  checker::ExploreLimits limits;
  limits.partial_order_reduction = por;
  limits.cycle_proviso = por && proviso;
  limits.merge_local_chains = por && merge;
  limits.max_states = 50'000'000;
  const checker::Exploration x = checker::explore(m, limits);
  const checker::StateOrigins& o = x.origins;
  std::printf(
      "{\"por\": %s, \"proviso\": %s, \"complete\": %s, \"states\": %zu, \"transitions\": %llu, "
      "\"seconds\": %.3f, \"expanded\": %llu, \"round\": %llu, \"terminal\": %llu, \"local\": %llu, "
      "\"branch_if\": %llu, \"branch_if_nondet\": %llu, \"branch_loop\": %llu, \"branch_loop_nondet\": %llu, "
      "\"exit_end\": %llu, \"rendezvous\": %llu, \"full_mixed\": %llu, \"full_mixed_steps\": %llu, "
      "\"stable\": %llu, \"local_while_others\": %llu, \"proviso_full\": %llu, \"merged\": %s, "
      "\"merged_edges\": %llu, \"merged_steps\": %llu}\n",
      por ? "true" : "false", limits.cycle_proviso ? "true" : "false", x.complete ? "true" : "false",
      static_cast<std::size_t>(x.store.size()), static_cast<unsigned long long>(x.transitions), x.seconds,
      static_cast<unsigned long long>(o.expanded), static_cast<unsigned long long>(o.round),
      static_cast<unsigned long long>(o.terminal), static_cast<unsigned long long>(o.local),
      static_cast<unsigned long long>(o.branch_if), static_cast<unsigned long long>(o.branch_if_nondet),
      static_cast<unsigned long long>(o.branch_loop), static_cast<unsigned long long>(o.branch_loop_nondet),
      static_cast<unsigned long long>(o.exit_end), static_cast<unsigned long long>(o.rendezvous),
      static_cast<unsigned long long>(o.full_mixed), static_cast<unsigned long long>(o.full_mixed_steps),
      static_cast<unsigned long long>(o.stable), static_cast<unsigned long long>(o.local_while_others),
      static_cast<unsigned long long>(o.proviso_full), x.merged ? "true" : "false",
      static_cast<unsigned long long>(o.merged_edges), static_cast<unsigned long long>(o.merged_steps));
  return 0;
}
