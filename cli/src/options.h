// The command-line options of pgcd-mc, parsed with Boost.program_options. The flags bind to the
// library's own option structs (their defaults are the defaults); only what is the command line's
// business (the command, the inputs, output formats) lives here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/check_options.h"
#include "pgcd/checker/check_result.h"
#include "pgcd/geometry/vc_discharge.h"

namespace pgcd::cli {

enum class Command { None, Help, Version, Parse, Deadlock, EmitPromela, Collisions, Show };

struct Options {
  Command command = Command::None;
  std::vector<std::string> inputs;  // FILE (--parse), NAME=FILE (--deadlock, --emit-promela) or MODEL
  std::vector<std::string> state;   // --show: PROCESS.VARIABLE=VALUE assignments, in order
  bool json = false;
  bool quiet = false;
  checker::CheckOptions check;           // --abstract-data, --max-states, --max-memory, --time-limit,
                                         // --max-values, --no-por, -j, --hash-compact
  geometry::DischargeOptions discharge;  // --eps; -j when given (otherwise every core)
  std::optional<std::string> svg_dir;    // --svg DIR
  bool svg_all = false;                  // --svg-all
  std::optional<std::string> smt2_dir;   // --emit-smt2 DIR
};

// Parses `args` (without the program name). On a usage error returns nullopt and sets `error` to a
// one-line message.
std::optional<Options> parse_options(const std::vector<std::string>& args, std::string& error);

// The --help text.
std::string help_text();

// The reason of an incomplete check with the flags that change what stopped it ("...; --max-states N
// raises the state limit"); the library's reason names no flag.
std::string reason_with_flags(const checker::CheckResult& r);

}  // namespace pgcd::cli
