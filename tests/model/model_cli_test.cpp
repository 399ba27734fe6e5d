// pgcd-mc --show MODEL and --deadlock MODEL (the model forms of the command line).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "model_test_support.h"
#include "pgcd/cli/run.h"

namespace pgcd::frontend::testing {
namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

CliRun pgcd_mc(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CliRun r;
  r.status = cli::run(args, out, err, /*err_is_terminal=*/false);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// The report without its timing line, which differs between runs.
std::string without_time(const std::string& report) {
  std::istringstream in(report);
  std::string line, kept;
  while (std::getline(in, line)) {
    if (line.rfind("time:", 0) != 0) kept += line + "\n";
  }
  return kept;
}

std::string models(const std::string& relative) { return (source_root() / "models" / relative).string(); }

TEST(ModelCli, DeadlockFromAModelGivesTheSameCombinationsAsNameEqualsFile) {
  struct Experiment {
    const char* folder;
    std::vector<std::pair<const char*, const char*>> processes;  // in the models' declaration order
  };
  const Experiment experiments[] = {
      {"fetch", {{"A", "arm"}, {"C", "cart"}}},
      {"handover", {{"Arm", "arm"}, {"Cart", "cart"}, {"Carrier", "carrier"}}},
      {"twist-and-turn", {{"Arm", "arm"}, {"Cart", "cart"}, {"Carrier", "carrier"}}},
      {"underpass", {{"Arm", "arm"}, {"Cart", "cart"}, {"Carrier", "carrier"}}},
  };
  for (const Experiment& e : experiments) {
    std::vector<std::string> bindings{"--deadlock"};
    for (const auto& [name, file] : e.processes) {
      bindings.push_back(std::string(name) + "=" + models(std::string(e.folder) + "/" + file + ".pgcd"));
    }
    const CliRun expected = pgcd_mc(bindings);
    ASSERT_EQ(expected.status, cli::kExitOk) << e.folder << expected.err;
    ASSERT_NE(expected.out.find("combinations:"), std::string::npos);
    for (const char* version : {"as-published.pgcdm", "as-intended.pgcdm"}) {
      const CliRun actual = pgcd_mc({"--deadlock", models(std::string(e.folder) + "/" + version)});
      EXPECT_EQ(actual.status, cli::kExitOk) << e.folder << "/" << version << "\n" << actual.err;
      EXPECT_EQ(without_time(actual.out), without_time(expected.out)) << e.folder << "/" << version;
      const CliRun json = pgcd_mc({"--deadlock", "--json", models(std::string(e.folder) + "/" + version)});
      EXPECT_EQ(json.status, cli::kExitOk);
      EXPECT_EQ(json.out.front(), '{');
    }
  }
}

TEST(ModelCli, DeadlockFromABrokenModelIsAnInputError) {
  const auto dir = std::filesystem::temp_directory_path() / ("pgcd-model-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "broken.pgcdm").string();
  std::ofstream(path) << "type T { footprint own = sphere(root, 1); motion Idle() { modifies; } }\nprocess P : T on world program { Jump; }\n";
  const CliRun r = pgcd_mc({"--deadlock", path});
  EXPECT_EQ(r.status, cli::kExitInputError);
  EXPECT_EQ(r.err, path + ":2:34: error: process 'P' (type 'T') has no motion primitive 'Jump'\n"
                          "process P : T on world program { Jump; }\n"
                          "                                 ^\n");
  const CliRun show = pgcd_mc({"--show", path});
  EXPECT_EQ(show.status, cli::kExitInputError);
  EXPECT_EQ(show.err, r.err);
  std::filesystem::remove_all(dir);
  const CliRun missing = pgcd_mc({"--show", "/nonexistent/model.pgcdm"});
  EXPECT_EQ(missing.status, cli::kExitInputError);
  EXPECT_EQ(missing.err.rfind("pgcd-mc: cannot read '/nonexistent/model.pgcdm': No such file or directory\n", 0), 0u)
      << missing.err;
}

TEST(ModelCli, ShowPrintsTheTreeAtTheInitialStateOrTheGivenOne) {
  const CliRun initial = pgcd_mc({"--show", models("fetch/as-published.pgcdm")});
  ASSERT_EQ(initial.status, cli::kExitOk) << initial.err;
  EXPECT_NE(initial.out.find("  process C : Cart on world\n"), std::string::npos) << initial.out;
  EXPECT_NE(initial.out.find("    process A : Arm on C.bed\n"), std::string::npos) << initial.out;
  // Folded at the start: the tip is 0.1886 above the mount, which is 0.09 above the ground.
  EXPECT_NE(initial.out.find("      mount effector: origin (-0.16853, 0, 0.278587)"), std::string::npos) << initial.out;

  const CliRun moved = pgcd_mc({"--show", models("fetch/as-published.pgcdm"), "--state", "C.x=2", "A.a=0", "A.b=0"});
  ASSERT_EQ(moved.status, cli::kExitOk) << moved.err;
  EXPECT_NE(moved.out.find("    mount bed: origin (2, 0, 0.09)"), std::string::npos) << moved.out;
  EXPECT_NE(moved.out.find("      mount effector: origin (2, 0, 0.64)"), std::string::npos) << moved.out;

  const CliRun bad = pgcd_mc({"--show", models("fetch/as-published.pgcdm"), "--state", "C.q=2"});
  EXPECT_EQ(bad.status, cli::kExitInputError);
  EXPECT_EQ(bad.err, "pgcd-mc: --state: 'q' is not a state variable or input of 'C'\ntry 'pgcd-mc --help'\n");

  const CliRun misplaced = pgcd_mc({"--deadlock", models("fetch/as-published.pgcdm"), "--state", "C.x=2"});
  EXPECT_EQ(misplaced.status, cli::kExitInputError);
  EXPECT_EQ(misplaced.err, "pgcd-mc: --state is only meaningful with --show\ntry 'pgcd-mc --help'\n");

  const CliRun help = pgcd_mc({"--help"});
  EXPECT_NE(help.out.find("pgcd-mc --show MODEL [--state P.v=X ...]"), std::string::npos);
}

TEST(ModelCli, ShowNamesTheFileLineAndColumnOfAnExpressionItCannotEvaluate) {
  // 401 definitions, each the one before: the evaluator stops at its nesting limit (400) at the use of
  // d0 in d1 (line 3, column 12 of the imported type's file), not at the footprint of the main file.
  std::string type = "type Deep {\n  def d0 = 0.1;\n";
  for (int i = 1; i <= 400; ++i) type += "  def d" + std::to_string(i) + " = d" + std::to_string(i - 1) + ";\n";
  type += "  footprint own = sphere(root, d400);\n}\n";
  const auto dir = std::filesystem::temp_directory_path() / ("pgcd-model-cli-show-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string deep = (dir / "deep.pgcdm").string();
  const std::string model = (dir / "model.pgcdm").string();
  std::ofstream(deep) << type;
  std::ofstream(model) << "import \"deep.pgcdm\";\nprocess P : Deep on world program { skip; }\n";
  const CliRun show = pgcd_mc({"--show", model});
  std::filesystem::remove_all(dir);
  EXPECT_EQ(show.status, cli::kExitOk) << show.err;
  EXPECT_NE(show.out.find("    footprint own:\n      cannot evaluate: " + deep + ":3:12: definitions nested too deeply\n"),
            std::string::npos)
      << show.out;
}

}  // namespace
}  // namespace pgcd::frontend::testing
