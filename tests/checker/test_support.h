// Helpers shared by the checker tests: loading programs from the source tree and checking them.
#pragma once

#include <gtest/gtest.h>

#include <deque>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pgcd/checker/check.h"
#include "pgcd/frontend/parser.h"

namespace pgcd::checker::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(PGCD_SOURCE_ROOT) + "/" + relative;
}

inline std::string program_path(const std::string& name) {
  return source_path("tests/checker/programs/" + name);
}

struct Loaded {
  std::deque<frontend::Program> programs;
  SystemSpec system;
};

// Parses each (process, path); fails the test on a syntax error.
inline Loaded load(const std::vector<std::pair<std::string, std::string>>& procs) {
  Loaded l;
  for (const auto& [name, path] : procs) {
    std::string why;
    auto file = frontend::read_source_file(path, &why);
    EXPECT_TRUE(file) << path << ": " << why;
    if (!file) continue;
    frontend::Diagnostics diags;
    auto p = frontend::parse_program(file, diags);
    EXPECT_TRUE(p) << path << " does not parse";
    if (!p) continue;
    l.programs.push_back(std::move(*p));
    l.system.push_back({name, &l.programs.back()});
  }
  return l;
}

inline CheckResult check(const Loaded& l, DataSemantics data, std::uint64_t max_states = 1'000'000) {
  CheckOptions o;
  o.data = data;
  o.max_states = max_states;
  frontend::Diagnostics diags;
  CheckResult r = check_communication(l.system, o, diags);
  EXPECT_FALSE(diags.has_errors());
  return r;
}

// "label:motion" per process ("label:parked" for a parked entry), for comparing with the fact sheet.
inline std::vector<std::string> label_motion(const Combination& c) {
  std::vector<std::string> out;
  for (const auto& e : c) out.push_back(e.label.value_or("-") + ":" + e.motion.value_or("parked"));
  return out;
}

// The 1-based line and column of the statement labelled `label` in `path` (just after "label: ").
inline std::pair<std::uint32_t, std::uint32_t> labelled_position(const std::string& path, const std::string& label) {
  std::ifstream in(path);
  std::string line;
  for (std::uint32_t n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, label.size() + 1, label + ":") != 0) continue;
    const auto stmt = line.find_first_not_of(" \t", first + label.size() + 1);
    return {n, static_cast<std::uint32_t>(stmt + 1)};
  }
  ADD_FAILURE() << "no label " << label << " in " << path;
  return {0, 0};
}

}  // namespace pgcd::checker::testing
