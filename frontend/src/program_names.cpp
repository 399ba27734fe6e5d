#include "pgcd/frontend/program_names.h"

namespace pgcd::frontend {

std::optional<PhysicalName> physical_name(const ModelInfo& info, std::string_view name) {
  std::optional<PhysicalName> found;
  for (const ResolvedProcess& p : info.processes) {
    const std::string& process = p.decl->name.text;
    if (name.size() <= process.size() + 1 || name.substr(0, process.size()) != process || name[process.size()] != '_') continue;
    if (found && found->process.size() >= process.size()) continue;
    const std::string var(name.substr(process.size() + 1));
    if (p.type->state(var)) found = PhysicalName{process, var, false};
    else if (p.type->has_input(var)) found = PhysicalName{process, var, true};
  }
  return found;
}

}  // namespace pgcd::frontend
