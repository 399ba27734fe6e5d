// Helpers shared by the frontend tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "pgcd/frontend/parser.h"

namespace pgcd::frontend::testing {

// Parses `text` and fails the test (with the diagnostics) if it does not parse.
inline Program parse_ok(std::string_view text, const std::string& path = "test.pgcd") {
  Diagnostics diags;
  std::optional<Program> program = parse_program_text(text, path, diags);
  if (!program) {
    std::string all;
    for (const Diagnostic& d : diags.all()) all += format_diagnostic(d);
    ADD_FAILURE() << "expected to parse:\n" << text << "\ndiagnostics:\n" << all;
    return Program{};
  }
  return std::move(*program);
}

// Parses `text`, expects failure, and returns every diagnostic in the clang form.
inline std::string parse_errors(std::string_view text, const std::string& path = "test.pgcd") {
  Diagnostics diags;
  const std::optional<Program> program = parse_program_text(text, path, diags);
  EXPECT_FALSE(program.has_value()) << "expected errors for:\n" << text;
  EXPECT_TRUE(diags.has_errors());
  std::string all;
  for (const Diagnostic& d : diags.all()) all += format_diagnostic(d);
  return all;
}

inline std::filesystem::path source_root() { return PGCD_SOURCE_ROOT; }

// Every program file of the repository: models/**/*.pgcd and tests/corpus/programs/*.
inline std::vector<std::filesystem::path> corpus_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(source_root() / "models")) {
    if (entry.is_regular_file() && entry.path().extension() == ".pgcd") files.push_back(entry.path());
  }
  for (const auto& entry : std::filesystem::directory_iterator(source_root() / "tests/corpus/programs")) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline Program parse_file_ok(const std::filesystem::path& path) {
  std::string error;
  SourceFilePtr file = read_source_file(path.string(), &error);
  if (!file) {
    ADD_FAILURE() << path << ": " << error;
    return Program{};
  }
  Diagnostics diags;
  std::optional<Program> program = parse_program(file, diags);
  if (!program) {
    std::string all;
    for (const Diagnostic& d : diags.all()) all += format_diagnostic(d);
    ADD_FAILURE() << all;
    return Program{};
  }
  return std::move(*program);
}

}  // namespace pgcd::frontend::testing
