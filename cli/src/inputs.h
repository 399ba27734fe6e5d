// Loading the inputs of a command: NAME=FILE arguments, source files and their programs.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <memory>

#include "pgcd/checker/system.h"
#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"

namespace pgcd::cli {

struct LoadedSystem {
  std::deque<frontend::Program> programs;  // a deque: SystemSpec points into it
  checker::SystemSpec system;
};

enum class LoadStatus { Ok, UsageError, ParseError };

// Splits NAME=FILE; nullopt when malformed (no '=', an empty name or file).
std::optional<std::pair<std::string, std::string>> split_binding(const std::string& arg);

// Reads and parses every NAME=FILE. A malformed argument or an unreadable file is a usage error
// (`error` says which); syntax errors go to `diags`.
LoadStatus load_system(const std::vector<std::string>& args, LoadedSystem& out, frontend::Diagnostics& diags,
                       std::string& error);

// A model file (docs/model-language.md), checked, with the system of its processes' programs in the
// order the model declares them.
struct LoadedModel {
  std::unique_ptr<frontend::Model> model;  // `info` and `system` point into it
  std::optional<frontend::ModelInfo> info;
  checker::SystemSpec system;
};

// Loads and checks a model. An unreadable model file is a usage error; syntax and semantic errors go
// to `diags`.
LoadStatus load_model_system(const std::string& path, LoadedModel& out, frontend::Diagnostics& diags,
                             std::string& error);

}  // namespace pgcd::cli
