// What a program identifier denotes in a model (SEMANTICS §2): `P_v` names process P's physical variable
// v (a state variable or an input); with several process names that fit, the longest one.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "pgcd/frontend/model_check.h"

namespace pgcd::frontend {

struct PhysicalName {
  std::string process;
  std::string var;
  bool input = false;
};

// nullopt when `name` denotes no physical variable (a local of the program).
std::optional<PhysicalName> physical_name(const ModelInfo& info, std::string_view name);

}  // namespace pgcd::frontend
