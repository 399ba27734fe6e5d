// Each semantic error of docs/model-language.md §7, with its exact diagnostic.
#include <gtest/gtest.h>

#include <fstream>

#include "model_test_support.h"

namespace pgcd::frontend::testing {
namespace {

// A small valid type to build the error cases on.
constexpr const char* kRobot = R"(type Bot {
  param h = 0.1;
  state x between -1 and 1;
  input load;
  frame pose = root * translate(x, 0, 0);
  mount top = pose * translate(0, 0, h);
  footprint own = cylinder(pose, 0.1, h);
  motion Idle() { modifies; }
  motion Go(d: scalar, target: point in world) { modifies x; post x == d && dist(origin(pose), target) <= 1; }
}
)";

std::string with_robot(const std::string& rest) { return std::string(kRobot) + rest; }

TEST(ModelCheck, ValidBaseModelChecks) {
  const auto checked = check_text(with_robot("process P : Bot on world program { L0: Idle; Go(1, Pnt(0, 0, 0)); }\n"));
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
  EXPECT_TRUE(checked->diags.all().empty()) << all_diagnostics(checked->diags);
}

TEST(ModelCheck, UnknownName) {
  EXPECT_EQ(check_errors("type T { state x; invariant x <= y; }\n"),
            "test.pgcdm:1:34: error: unknown name 'y'\n"
            "type T { state x; invariant x <= y; }\n"
            "                                 ^\n");
}

TEST(ModelCheck, ProcessTypeNeedsAnOwnFootprint) {
  EXPECT_EQ(check_errors("type T { state x; }\nprocess P : T on world program { skip; }\n"),
            "test.pgcdm:2:13: error: type 'T' has no own footprint; a process needs one (footprint own = ...)\n"
            "process P : T on world program { skip; }\n"
            "            ^\n");
}

TEST(ModelCheck, UnknownFunctionAndType) {
  EXPECT_EQ(check_errors("type T { param p = foo(1); }\nprocess P : U on world program { skip; }\n"),
            "test.pgcdm:1:20: error: unknown function 'foo'\n"
            "type T { param p = foo(1); }\n"
            "                   ^\n"
            "test.pgcdm:2:13: error: unknown type 'U'\n"
            "process P : U on world program { skip; }\n"
            "            ^\n");
}

TEST(ModelCheck, Arity) {
  EXPECT_EQ(check_errors("type T { param p = dist(1, 2, 3); shape s(a) = sphere(root, a); footprint own = s(1, 2); }\n"),
            "test.pgcdm:1:20: error: 'dist' takes 2 arguments, got 3\n"
            "type T { param p = dist(1, 2, 3); shape s(a) = sphere(root, a); footprint own = s(1, 2); }\n"
            "                   ^\n"
            "test.pgcdm:1:81: error: 's' takes 1 argument, got 2\n"
            "type T { param p = dist(1, 2, 3); shape s(a) = sphere(root, a); footprint own = s(1, 2); }\n"
            "                                                                                ^\n");
}

TEST(ModelCheck, SortsPointVectorScalar) {
  EXPECT_EQ(check_errors("type T { state x; def p = point(1, 2, 3); invariant x + p > 0; def v = p - p; "
                         "invariant norm(p) > 0; invariant dot(v, v) > 0; }\n"),
            "test.pgcdm:1:57: error: cannot apply '+' to a scalar and a point\n"
            "type T { state x; def p = point(1, 2, 3); invariant x + p > 0; def v = p - p; invariant norm(p) > 0; invariant dot(v, v) > 0; }\n"
            "                                                        ^\n"
            "test.pgcdm:1:94: error: expected a vector, found a point\n"
            "type T { state x; def p = point(1, 2, 3); invariant x + p > 0; def v = p - p; invariant norm(p) > 0; invariant dot(v, v) > 0; }\n"
            "                                                                                             ^\n");
}

TEST(ModelCheck, FormulaExpected) {
  EXPECT_EQ(check_errors("type T { state x; invariant x + 1; footprint own = x; }\n"),
            "test.pgcdm:1:29: error: expected a formula, found a scalar\n"
            "type T { state x; invariant x + 1; footprint own = x; }\n"
            "                            ^\n"
            "test.pgcdm:1:52: error: expected a shape, found a scalar\n"
            "type T { state x; invariant x + 1; footprint own = x; }\n"
            "                                                   ^\n");
}

TEST(ModelCheck, ModifiesAnotherComponentsVariable) {
  EXPECT_EQ(check_errors("type T { state x; input w; motion M() { modifies x, Cart.x, w, z; } }\n"),
            "test.pgcdm:1:53: error: 'Cart.x' is a variable of another component; a motion of 'T' may modify only "
            "its own state variables\n"
            "type T { state x; input w; motion M() { modifies x, Cart.x, w, z; } }\n"
            "                                                    ^\n"
            "test.pgcdm:1:61: error: 'w' is an input of 'T', not a state variable; a motion cannot modify it\n"
            "type T { state x; input w; motion M() { modifies x, Cart.x, w, z; } }\n"
            "                                                            ^\n"
            "test.pgcdm:1:64: error: 'z' is not a state variable of 'T'\n"
            "type T { state x; input w; motion M() { modifies x, Cart.x, w, z; } }\n"
            "                                                               ^\n");
}

TEST(ModelCheck, AttachmentCycle) {
  EXPECT_EQ(check_errors(with_robot("process A : Bot on B.top program { skip; }\n"
                                    "process B : Bot on A.top program { skip; }\n")),
            "test.pgcdm:11:20: error: attachment cycle: 'A' is on 'B', which is on 'A'\n"
            "process A : Bot on B.top program { skip; }\n"
            "                   ^\n");
}

TEST(ModelCheck, PlacesMustExist) {
  EXPECT_EQ(check_errors(with_robot("process A : Bot on world.m9 program { skip; }\n"
                                    "process B : Bot on A.pose program { skip; }\n"
                                    "process C : Bot on Z.top program { skip; }\n")),
            "test.pgcdm:11:26: error: the world has no mount 'm9'\n"
            "process A : Bot on world.m9 program { skip; }\n"
            "                         ^\n"
            "test.pgcdm:12:22: error: 'A' (type 'Bot') has no mount 'pose'\n"
            "process B : Bot on A.pose program { skip; }\n"
            "                     ^\n"
            "test.pgcdm:13:20: error: unknown process 'Z'\n"
            "process C : Bot on Z.top program { skip; }\n"
            "                   ^\n");
}

TEST(ModelCheck, AnnotationOnAMissingLabel) {
  EXPECT_EQ(check_errors(with_robot("process P : Bot on world program { L0: Idle; L1: Go(1, Pnt(0, 0, 0)); }\n"
                                    "annotate P { L0, L1: x == 0; L7: true; }\n")),
            "test.pgcdm:12:30: error: the program of 'P' has no label 'L7'\n"
            "annotate P { L0, L1: x == 0; L7: true; }\n"
            "                             ^\n");
}

// Annotations hold where a motion starts: one at a skip or a checkpoint would never be checked, and a
// user would believe it verified.
TEST(ModelCheck, AnnotationOffAMotionPoint) {
  EXPECT_EQ(check_errors(with_robot("process P : Bot on world program { L0: skip; L1: checkpoint(1); L2: Idle; }\n"
                                    "annotate P { L0: x == 0; L1: x == 0; L2: x == 0; }\n")),
            "test.pgcdm:12:14: error: the label 'L0' of 'P' is not at a motion or a receive: an annotation there "
            "would never be checked\n"
            "annotate P { L0: x == 0; L1: x == 0; L2: x == 0; }\n"
            "             ^\n"
            "test.pgcdm:12:26: error: the label 'L1' of 'P' is not at a motion or a receive: an annotation there "
            "would never be checked\n"
            "annotate P { L0: x == 0; L1: x == 0; L2: x == 0; }\n"
            "                         ^\n");
}

TEST(ModelCheck, MotionCallWithNoSuchPrimitive) {
  EXPECT_EQ(check_errors(with_robot("process P : Bot on world program {\n"
                                    "  Jump(2);\n"
                                    "  receive(Wait) { case go() => Go(1); }\n"
                                    "}\n")),
            "test.pgcdm:12:3: error: process 'P' (type 'Bot') has no motion primitive 'Jump'\n"
            "  Jump(2);\n"
            "  ^\n"
            "test.pgcdm:13:3: error: process 'P' (type 'Bot') has no motion primitive 'Wait'\n"
            "  receive(Wait) { case go() => Go(1); }\n"
            "  ^\n"
            "test.pgcdm:13:32: error: motion primitive 'Go' takes 2 arguments, got 1\n"
            "  receive(Wait) { case go() => Go(1); }\n"
            "                               ^\n");
}

// `checkpoint(...)` is the zero-time statement of the failure-recovery dialect (SEMANTICS §2); with a
// motion primitive of that name in the type it would mean something else with and without the model.
TEST(ModelCheck, CheckpointStatementAgainstAMotionNamedCheckpoint) {
  const std::string type = "type T {\n  state x;\n  footprint own = sphere(root, 1);\n  motion checkpoint(n: scalar) { modifies; }\n}\n";
  EXPECT_EQ(check_errors(type + "process P : T on world program { checkpoint(1); }\n"),
            "test.pgcdm:6:34: error: 'checkpoint(...)' is the zero-time checkpoint statement, but type 'T' of "
            "process 'P' also has a motion primitive 'checkpoint': write 'm_checkpoint(...)' to run the motion\n"
            "process P : T on world program { checkpoint(1); }\n"
            "                                 ^\n");
  const auto motion = check_text(type + "process P : T on world program { m_checkpoint(1); }\n");
  EXPECT_TRUE(motion->info) << all_diagnostics(motion->diags);
}

TEST(ModelCheck, CheckpointStatementNeedsNoMotion) {
  const auto checked = check_text(with_robot("process P : Bot on world program { checkpoint(1, a); Idle; receive(Idle) {} }\n"));
  EXPECT_TRUE(checked->info) << all_diagnostics(checked->diags);
  EXPECT_TRUE(checked->diags.all().empty()) << all_diagnostics(checked->diags);
}

TEST(ModelCheck, DuplicateDefinitions) {
  EXPECT_EQ(check_errors("type T { state x; param x = 1; }\ntype T { }\n"),
            "test.pgcdm:2:6: error: duplicate definition of type 'T'\n"
            "type T { }\n"
            "     ^\n"
            "test.pgcdm:1:6: note: previous definition is here\n"
            "type T { state x; param x = 1; }\n"
            "     ^\n"
            "test.pgcdm:1:25: error: duplicate definition of parameter 'x'\n"
            "type T { state x; param x = 1; }\n"
            "                        ^\n"
            "test.pgcdm:1:16: note: previous definition is here\n"
            "type T { state x; param x = 1; }\n"
            "               ^\n");
}

TEST(ModelCheck, DuplicateProcessesAndOverridesOfNonRedefinableMembers) {
  EXPECT_EQ(check_errors(with_robot("type Bot2 extends Bot { param h = 0.2; state x; }\n"
                                    "process P : Bot2 on world program { skip; }\n"
                                    "process P : Bot on world program { skip; }\n")),
            "test.pgcdm:11:46: error: duplicate definition of state variable 'x'\n"
            "type Bot2 extends Bot { param h = 0.2; state x; }\n"
            "                                             ^\n"
            "test.pgcdm:3:9: note: previous definition is here\n"
            "  state x between -1 and 1;\n"
            "        ^\n"
            "test.pgcdm:13:9: error: duplicate definition of process 'P'\n"
            "process P : Bot on world program { skip; }\n"
            "        ^\n"
            "test.pgcdm:12:9: note: previous definition is here\n"
            "process P : Bot2 on world program { skip; }\n"
            "        ^\n");
}

TEST(ModelCheck, InheritanceBindsLate) {
  // A derived parameter changes the base's frames.
  const auto checked = check_text(with_robot("type Tall extends Bot { param h = 0.5; }\n"
                                             "process P : Tall on world program { skip; }\n"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const ResolvedProcess* p = checked->info->process("P");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->type->chain.size(), 2u);
  EXPECT_DOUBLE_EQ(p->param_values.at("h")->number, 0.5);
  EXPECT_EQ(p->type->motions.size(), 2u);
}

TEST(ModelCheck, InheritanceCycleAndUnknownBase) {
  EXPECT_EQ(check_errors("type A extends B { }\ntype B extends A { }\ntype C extends Z { }\n"),
            "test.pgcdm:1:6: error: inheritance cycle: type 'A' extends itself\n"
            "type A extends B { }\n"
            "     ^\n"
            "test.pgcdm:3:16: error: unknown type 'Z'\n"
            "type C extends Z { }\n"
            "               ^\n");
}

TEST(ModelCheck, FrameProductsNameAFrameOnlyFirst) {
  EXPECT_EQ(check_errors("type T { frame f = root * rotz(1); frame g = rotz(1) * f; }\n"),
            "test.pgcdm:1:56: error: only the first factor of a frame product may name a frame; the others must be "
            "translate, rotx, roty or rotz\n"
            "type T { frame f = root * rotz(1); frame g = rotz(1) * f; }\n"
            "                                                       ^\n");
}

TEST(ModelCheck, ConnectTouchingInitial) {
  EXPECT_EQ(check_errors(with_robot("process P : Bot on world program { skip; }\n"
                                    "process Q : Bot on P.top program { skip; }\n"
                                    "connect P.load to Q.x;\n"
                                    "touching P, R;\n"
                                    "initial P { x = 0; y = 1; }\n")),
            "test.pgcdm:13:11: error: 'load' is not a state variable of 'P'\n"
            "connect P.load to Q.x;\n"
            "          ^\n"
            "test.pgcdm:13:21: error: 'x' is not an input of 'Q'\n"
            "connect P.load to Q.x;\n"
            "                    ^\n"
            "test.pgcdm:14:13: error: unknown process or obstacle 'R'\n"
            "touching P, R;\n"
            "            ^\n"
            "test.pgcdm:15:20: error: 'y' is not a state variable of 'P'\n"
            "initial P { x = 0; y = 1; }\n"
            "                   ^\n");
}

TEST(ModelCheck, QualifiedNamesInAnnotations) {
  const auto ok = check_text(with_robot("process P : Bot on world program { L0: Idle; }\n"
                                        "process Q : Bot on P.top program { M0: Idle; }\n"
                                        "annotate Q { M0: x == 0 && P.x == P.h && dist(origin(P.top), origin(world)) >= 0; }\n"));
  EXPECT_TRUE(ok->info) << all_diagnostics(ok->diags);
  EXPECT_EQ(check_errors(with_robot("process P : Bot on world program { L0: Idle; }\n"
                                    "annotate P { L0: P.q == 0 && Z.x == 0; }\n")),
            "test.pgcdm:12:18: error: process 'P' has no variable, parameter, definition or frame 'q'\n"
            "annotate P { L0: P.q == 0 && Z.x == 0; }\n"
            "                 ^\n"
            "test.pgcdm:12:30: error: unknown process 'Z'\n"
            "annotate P { L0: P.q == 0 && Z.x == 0; }\n"
            "                             ^\n");
}

TEST(ModelCheck, SortsAreRecorded) {
  const auto checked = check_text(with_robot("process P : Bot on world program { skip; }\n"));
  ASSERT_TRUE(checked->info) << all_diagnostics(checked->diags);
  const ResolvedType& bot = checked->info->types.at("Bot");
  EXPECT_EQ(checked->info->sorts.at(bot.own->shape.get()), Sort::Shape);
  EXPECT_EQ(checked->info->sorts.at(bot.frame_by_name.at("top")->value.get()), Sort::Frame);
  const MotionDecl& go = *bot.motions.at("Go");
  EXPECT_EQ(checked->info->sorts.at(go.post.get()), Sort::Bool);
  EXPECT_EQ(checked->info->sorts.at(go.post->args[1]->args[0].get()), Sort::Scalar);  // dist(...)
  EXPECT_EQ(checked->info->sorts.at(go.post->args[1]->args[0]->args[0].get()), Sort::Point);  // origin(pose)
}

// Imports are resolved relative to the importing file; a cycle is an error at the import.
TEST(ModelImports, RelativeAndCycles) {
  const auto dir = std::filesystem::temp_directory_path() / ("pgcd-model-imports-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "lib");
  std::ofstream(dir / "lib" / "a.pgcdm") << "import \"b.pgcdm\";\ntype A extends B { }\n";
  std::ofstream(dir / "lib" / "b.pgcdm") << "type B { state x; footprint own = sphere(root, 1); }\n";
  std::ofstream(dir / "main.pgcdm") << "import \"lib/a.pgcdm\";\nprocess P : A on world program { skip; }\n";
  const auto ok = load_and_check((dir / "main.pgcdm").string());
  EXPECT_TRUE(ok->info) << all_diagnostics(ok->diags);
  EXPECT_EQ(ok->model->files.size(), 3u);

  std::ofstream(dir / "lib" / "b.pgcdm") << "import \"a.pgcdm\";\ntype B { state x; }\n";
  const auto cyclic = load_and_check((dir / "main.pgcdm").string());
  EXPECT_FALSE(cyclic->model);
  const std::string b = (dir / "lib" / "b.pgcdm").string();
  EXPECT_EQ(all_diagnostics(cyclic->diags),
            b + ":1:8: error: import cycle: 'a.pgcdm' imports this file, directly or through other files\n"
            "import \"a.pgcdm\";\n"
            "       ^\n");

  std::ofstream(dir / "lib" / "b.pgcdm") << "type B { }\nprocess Q : B on world program { skip; }\n";
  const auto system_in_import = load_and_check((dir / "main.pgcdm").string());
  EXPECT_FALSE(system_in_import->model);
  EXPECT_NE(all_diagnostics(system_in_import->diags).find("error: a process in an imported file; only types may be imported"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ModelImports, MissingProgramFile) {
  const std::string errors = check_errors(with_robot("process P : Bot on world runs \"nowhere.pgcd\";\n"),
                                          "/tmp/pgcd-no-such-dir/test.pgcdm");
  EXPECT_EQ(errors,
            "/tmp/pgcd-no-such-dir/test.pgcdm:11:31: error: cannot read '/tmp/pgcd-no-such-dir/nowhere.pgcd': No such "
            "file or directory\n"
            "process P : Bot on world runs \"nowhere.pgcd\";\n"
            "                              ^\n");
}

}  // namespace
}  // namespace pgcd::frontend::testing

namespace pgcd::frontend::testing {
namespace {

TEST(ModelCheck, StartTakesAStateVariable) {
  EXPECT_TRUE(check_text("type T { state x; motion M(d: scalar) { inv x >= start(x); post x == start(x) + d; } }\n")->info);
  EXPECT_EQ(check_errors("type T { state x; param p = 1; motion M(d: scalar) { post start(p) == 0 && start(d) == 0; } }\n"),
            "test.pgcdm:1:59: error: the argument of 'start' must be one of the component's state variables\n"
            "type T { state x; param p = 1; motion M(d: scalar) { post start(p) == 0 && start(d) == 0; } }\n"
            "                                                          ^\n"
            "test.pgcdm:1:76: error: the argument of 'start' must be one of the component's state variables\n"
            "type T { state x; param p = 1; motion M(d: scalar) { post start(p) == 0 && start(d) == 0; } }\n"
            "                                                                           ^\n");
}

}  // namespace
}  // namespace pgcd::frontend::testing
