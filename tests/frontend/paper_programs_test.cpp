// The four Table 2 programs (fact sheet §4) parse with the expected statement structure.
#include <gtest/gtest.h>

#include "pgcd/frontend/printer.h"
#include "test_support.h"

namespace pgcd::frontend {
namespace {

using testing::parse_file_ok;
using testing::source_root;

// "A7" (appended, not `"A" + std::to_string(i)`, on which GCC 12 warns falsely: PR 105651).
std::string label_name(char process, std::size_t index) {
  std::string name(1, process);
  name += std::to_string(index);
  return name;
}

Program model(const std::string& relative) { return parse_file_ok(source_root() / "models" / relative); }

// The labelled statements in source order, as "label=summary".
void collect_labels(const Stmt& s, std::vector<std::string>& out) {
  if (s.label) out.push_back(*s.label + "=" + statement_summary(s));
  for (const StmtPtr& inner : s.stmts) collect_labels(*inner, out);
  for (const ReceiveCase& c : s.cases) collect_labels(*c.body, out);
  if (s.body) collect_labels(*s.body, out);
  if (s.else_body) collect_labels(*s.else_body, out);
}

std::vector<std::string> labels(const Program& p) {
  std::vector<std::string> out;
  for (const StmtPtr& s : p.body) collect_labels(*s, out);
  return out;
}

std::vector<std::string> summaries(const Program& p) {
  std::vector<std::string> out;
  for (const StmtPtr& s : p.body) out.push_back(statement_summary(*s));
  return out;
}

TEST(PaperPrograms, FetchArmLoopsOverAReceiveWithThreeCases) {
  Program arm = model("fetch/arm.pgcd");
  ASSERT_EQ(arm.body.size(), 1u);
  const Stmt& loop = *arm.body[0];
  ASSERT_EQ(loop.kind, StmtKind::While);
  EXPECT_EQ(loop.cond->kind, ExprKind::Bool);
  EXPECT_TRUE(loop.cond->boolean);
  ASSERT_EQ(loop.body->kind, StmtKind::Block);
  ASSERT_EQ(loop.body->stmts.size(), 1u);
  const Stmt& receive = *loop.body->stmts[0];
  ASSERT_EQ(receive.kind, StmtKind::Receive);
  EXPECT_EQ(receive.label, "A0");
  EXPECT_EQ(receive.name, "Idle");
  EXPECT_FALSE(receive.sender);
  ASSERT_EQ(receive.cases.size(), 3u);
  EXPECT_EQ(receive.cases[0].message, "fold");
  EXPECT_EQ(receive.cases[1].message, "grab");
  EXPECT_EQ(receive.cases[1].params, (std::vector<std::string>{"loc"}));
  EXPECT_EQ(receive.cases[2].message, "done");
  const Stmt& done = *receive.cases[2].body->stmts[0];
  EXPECT_EQ(done.kind, StmtKind::Exit);
  EXPECT_EQ(labels(arm), (std::vector<std::string>{"A0=receive(Idle)", "A1=Fold()", "A2=Grab(Pnt(2.2, 0, 0))"}));
  EXPECT_EQ(statement_summary(*receive.cases[0].body->stmts[1]), "send(C, folded, 0)");
}

TEST(PaperPrograms, FetchCart) {
  Program cart = model("fetch/cart.pgcd");
  EXPECT_EQ(summaries(cart), (std::vector<std::string>{
                                 "send(A, fold, 0)",
                                 "receive(Idle)",
                                 "while (sqrt((C_x - 2) ** 2 + (C_y - 0) ** 2) > 0.1)",
                                 "send(A, grab, Pnt(2.2, 0, 0))",
                                 "receive(Idle)",
                                 "send(A, fold, 0)",
                                 "receive(Idle)",
                                 "while (sqrt(C_x ** 2 + (C_y - 0) ** 2) > 0.1)",
                                 "send(A, done, 0)",
                             }));
  EXPECT_EQ(labels(cart), (std::vector<std::string>{
                              "C0=receive(Idle)", "C1=MoveFromTo(Pnt(0, 0, 0), Pnt(2, 0, 0))", "C2=receive(Idle)",
                              "C3=receive(Idle)", "C4=MoveFromTo(Pnt(2, 0, 0), Pnt(0, 0, 0))"}));
}

TEST(PaperPrograms, Handover) {
  EXPECT_EQ(labels(model("handover/arm.pgcd")),
            (std::vector<std::string>{"A0=receive(Idle)",
                                      "A1=SetAngleCantilever(-2.2689280275926285, 2.0943951023931953)",
                                      "A2=SetAngleAnchorPoint(2.2689280275926285, -0.3490658503988659)",
                                      "A3=Grip(9.5)", "A4=RetractArm()", "A5=Idle()"}));
  EXPECT_EQ(summaries(model("handover/cart.pgcd")),
            (std::vector<std::string>{"MoveCart(0, 0, 0, 0.3)", "receive(Idle)", "send(Arm, OK, 1)", "receive(Idle)",
                                      "send(Carrier, OK, 1)", "MoveCart(0.3, 0, 0, -0.3)"}));
  EXPECT_EQ(labels(model("handover/carrier.pgcd")),
            (std::vector<std::string>{"C0=MoveCart(0, 0, 0, 0.5)", "C1=receive(Idle)", "C2=MoveCart(0.5, 0, 0, -0.5)"}));
}

TEST(PaperPrograms, TwistAndTurn) {
  Program arm = model("twist-and-turn/arm.pgcd");
  ASSERT_EQ(arm.body.size(), 7u);
  EXPECT_EQ(labels(arm)[1],
            "A1=RotateAndGrab(0, -2.2689280275926285, 2.2689280275926285, 0, 2.0943951023931953, -0.3490658503988659)");
  // The literal 1.7443951023931953 is the double whose shortest spelling ends in ...954 (and neither
  // is 2π/3 - 0.35 computed in doubles, ...952: fact sheet §6 item 2).
  EXPECT_EQ(arm.body[4]->args[1]->number, 1.7443951023931953);
  EXPECT_EQ(labels(arm)[3],
            "A3=Rotate(0, 1.7443951023931954, -0.3490658503988659, 1.5707963267948966, -1.7443951023931954, "
            "0.3490658503988659)");
  EXPECT_EQ(summaries(model("twist-and-turn/cart.pgcd")),
            (std::vector<std::string>{"send(Arm, OK, 1)", "receive(Idle)", "send(Carrier, OK, 1)", "send(Arm, OK, 1)",
                                      "SetAngleCart(1.5707963267948966)", "receive(Idle)", "send(Arm, OK, 1)",
                                      "Idle()"}));
  EXPECT_EQ(labels(model("twist-and-turn/carrier.pgcd")),
            (std::vector<std::string>{"C0=receive(Idle)", "C1=Swipe(0, 0, 0, 0.5, 1.5707963267948966)", "C2=Idle()"}));
}

TEST(PaperPrograms, Underpass) {
  const std::vector<std::string> arm = labels(model("underpass/arm.pgcd"));
  ASSERT_EQ(arm.size(), 12u);
  for (std::size_t i = 0; i < arm.size(); ++i) EXPECT_EQ(arm[i].substr(0, arm[i].find('=')), label_name('A', i));
  EXPECT_EQ(arm[6], "A6=SetAngleCantilever(2.0943951023931953, 0.8726646259971648)");  // …477 is the same double
  EXPECT_EQ(arm[11], "A11=RetractArm()");
  const std::vector<std::string> carrier = labels(model("underpass/carrier.pgcd"));
  ASSERT_EQ(carrier.size(), 10u);
  EXPECT_EQ(carrier[7], "C7=StrafeCart(1.023553390594, 0.353553390594, 1.5707963267948966, -0.085)");
  EXPECT_EQ(carrier[9], "C9=MoveCart(1.108553390594, 0.353553390594, 1.5707963267948966, 0.7)");
}

TEST(PaperPrograms, UnderpassCartIdlesExactly13Times) {
  for (const auto& [file, count] : std::vector<std::pair<std::filesystem::path, int>>{
           {source_root() / "models/underpass/cart.pgcd", 13},
           {source_root() / "tests/corpus/programs/underpass-cart-12-idles.pgcd", 12},
           {source_root() / "tests/corpus/programs/underpass-cart-14-idles.pgcd", 14}}) {
    Program cart = parse_file_ok(file);
    ASSERT_EQ(cart.body.size(), static_cast<std::size_t>(count)) << file;
    for (int i = 0; i < count; ++i) {
      EXPECT_EQ(cart.body[i]->kind, StmtKind::Motion);
      EXPECT_EQ(cart.body[i]->name, "Idle");
      EXPECT_EQ(cart.body[i]->label, label_name('B', static_cast<std::size_t>(i)));
    }
  }
}

TEST(PaperPrograms, LiteralConstantsAreExact) {
  Program arm = model("handover/arm.pgcd");
  const Stmt& a2 = *arm.body[2];
  ASSERT_EQ(a2.args.size(), 2u);
  EXPECT_EQ(a2.args[0]->number, 2.2689280275926285);
  ASSERT_EQ(a2.args[1]->kind, ExprKind::Unary);  // negative literals are unary minus
  EXPECT_EQ(a2.args[1]->args[0]->number, 0.3490658503988659);
}

}  // namespace
}  // namespace pgcd::frontend
