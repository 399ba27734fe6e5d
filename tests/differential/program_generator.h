// Random PGCD program sets for the differential oracle (checker vs SPIN). Deterministic per seed.
//
// A case is built as a small choreography (messages, motions, bounded loops with counters, choices
// announced by messages, client/server loops ending with a stop message), projected to one program
// per process, then optionally mutated (wrong label, wrong or missing sender filter, deleted or
// duplicated statements, stray exits and sends, changed loop bounds) so that both deadlocking and
// deadlock-free cases are common. Local noise adds conditions on untracked values (`sensor > 0`,
// `C_x < 1`), unread counters, prints, nested branches and occasional zero-time loops (Zeno).
//
// Every case has finitely many tracked states: counters are reset before their loop and compared to
// a constant bound, payloads are constants, counters (+1), copies of received values or untracked, and
// received values are only copied, never accumulated; variables that are incremented without bound are
// never read (so neither tool tracks them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pgcd::differential {

struct GeneratedProgram {
  std::string name;  // process name (what sends refer to)
  std::string path;  // a file name for diagnostics
  std::string text;  // PGCD source, canonical (v2) syntax
};

struct GeneratedCase {
  std::uint64_t seed = 0;
  std::vector<GeneratedProgram> programs;
  std::string describe() const;  // every program with a header line, for failure messages
};

struct GeneratorOptions {
  int min_processes = 2;
  int max_processes = 5;
  int max_top_level = 5;   // choreography nodes at the top level
  int max_depth = 3;       // nesting of loops / choices / server loops
  int mutation_percent = 55;  // chance that a case gets 1-2 mutations
};

GeneratedCase generate_case(std::uint64_t seed, const GeneratorOptions& options = {});

}  // namespace pgcd::differential
