// The errors that only evaluating a model finds (an expression without a symbolic form) are diagnostics
// at their file, line and column, as the model checks' errors are: in the --collisions text report in
// the clang form with the source line and a caret, in its JSON as {file, line, col, message}, and in the
// reason of every VC they leave unknown.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pgcd/cli/run.h"

namespace pgcd::geometry {
namespace {

namespace fs = std::filesystem;

// A type whose frame has no symbolic form (`%`), in a file of its own that the model imports: the error
// is in the type's file, not in the main one.
const char* const kRobot =
    "type Turner {\n"
    "  state theta between -10 and 10;\n"
    "  frame pose = root * rotz(theta % (2 * pi));\n"
    "  footprint own = box(pose, point(0, 0, 0.25), vector(0.25, 0.25, 0.25));\n"
    "  motion Stay() { modifies; }\n"
    "}\n";
const char* const kModel =
    "import \"robot.pgcdm\";\n"
    "process A : Turner on world program { A0: m_Stay; }\n"
    "obstacle wall = box(world, point(2, 0, 0.25), vector(0.1, 2, 0.25));\n"
    "initial A { theta = 0; }\n";

struct Files {
  fs::path dir, model, robot;
  explicit Files(const std::string& name)
      : dir(fs::temp_directory_path() / ("pgcd-error-location-" + name + "-" + std::to_string(::getpid()))),
        model(dir / "model.pgcdm"),
        robot(dir / "robot.pgcdm") {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(model) << kModel;
    std::ofstream(robot) << kRobot;
  }
  ~Files() { fs::remove_all(dir); }
  Files(const Files&) = delete;
  Files& operator=(const Files&) = delete;
};

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun pgcd_mc(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliRun r;
  r.status = ::pgcd::cli::run(args, out, err, false);
  r.out = out.str();
  r.err = err.str();
  return r;
}

TEST(ErrorLocation, NoSymbolicFormInTheTextReportHasFileLineColumnAndCaret) {
  const Files files("text");
  const CliRun r = pgcd_mc({"--collisions", files.model.string(), "--quiet"});
  EXPECT_EQ(r.status, cli::kExitUnknown) << r.out << r.err;
  // Line 3 of robot.pgcdm, at `theta % (2 * pi)` (column 28), once however many VCs it spoils.
  const std::string diagnostic = files.robot.string() +
                                 ":3:28: error: A: '%' has no symbolic form\n"
                                 "  frame pose = root * rotz(theta % (2 * pi));\n"
                                 "                           ^\n";
  const auto at = r.out.find(diagnostic);
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(diagnostic, at + 1), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("warning: no symbolic form"), std::string::npos) << r.out;
  // Each VC left unknown names the same place on its own line.
  EXPECT_NE(r.out.find("could not be generated: " + files.robot.string() + ":3:28: A: '%' has no symbolic form\n"),
            std::string::npos)
      << r.out;
}

TEST(ErrorLocation, NoSymbolicFormInTheJsonReportIsAnObjectWithFileLineColumn) {
  const Files files("json");
  const CliRun r = pgcd_mc({"--collisions", files.model.string(), "--json", "--quiet"});
  EXPECT_EQ(r.status, cli::kExitUnknown) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "unknown");
  const nlohmann::json expected = nlohmann::json::array(
      {{{"file", files.robot.string()}, {"line", 3}, {"col", 28}, {"message", "A: '%' has no symbolic form"}}});
  EXPECT_EQ(j["errors"], expected) << j["errors"].dump(2);
  std::size_t unknown = 0;
  for (const auto& vc : j["vcs"]) {
    if (vc["verdict"] != "unknown") continue;
    ++unknown;
    EXPECT_EQ(vc["how"], "could not be generated: " + files.robot.string() + ":3:28: A: '%' has no symbolic form")
        << vc.dump(2);
  }
  EXPECT_GT(unknown, 0u);
}

}  // namespace
}  // namespace pgcd::geometry
