// Syntax of model files: the program parser's diagnostics (clang form, caret, recovery, nesting limit).
#include <gtest/gtest.h>

#include "model_test_support.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/frontend/model_parser.h"

namespace pgcd::frontend::testing {
namespace {

std::string parse_errors(const std::string& text) {
  Diagnostics diags;
  EXPECT_FALSE(parse_model_text(text, "m.pgcdm", diags).has_value()) << text;
  return all_diagnostics(diags);
}

TEST(ModelParser, ParsesEveryDeclaration) {
  Diagnostics diags;
  const auto file = parse_model_text(R"(import "robots/x.pgcdm";
type T extends U {
  param h = 0.1;
  state x between -pi and pi;
  state free;
  input w;
  invariant x <= h;
  def twice(v) = 2 * v;
  shape s(r) = sphere(root, r);
  frame f = root * translate(x, 0, h) * rotz(x);
  mount m = f * roty(1);
  footprint own = s(0.1);
  footprint abstract = s(0.2);
  motion M(a: scalar, p: point in world, v: vector) {
    modifies x;
    pre true; inv x >= 0; post x == a;
    footprint = s(0.3);
    footprint inv = hull(s(0.3), point(1, 2, 3));
    duration between 1 and 2;
  }
  motion N() { modifies; duration 3; }
}
world { mount m0 = translate(1, 0, 0) * rotz(pi); }
process P : T(h = 0.2) on world.m0 runs "p.pgcd";
process Q : T on P.m program { Q0: N; send(P, ok, 1); }
obstacle o on world = box(world, point(0, 0, 0), vector(1, 1, 1));
connect P.x to Q.w;
touching P, Q;
initial P { x = 0; }
annotate Q { Q0: x == 0 && P.x >= 0; }
)", "m.pgcdm", diags);
  ASSERT_TRUE(file) << all_diagnostics(diags);
  ASSERT_EQ(file->types.size(), 1u);
  const TypeDecl& t = file->types[0];
  EXPECT_EQ(t.base->text, "U");
  EXPECT_EQ(t.params.size(), 1u);
  EXPECT_EQ(t.states.size(), 2u);
  EXPECT_EQ(t.states[1].lower, nullptr);
  EXPECT_EQ(t.macros.size(), 2u);
  EXPECT_TRUE(t.macros[1].is_shape);
  EXPECT_EQ(t.frames.size(), 2u);
  EXPECT_TRUE(t.frames[1].is_mount);
  ASSERT_EQ(t.motions.size(), 2u);
  const MotionDecl& m = t.motions[0];
  ASSERT_EQ(m.params.size(), 3u);
  EXPECT_EQ(m.params[1].sort, Sort::Point);
  EXPECT_EQ(m.params[1].frame->text, "world");
  EXPECT_EQ(m.params[2].sort, Sort::Vector);
  EXPECT_TRUE(m.footprint_all_roles);
  EXPECT_EQ(m.footprints.size(), 2u);
  EXPECT_EQ(m.footprints[1].role, FootprintRole::Inv);
  EXPECT_NE(m.duration_max, nullptr);
  EXPECT_TRUE(t.motions[1].modifies && t.motions[1].modifies->empty());
  EXPECT_EQ(file->world_mounts.size(), 1u);
  ASSERT_EQ(file->processes.size(), 2u);
  EXPECT_EQ(file->processes[0].overrides.size(), 1u);
  EXPECT_EQ(file->processes[0].place.mount->text, "m0");
  EXPECT_FALSE(file->processes[0].place.component);
  EXPECT_EQ(file->processes[0].program_path->text, "p.pgcd");
  ASSERT_TRUE(file->processes[1].inline_program);
  ASSERT_EQ(file->processes[1].inline_program->body.size(), 2u);
  EXPECT_EQ(*file->processes[1].inline_program->body[0]->label, "Q0");
  // The inline program's positions and file are the model file's.
  EXPECT_EQ(file->processes[1].inline_program->file, file->file);
  EXPECT_EQ(file->processes[1].inline_program->body[0]->label_range.begin, (SourcePos{25, 32}));
  EXPECT_EQ(file->processes[1].place.component->text, "P");
  EXPECT_EQ(file->obstacles.size(), 1u);
  EXPECT_EQ(file->connects.size(), 1u);
  EXPECT_EQ(file->touchings.size(), 1u);
  EXPECT_EQ(file->initials.size(), 1u);
  EXPECT_EQ(file->annotates.size(), 1u);
}

TEST(ModelParser, SeveralErrorsWithRecovery) {
  EXPECT_EQ(parse_errors("type T {\n  state x between 0 and ;\n  param = 3;\n  state y;\n}\n"
                         "process P T on world runs \"x\";\n"
                         "touching A, B;\n"
                         "frobnicate;\n"),
            "m.pgcdm:2:25: error: expected expression, found ';'\n"
            "  state x between 0 and ;\n"
            "                        ^\n"
            "m.pgcdm:3:9: error: expected a parameter name, found '='\n"
            "  param = 3;\n"
            "        ^\n"
            "m.pgcdm:6:11: error: expected ':' after the process name, found identifier 'T'\n"
            "process P T on world runs \"x\";\n"
            "          ^\n"
            "m.pgcdm:8:1: error: expected a declaration (import, type, world, process, obstacle, connect, touching, "
            "initial, annotate), found identifier 'frobnicate'\n"
            "frobnicate;\n"
            "^\n");
}

TEST(ModelParser, ErrorsInAnInlineProgramKeepTheModelsPositions) {
  EXPECT_EQ(parse_errors("type T { }\nprocess P : T on world program {\n  L0: Idle;\n  send(Q ok);\n}\n"),
            "m.pgcdm:4:10: error: expected ',' after the destination, found identifier 'ok'\n"
            "  send(Q ok);\n"
            "         ^\n");
}

TEST(ModelParser, LexicalErrorsAreReportedOnce) {
  EXPECT_EQ(parse_errors("type T { param p = 1 @ 2; }\nprocess P : T on world program { x = 1 $ 2; }\n"),
            "m.pgcdm:1:22: error: invalid character '@'\n"
            "type T { param p = 1 @ 2; }\n"
            "                     ^\n"
            "m.pgcdm:1:24: error: expected ';' at the end of the declaration, found number '2'\n"
            "type T { param p = 1 @ 2; }\n"
            "                       ^\n"
            "m.pgcdm:2:40: error: invalid character '$'\n"
            "process P : T on world program { x = 1 $ 2; }\n"
            "                                       ^\n"
            "m.pgcdm:2:42: error: expected ';' after statement, found number '2'\n"
            "process P : T on world program { x = 1 $ 2; }\n"
            "                                         ^\n");
}

TEST(ModelParser, NestingLimit) {
  const std::string deep = "type T { param p = " + std::string(5000, '(') + "1" + std::string(5000, ')') + "; }\n";
  const std::string errors = parse_errors(deep);
  EXPECT_NE(errors.find("error: expression nested too deeply (more than 200 levels)"), std::string::npos) << errors;
  std::string chain = "type T { param p = 1";
  for (int i = 0; i < 5000; ++i) chain += " + 1";
  EXPECT_NE(parse_errors(chain + "; }\n").find("nested too deeply"), std::string::npos);
  // Deep statements in an inline program hit the program parser's limit.
  const std::string program = "type T { }\nprocess P : T on world program { " + std::string(5000, '{') +
                              std::string(5000, '}') + " }\n";
  EXPECT_NE(parse_errors(program).find("nested too deeply"), std::string::npos);
}

TEST(ModelParser, GarbageNeverCrashes) {
  const char* inputs[] = {"", "type", "type {", "type T { motion", "type T { motion M(", "process P : T on",
                          "world { mount", "annotate P { A0", "process P : T on world program { receive(",
                          "}}}}", "type T { footprint pre = x; }", "initial P { x = }", "\"unterminated",
                          "process P : T on world program {", "type T { motion M(x: scalar in world) { } }"};
  for (const char* input : inputs) {
    Diagnostics diags;
    const auto file = parse_model_text(input, "m.pgcdm", diags);
    EXPECT_EQ(file.has_value(), !diags.has_errors()) << input;
  }
}

}  // namespace
}  // namespace pgcd::frontend::testing

namespace pgcd::frontend::testing {
namespace {

TEST(ModelParser, MotionItemsAppearOnce) {
  EXPECT_EQ(parse_errors("type T { motion M() {\n  pre true;\n  footprint = sphere(root, 1);\n  footprint inv = sphere(root, 2);\n"
                         "  footprint inv = sphere(root, 3);\n  footprint = sphere(root, 4);\n  pre false;\n} }\n"),
            "m.pgcdm:5:3: error: duplicate 'footprint inv' in motion 'M'\n"
            "  footprint inv = sphere(root, 3);\n"
            "  ^\n"
            "m.pgcdm:6:3: error: duplicate 'footprint' in motion 'M'\n"
            "  footprint = sphere(root, 4);\n"
            "  ^\n"
            "m.pgcdm:7:3: error: duplicate 'pre' in motion 'M'\n"
            "  pre false;\n"
            "  ^\n");
}

TEST(ModelParser, RoleFootprintsOverrideTheSharedOne) {
  Diagnostics diags;
  const auto file = parse_model_text("type T { motion M() { footprint inv = sphere(root, 2); footprint = sphere(root, 1); } "
                                     "motion N() { } }\n", "m.pgcdm", diags);
  ASSERT_TRUE(file) << all_diagnostics(diags);
  const MotionDecl& m = file->types[0].motions[0];
  EXPECT_EQ(motion_footprint(m, FootprintRole::Pre)->args[1]->number, 1);
  EXPECT_EQ(motion_footprint(m, FootprintRole::Inv)->args[1]->number, 2);
  EXPECT_EQ(motion_footprint(m, FootprintRole::Post)->args[1]->number, 1);
  EXPECT_EQ(motion_footprint(file->types[0].motions[1], FootprintRole::Pre), nullptr);
}

}  // namespace
}  // namespace pgcd::frontend::testing
