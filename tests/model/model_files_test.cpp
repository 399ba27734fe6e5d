// Every model in models/ loads and passes the semantic checks, with the shape the experiments need.
#include <gtest/gtest.h>

#include "model_test_support.h"

namespace pgcd::frontend::testing {
namespace {

TEST(ModelFiles, EveryModelLoadsAndChecks) {
  const auto files = model_files();
  ASSERT_GE(files.size(), 11u);  // 3 robot files and 2 models for each of the 4 experiments
  for (const auto& file : files) {
    const auto checked = load_and_check(file.string());
    EXPECT_TRUE(checked->info.has_value()) << file << ":\n" << all_diagnostics(checked->diags);
    EXPECT_TRUE(checked->diags.all().empty()) << file << ":\n" << all_diagnostics(checked->diags);
  }
}

}  // namespace
}  // namespace pgcd::frontend::testing

#include <fstream>
#include <sstream>

namespace pgcd::frontend::testing {
namespace {

// The examples of docs/model-language.md §6 are real models: the first one, placed beside the Fetch
// programs, loads and checks; the type of the second one checks on its own.
TEST(ModelFiles, DocumentationExamplesCheck) {
  std::ifstream in(source_root() / "docs/model-language.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const auto section = doc.find("## 6. Example");
  ASSERT_NE(section, std::string::npos);
  std::vector<std::string> blocks;
  for (auto at = doc.find("```\n", section); at != std::string::npos && blocks.size() < 2;) {
    const auto end = doc.find("```", at + 4);
    ASSERT_NE(end, std::string::npos);
    blocks.push_back(doc.substr(at + 4, end - at - 4));
    at = doc.find("```\n", end + 3);
  }
  ASSERT_EQ(blocks.size(), 2u);
  const auto system = check_text(blocks[0], (source_root() / "models/fetch/doc-example.pgcdm").string());
  EXPECT_TRUE(system->info) << all_diagnostics(system->diags);
  const auto type = check_text(blocks[1]);
  EXPECT_TRUE(type->info) << all_diagnostics(type->diags);
}

}  // namespace
}  // namespace pgcd::frontend::testing
