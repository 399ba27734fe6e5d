// `trajectory x(s) = e;` in a motion: how pgcd-run moves x (docs/model-language.md §5). Parsed, printed
// back, and checked: only a variable the motion modifies, a time that hides no name, a scalar expression.
#include <gtest/gtest.h>

#include "model_test_support.h"
#include "pgcd/frontend/model_parser.h"
#include "pgcd/frontend/model_printer.h"

namespace pgcd::frontend::testing {
namespace {

std::string block(const std::string& items) {
  return "type B {\n  state x between -10 and 10;\n  state y;\n  param k = 2;\n"
         "  footprint own = sphere(root * translate(x, y, 0), 0.1);\n"
         "  motion Go(t: scalar) { modifies x; post x == t;\n" + items + "  }\n}\n";
}

TEST(Trajectory, ParsesAndPrintsBack) {
  Diagnostics diags;
  const auto file = parse_model_text(block("    trajectory x(s) = start(x) + (t - start(x)) * s;\n"), "m.pgcdm", diags);
  ASSERT_TRUE(file) << all_diagnostics(diags);
  const MotionDecl& m = file->types[0].motions[0];
  ASSERT_EQ(m.trajectories.size(), 1u);
  EXPECT_EQ(m.trajectories[0].var.text, "x");
  EXPECT_EQ(m.trajectories[0].time.text, "s");
  const std::string printed = print_model_file(*file);
  EXPECT_NE(printed.find("    trajectory x(s) = start(x) + (t - start(x)) * s;\n"), std::string::npos) << printed;
  Diagnostics again;
  const auto reparsed = parse_model_text(printed, "m.pgcdm", again);
  ASSERT_TRUE(reparsed) << all_diagnostics(again);
  EXPECT_EQ(print_model_file(*reparsed), printed);
}

TEST(Trajectory, AValidTrajectoryChecks) {
  const auto checked = check_text(block("    trajectory x(s) = start(x) + (t - start(x)) * s * k;\n"));
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
}

TEST(Trajectory, OnlyWhatTheMotionModifies) {
  EXPECT_NE(check_errors(block("    trajectory y(s) = s;\n"))
                .find("error: motion 'Go' does not modify 'y'; a trajectory moves only what the motion modifies"),
            std::string::npos);
  EXPECT_NE(check_errors(block("    trajectory z(s) = s;\n")).find("error: 'z' is not a state variable of 'B'"), std::string::npos);
}

TEST(Trajectory, TheTimeHidesNoName) {
  EXPECT_NE(check_errors(block("    trajectory x(t) = t;\n")).find("error: the trajectory's time 't' hides a name"), std::string::npos);
  EXPECT_NE(check_errors(block("    trajectory x(k) = k;\n")).find("error: the trajectory's time 'k' hides a name"), std::string::npos);
}

TEST(Trajectory, AScalarOfKnownNames) {
  EXPECT_NE(check_errors(block("    trajectory x(s) = root;\n")).find("error: expected a scalar"), std::string::npos);
  EXPECT_NE(check_errors(block("    trajectory x(s) = u * s;\n")).find("error: unknown name 'u'"), std::string::npos);
}

TEST(Trajectory, OnePerVariable) {
  Diagnostics diags;
  EXPECT_FALSE(parse_model_text(block("    trajectory x(s) = s;\n    trajectory x(s) = 2 * s;\n"), "m.pgcdm", diags));
  EXPECT_NE(all_diagnostics(diags).find("trajectory x"), std::string::npos) << all_diagnostics(diags);
}

}  // namespace
}  // namespace pgcd::frontend::testing
