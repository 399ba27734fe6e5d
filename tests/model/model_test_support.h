// Helpers shared by the model tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_loader.h"

namespace pgcd::frontend::testing {

inline std::filesystem::path source_root() { return PGCD_SOURCE_ROOT; }

inline std::string all_diagnostics(const Diagnostics& diags) {
  std::string all;
  for (const Diagnostic& d : diags.all()) all += format_diagnostic(d);
  return all;
}

// Every model file in models/ (experiments and robot types).
inline std::vector<std::filesystem::path> model_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_root() / "models")) {
    if (entry.path().extension() == ".pgcdm") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A loaded and checked model; the ModelInfo points into the Model.
struct Checked {
  std::optional<Model> model;
  std::optional<ModelInfo> info;
  Diagnostics diags;
};

// Loads and checks a file; `info` is set only when both succeed.
inline std::unique_ptr<Checked> load_and_check(const std::string& path) {
  auto result = std::make_unique<Checked>();
  result->model = load_model(path, result->diags);
  if (result->model) result->info = check_model(*result->model, result->diags);
  return result;
}

// Loads and checks `text` as the main file `path` (imports relative to it).
inline std::unique_ptr<Checked> check_text(const std::string& text, const std::string& path = "test.pgcdm") {
  auto result = std::make_unique<Checked>();
  result->model = load_model_source(make_source_file(path, text), result->diags);
  if (result->model) result->info = check_model(*result->model, result->diags);
  return result;
}

// The diagnostics of a model that must fail to load or check.
inline std::string check_errors(const std::string& text, const std::string& path = "test.pgcdm") {
  const auto checked = check_text(text, path);
  EXPECT_FALSE(checked->info.has_value()) << "expected errors for:\n" << text;
  return all_diagnostics(checked->diags);
}

}  // namespace pgcd::frontend::testing
