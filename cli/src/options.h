// The command-line options of pgcd-mc, parsed with Boost.program_options.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pgcd::cli {

enum class Command { None, Help, Version, Parse, Deadlock, EmitPromela, Collisions, Show };

struct Options {
  Command command = Command::None;
  std::vector<std::string> inputs;  // FILE (--parse), NAME=FILE (--deadlock, --emit-promela) or MODEL
  std::vector<std::string> state;   // --show: PROCESS.VARIABLE=VALUE assignments, in order
  bool abstract_data = false;
  bool json = false;
  bool quiet = false;
  bool no_por = false;  // --no-por: explore every interleaving of zero-time steps
  std::uint64_t jobs = 1;  // -j N: threads for the search
  bool hash_compact = false;  // --hash-compact: 64-bit hashes instead of states (not exhaustive)
  std::uint64_t max_states = 10'000'000;
  std::uint64_t max_memory_mib = 8192;
  double time_limit_seconds = 0.0;
  std::uint64_t max_values = 32;  // --max-values N: distinct values of a variable that decides no condition
  bool jobs_given = false;              // -j was given (--collisions decides VCs on all cores otherwise)
  double eps = 1e-9;                    // --collisions: equality tolerance (SEMANTICS §5)
  std::optional<std::string> svg_dir;   // --svg DIR
  bool svg_all = false;                 // --svg-all
  std::optional<std::string> smt2_dir;  // --emit-smt2 DIR
};

// Parses `args` (without the program name). On a usage error returns nullopt and sets `error` to a
// one-line message.
std::optional<Options> parse_options(const std::vector<std::string>& args, std::string& error);

// The --help text.
std::string help_text();

}  // namespace pgcd::cli
