// The pgcd-mc command line. Every failure reaches the user as a message and an exit code:
//   0 the property holds, 1 a violation (deadlock, Zeno cycle, refuted VC), 2 usage or input error,
//   3 inconclusive (a limit was hit, or a VC is unknown), 4 internal error (a bug of pgcd-mc: a broken
//   invariant, printed as "pgcd-mc: internal error: ...").
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace pgcd::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitViolation = 1;
inline constexpr int kExitInputError = 2;
inline constexpr int kExitUnknown = 3;
inline constexpr int kExitInternalError = 4;

// Runs pgcd-mc with `args` (without the program name), writing to `out` and `err`. `err_is_terminal`
// enables the progress line (unless --quiet).
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_terminal);

// main(): the process's arguments and standard streams.
int run(int argc, char** argv);

}  // namespace pgcd::cli
