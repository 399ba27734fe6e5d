// Internal invariants: a condition that must hold unless pgcd-mc itself has a bug. User errors are
// never reported this way (they are Diagnostics with file:line:col, exit 2). PGCD_CHECK is checked in
// every build, Release included; a failure throws InternalError, which the command line turns into
// "pgcd-mc: internal error: ..." and exit code 4 (README "Exit codes").
#pragma once

#include <stdexcept>
#include <string>

namespace pgcd {

struct InternalError : std::logic_error {
  using std::logic_error::logic_error;
};

// Throws InternalError with what failed and where.
[[noreturn]] void internal_error(const std::string& what, const char* file, int line);

}  // namespace pgcd

#define PGCD_CHECK(condition, what) \
  ((condition) ? static_cast<void>(0) : ::pgcd::internal_error((what), __FILE__, __LINE__))
