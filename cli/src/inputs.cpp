#include "inputs.h"

#include "pgcd/frontend/model_loader.h"
#include "pgcd/frontend/parser.h"

namespace pgcd::cli {

std::optional<std::pair<std::string, std::string>> split_binding(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size()) return std::nullopt;
  return std::make_pair(arg.substr(0, eq), arg.substr(eq + 1));
}

LoadStatus load_system(const std::vector<std::string>& args, LoadedSystem& out, frontend::Diagnostics& diags,
                       std::string& error) {
  std::vector<std::pair<std::string, std::string>> bindings;
  for (const auto& a : args) {
    auto b = split_binding(a);
    if (!b) {
      error = "expected NAME=FILE, got '" + a + "'";
      return LoadStatus::UsageError;
    }
    bindings.push_back(*b);
  }
  bool parse_failed = false;
  for (const auto& [name, path] : bindings) {
    std::string why;
    auto file = frontend::read_source_file(path, &why);
    if (!file) {
      error = "cannot read '" + path + "': " + why;
      return LoadStatus::UsageError;
    }
    auto program = frontend::parse_program(file, diags);
    if (!program) {
      parse_failed = true;
      continue;
    }
    out.programs.push_back(std::move(*program));
    out.system.push_back({name, &out.programs.back()});
  }
  return parse_failed ? LoadStatus::ParseError : LoadStatus::Ok;
}

LoadStatus load_model_system(const std::string& path, LoadedModel& out, frontend::Diagnostics& diags,
                             std::string& error) {
  std::string why;
  auto file = frontend::read_source_file(path, &why);
  if (!file) {
    error = "cannot read '" + path + "': " + why;
    return LoadStatus::UsageError;
  }
  auto model = frontend::load_model_source(file, diags);
  if (!model) return LoadStatus::ParseError;
  out.model = std::make_unique<frontend::Model>(std::move(*model));
  out.info = frontend::check_model(*out.model, diags);
  if (!out.info) return LoadStatus::ParseError;
  out.system = checker::system_of_model(*out.model, *out.info);
  return LoadStatus::Ok;
}

}  // namespace pgcd::cli
