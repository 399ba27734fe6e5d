#include "pgcd/checker/system.h"

namespace pgcd::checker {

SystemSpec system_of_model(const frontend::Model& model, const frontend::ModelInfo& info) {
  SystemSpec system;
  for (const frontend::ProcessDecl& d : model.files.back()->processes) {
    const frontend::ResolvedProcess* p = info.process(d.name.text);
    if (!p) continue;
    std::string place = p->parent.empty() ? std::string("world") : p->parent;
    if (!p->mount.empty()) place += "." + p->mount;
    system.push_back({d.name.text, p->program, std::move(place), &info, p});
  }
  return system;
}

}  // namespace pgcd::checker
