// The input of the communication checker: a set of named processes, each running one program.
#pragma once

#include <string>
#include <vector>

#include "pgcd/frontend/ast.h"

namespace pgcd::checker {

struct ProcessSpec {
  std::string name;                   // the process name that `send(NAME, ...)` refers to
  const frontend::Program* program;   // not owned; outlives the check
};

// Processes in the user's order; that order is the order of entries in every combination.
using SystemSpec = std::vector<ProcessSpec>;

}  // namespace pgcd::checker
