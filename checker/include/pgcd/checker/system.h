// The input of the communication checker: a set of named processes, each running one program.
#pragma once

#include <string>
#include <vector>

#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/model_ast.h"
#include "pgcd/frontend/model_check.h"

namespace pgcd::checker {

struct ProcessSpec {
  std::string name;                   // the process name that `send(NAME, ...)` refers to
  const frontend::Program* program;   // not owned; outlives the check
  // Where the process's root frame is attached ("world", "world.M", "P.m"); empty when there is no
  // model and so no frames. A point or vector payload between processes attached at different places
  // is shifted between their frames (SEMANTICS §3), which the checker does not compute: the receiver
  // holds it as a point "in the sender's frame" (value.h), unknown to its conditions.
  std::string place = {};
  // The model's view of the process, for the motions' durations (SEMANTICS §3); null without a model,
  // where every motion takes one time unit.
  const frontend::ModelInfo* info = nullptr;
  const frontend::ResolvedProcess* resolved = nullptr;
};

// Processes in the user's order; that order is the order of entries in every combination.
using SystemSpec = std::vector<ProcessSpec>;

// The processes of a checked model, in the order the model declares them, with their places.
SystemSpec system_of_model(const frontend::Model& model, const frontend::ModelInfo& info);

}  // namespace pgcd::checker
