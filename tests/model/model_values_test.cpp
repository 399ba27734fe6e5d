// The checks of a model's numbers (docs/model-language.md §7 "Input errors about values"): ranges,
// initial values, parameters and shape dimensions, durations. Each model here was accepted before
// (ranges, initial values and dimensions, and the durations that no command honours) and is an input error now.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "model_test_support.h"
#include "pgcd/cli/run.h"

namespace pgcd::frontend::testing {
namespace {

// The first line of each diagnostic ("FILE:LINE:COL: error: ..."), without the source lines.
std::string first_lines(const std::string& diagnostics) {
  std::string out;
  std::size_t at = 0;
  while (at < diagnostics.size()) {
    const std::size_t end = diagnostics.find('\n', at);
    const std::string line = diagnostics.substr(at, end - at);
    if (line.find(": error: ") != std::string::npos || line.find(": note: ") != std::string::npos) out += line + "\n";
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return out;
}

std::string errors_of(const std::string& text) { return first_lines(check_errors(text)); }

void expect_valid(const std::string& text) {
  const auto checked = check_text(text);
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
}

// A one-line type with the given members, a process of it and the rest of the model.
std::string model(const std::string& members, const std::string& rest = "") {
  return "type Bot { frame pose = root; footprint own = sphere(pose, 0.1); motion Idle() { modifies; } " + members +
         " }\nprocess P : Bot on world program { Idle; }\n" + rest;
}

// ------------------------------------------------------------ ranges

TEST(ModelValues, RangeReadingAStateIsAnInputError) {
  EXPECT_EQ(errors_of(model("state L; state x between 0 and L;")),
            "test.pgcdm:1:125: error: the range of 'x' reads the state variable 'L'; a range is an expression of "
            "constants and parameters\n");
}

TEST(ModelValues, RangeReadingAnInputThroughADefinitionIsAnInputError) {
  EXPECT_EQ(errors_of(model("input w; def half = w / 2; state x between -half and 1;")),
            "test.pgcdm:1:137: error: the range of 'x' reads the input 'w'; a range is an expression of constants and "
            "parameters\n");
}

TEST(ModelValues, RangeReadingAStateThroughAParameterIsAnInputError) {
  EXPECT_EQ(errors_of(model("state y; param L = 2 * y; state x between 0 and L;")),
            "test.pgcdm:1:142: error: the range of 'x' reads the state variable 'y'; a range is an expression of "
            "constants and parameters\n");
}

TEST(ModelValues, RangeOfParametersAndDefinitionsIsFine) {
  expect_valid(model("param L = 2; def half = L / 2; def scaled(k) = k * L; state x between -half and scaled(pi);"));
}

TEST(ModelValues, EmptyAndNonFiniteRangesAreInputErrors) {
  EXPECT_EQ(errors_of(model("state x between 1 and -1; state y between 0 and 1 / 0;")),
            "test.pgcdm:1:100: error: the range of 'x' is empty: its lower bound 1 is above its upper bound -1\n"
            "test.pgcdm:1:142: error: the upper bound of the range of 'y' is not a finite number: '1 / 0' is inf\n");
}

TEST(ModelValues, RangeUnderAProcessesParameters) {
  EXPECT_EQ(errors_of("type Bot { param L = 1; state x between 0 and L; frame pose = root; "
                      "footprint own = sphere(pose, 0.1); motion Idle() { modifies; } }\n"
                      "process P : Bot(L = -1) on world program { Idle; }\n"),
            "test.pgcdm:1:31: error: the range of 'x' is empty: its lower bound 0 is above its upper bound -1 (with "
            "the parameters of process 'P')\n");
}

// ------------------------------------------------------------ initial values

TEST(ModelValues, InitialValueOutsideItsRangeIsAnInputError) {
  EXPECT_EQ(errors_of(model("param L = 2; state x between -L and L; state y between 0 and 1;",
                            "initial P { x = 2 * L; y = 1; }\n")),
            "test.pgcdm:3:17: error: the initial value of 'P.x' is outside its range: '2 * L' is 4, the range is [-2, "
            "2]\n");
}

TEST(ModelValues, InitialValueOnTheBoundaryIsFine) {
  expect_valid(model("param m = 13 * pi / 18; state a between -m and m;", "initial P { a = 2.2689280275926285; }\n"));
}

TEST(ModelValues, InitialValueMustBeAConstant) {
  EXPECT_EQ(errors_of(model("state x; state y;", "initial P { x = y + 1; }\n")),
            "test.pgcdm:3:17: error: the initial value of 'P.x' reads the state variable 'y'; an initial value is an "
            "expression of constants and parameters\n");
  EXPECT_EQ(errors_of(model("state x;", "initial P { x = 0 / 0; }\n")),
            "test.pgcdm:3:17: error: the initial value of 'P.x' is not a finite number: '0 / 0' is undefined (NaN)\n");
}

TEST(ModelValues, InitialStateViolatingTheInvariantIsAnInputError) {
  EXPECT_EQ(errors_of(model("param h = 1; state x; state y; invariant x + y <= h;", "initial P { x = 1; y = 0.5; }\n")),
            "test.pgcdm:3:9: error: the initial state of 'P' violates its invariant 'x + y <= h'\n"
            "test.pgcdm:1:135: note: the invariant is here\n");
}

TEST(ModelValues, InvariantDecidedByTheGivenValuesOnly) {
  // y is free, so x >= 0 || y >= 0 may hold; x == 0.1 may hold within the tolerance; w is an input.
  expect_valid(model("state x; state y; input w; invariant x >= 0 || y >= 0; invariant x == 0.1 + 1e-12; invariant w > 0;",
                     "initial P { x = -1; }\n"));
  // ... but one false conjunct decides it whatever the free variable is.
  EXPECT_EQ(errors_of(model("state x; state y; invariant x >= 0 && y >= 0;", "initial P { x = -1; }\n")),
            "test.pgcdm:3:9: error: the initial state of 'P' violates its invariant 'x >= 0 && y >= 0'\n"
            "test.pgcdm:1:122: note: the invariant is here\n");
}

// ------------------------------------------------------------ parameters and dimensions

TEST(ModelValues, NonFiniteParameterIsAnInputError) {
  EXPECT_EQ(errors_of(model("param k = 0.1 / 0;")),
            "test.pgcdm:1:104: error: parameter 'k' is not a finite number: '0.1 / 0' is inf\n");
  EXPECT_EQ(errors_of("type Bot { param k = 1; frame pose = root; footprint own = sphere(pose, 0.1); }\n"
                      "process P : Bot(k = 1e300 * 1e300) on world program { skip; }\n"),
            "test.pgcdm:2:21: error: parameter 'k' is not a finite number: '1e+300 * 1e+300' is inf\n");
}

TEST(ModelValues, CyclicParametersAreAnInputError) {
  EXPECT_EQ(errors_of(model("param a = b + 1; param b = a;")),
            "test.pgcdm:1:100: error: parameter 'a' depends on itself\n"
            "test.pgcdm:1:117: error: parameter 'b' depends on itself\n");
}

TEST(ModelValues, NonFiniteShapeDimensionsAreInputErrors) {
  EXPECT_EQ(errors_of("type Bot { frame pose = root; footprint own = cylinder(pose, 0.1 / 0, sqrt(-1)); }\n"
                      "obstacle wall = box(world, point(0, 0, 1e300 * 1e10), vector(1, 1, 1));\n"),
            "test.pgcdm:1:62: error: the radius of the cylinder is not a finite number: '0.1 / 0' is inf\n"
            "test.pgcdm:1:71: error: the height of the cylinder is not a finite number: 'sqrt(-1)' is undefined (NaN)\n"
            "test.pgcdm:2:40: error: the argument of 'point' is not a finite number: '1e+300 * 1e+10' is inf\n");
}

TEST(ModelValues, NonFiniteDimensionThroughAParameterOfAShapeMacro) {
  EXPECT_EQ(errors_of(model("param r = 1; shape s(k) = sphere(pose, k); footprint abstract = s(r / 0);")),
            "test.pgcdm:1:160: error: the argument of 's' is not a finite number: 'r / 0' is inf\n");
}

TEST(ModelValues, NegativeRadiiHeightsAndDistancesAreInputErrors) {
  EXPECT_EQ(errors_of("type Bot { param h = 0.2; frame pose = root; footprint own = cylinder(pose, 0.1, -h); "
                      "footprint abstract = union(sphere(pose, -0.5), hexprism(pose, -1, 1, 1), capsule(pose, 0.1, -1)); }\n"),
            "test.pgcdm:1:82: error: the height of the cylinder is negative: '-h' is -0.2\n"
            "test.pgcdm:1:127: error: the radius of the sphere is negative: '-0.5' is -0.5\n"
            "test.pgcdm:1:149: error: the distance of the hexprism is negative: '-1' is -1\n");
}

TEST(ModelValues, DimensionsThatDependOnTheStateAreLeftToTheGeometry) {
  expect_valid(model("state r; motion Grow(d: scalar) { modifies r; footprint = sphere(pose, r - d); }"));
}

// ------------------------------------------------------------ durations (SEMANTICS §3)

// Durations are honoured (tests/checker/durations_test.cpp); what cannot be a duration is an input error.
TEST(ModelValues, DurationsThatAreNoPositiveNumberOrIntervalsAreInputErrors) {
  EXPECT_EQ(errors_of(model("param T = 0; motion A() { modifies; duration T; } motion B(d: scalar) { modifies; "
                            "duration d; } motion C() { modifies; duration between 1 and 2; }")),
            "test.pgcdm:1:130: error: the duration of motion 'A' must be a positive number, but 'T' is 0\n"
            "test.pgcdm:1:213: error: 'duration between 1 and 2' is not supported yet (a duration interval needs "
            "zones over the motions' clocks); write one duration\n");
}

TEST(ModelValues, PositiveDurationsAndArgumentDurationsAreFine) {
  expect_valid(model("param T = 2; motion A() { modifies; duration 1; } motion B() { modifies; duration T / 2; } "
                     "motion C(t: scalar) { modifies; duration 2 * t; } motion D() { modifies; duration 0.1; }"));
}

// ------------------------------------------------------------ every command

TEST(ModelValues, EveryCommandThatReadsAModelRejectsADurationIntervalWithExitTwo) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "pgcd_model_values.pgcdm";
  {
    std::ofstream(path) << model("motion Slow() { modifies; duration between 1 and 2; }");
  }
  for (const char* command : {"--collisions", "--deadlock", "--show"}) {
    std::ostringstream out, err;
    EXPECT_EQ(cli::run({command, path.string()}, out, err, false), cli::kExitInputError) << command;
    EXPECT_NE(err.str().find(path.string() + ":1:120: error: 'duration between 1 and 2' is not supported yet"),
              std::string::npos)
        << command << "\n" << err.str();
  }
  std::filesystem::remove(path);
}

// ------------------------------------------------------------ the bundled models

TEST(ModelValues, BundledModelsPassEveryValueCheck) {
  for (const auto& path : model_files()) {
    const auto checked = load_and_check(path.string());
    EXPECT_TRUE(checked->info) << path << ":\n" << all_diagnostics(checked->diags);
  }
}

}  // namespace
}  // namespace pgcd::frontend::testing
