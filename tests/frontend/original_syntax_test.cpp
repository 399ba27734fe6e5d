// What the original PGCD parsers accept and we used to reject: the
// `checkpoint(ids)` statement of the failure-recovery dialect, receives without cases, and trailing
// commas in argument and parameter lists. Each form parses, prints canonically and reads back equal.
#include <gtest/gtest.h>

#include "pgcd/frontend/printer.h"
#include "test_support.h"

namespace pgcd::frontend {
namespace {

using testing::parse_errors;
using testing::parse_ok;

// Parses, prints, and checks that the printed text reads back to an equal AST; returns the print.
std::string round_trip(const std::string& text) {
  const Program p = parse_ok(text);
  const std::string printed = print_program(p);
  const Program again = parse_ok(printed, "printed.pgcd");
  EXPECT_TRUE(ast_equal(p, again)) << printed;
  EXPECT_EQ(print_program(again), printed);
  return printed;
}

// ---------------------------------------------------------------- checkpoint

TEST(Checkpoint, IsAStatementOfItsOwnWithTheIdsAsWritten) {
  const Program p = parse_ok("checkpoint(1);\nC: checkpoint(a, 2, x_1);\ncheckpoint();\ncheckpoint;");
  ASSERT_EQ(p.body.size(), 4u);
  for (const StmtPtr& s : p.body) {
    EXPECT_EQ(s->kind, StmtKind::Checkpoint);
    EXPECT_TRUE(s->args.empty());  // the ids are not expressions: nothing reads them
    EXPECT_TRUE(s->name.empty());
  }
  EXPECT_EQ(p.body[0]->ids, (std::vector<std::string>{"1"}));
  EXPECT_EQ(p.body[1]->ids, (std::vector<std::string>{"a", "2", "x_1"}));
  EXPECT_EQ(p.body[1]->label, "C");
  EXPECT_TRUE(p.body[2]->ids.empty());
  EXPECT_TRUE(p.body[3]->ids.empty());
  EXPECT_EQ(p.body[0]->range.begin.line, 1u);
  EXPECT_EQ(p.body[0]->range.end.col, 14u);  // through the `)`, not the `;`
}

TEST(Checkpoint, PrintsBackAsWritten) {
  EXPECT_EQ(round_trip("checkpoint(1);"), "checkpoint(1);\n");
  // Numbers keep their spelling: an id is a name, not a value.
  EXPECT_EQ(round_trip("checkpoint( 1.50 , b ,);"), "checkpoint(1.50, b);\n");
  EXPECT_EQ(round_trip("checkpoint;"), "checkpoint();\n");
  EXPECT_EQ(round_trip("while (true) { L: checkpoint(7); Idle; }"),
            "while (true) {\n  L: checkpoint(7);\n  Idle();\n}\n");
}

TEST(Checkpoint, SummaryForTraces) {
  const Program p = parse_ok("checkpoint(1, a);");
  EXPECT_EQ(statement_summary(*p.body[0]), "checkpoint(1, a)");
}

TEST(Checkpoint, AMotionNamedCheckpointKeepsItsPrefix) {
  const Program p = parse_ok("m_checkpoint(1, x + 1);");
  ASSERT_EQ(p.body.size(), 1u);
  EXPECT_EQ(p.body[0]->kind, StmtKind::Motion);
  EXPECT_EQ(p.body[0]->name, "checkpoint");
  EXPECT_EQ(round_trip("m_checkpoint(1, x + 1);"), "m_checkpoint(1, x + 1);\n");
}

TEST(Checkpoint, AVariableNamedCheckpointIsStillAssigned) {
  const Program p = parse_ok("checkpoint = 1; checkpoint.x = 2; y = checkpoint;");
  ASSERT_EQ(p.body.size(), 3u);
  EXPECT_EQ(p.body[0]->kind, StmtKind::Assign);
  EXPECT_EQ(p.body[1]->kind, StmtKind::Assign);
  EXPECT_EQ(round_trip("checkpoint = 1;"), "checkpoint = 1;\n");
}

TEST(Checkpoint, IdsAreCompared) {
  const Program a = parse_ok("checkpoint(1);");
  const Program b = parse_ok("checkpoint(2);");
  const Program c = parse_ok("checkpoint(1, 2);");
  EXPECT_FALSE(ast_equal(a, b));
  EXPECT_FALSE(ast_equal(a, c));
  EXPECT_TRUE(ast_equal(a, parse_ok("checkpoint( 1 , );")));
}

TEST(Checkpoint, AnIdIsANameOrANumber) {
  EXPECT_EQ(parse_errors("checkpoint(\"a\");"),
            "test.pgcd:1:12: error: expected a checkpoint id (a name or a number), found string literal\n"
            "checkpoint(\"a\");\n"
            "           ^\n");
  EXPECT_EQ(parse_errors("checkpoint(a + 1);"),
            "test.pgcd:1:14: error: expected ')' after the checkpoint ids, found '+'\n"
            "checkpoint(a + 1);\n"
            "             ^\n");
  EXPECT_NE(parse_errors("checkpoint(,);").find("expected a checkpoint id"), std::string::npos);
  EXPECT_NE(parse_errors("checkpoint(1) skip;").find("expected ';' after statement"), std::string::npos);
}

// ---------------------------------------------------------------- receives without cases

TEST(EmptyReceive, ParsesInEveryDialect) {
  const Program p = parse_ok("receive(A, Idle) { }\nreceive(Idle) {}\nreceive( m_Idle ){ };\nreceive(id_B, Wait(2)) {}");
  ASSERT_EQ(p.body.size(), 4u);
  for (const StmtPtr& s : p.body) {
    EXPECT_EQ(s->kind, StmtKind::Receive);
    EXPECT_TRUE(s->cases.empty());
  }
  EXPECT_EQ(p.body[0]->sender, "A");
  EXPECT_FALSE(p.body[1]->sender);
  EXPECT_EQ(p.body[2]->name, "Idle");
  EXPECT_EQ(p.body[3]->sender, "B");
  EXPECT_EQ(p.body[3]->args.size(), 1u);
}

TEST(EmptyReceive, PrintsAsAnEmptyBlock) {
  EXPECT_EQ(round_trip("receive(A, Idle) { }"), "receive(A, Idle) {}\n");
  EXPECT_EQ(round_trip("receive(Idle) { case a() => receive(B, Wait(1)) { } }"),
            "receive(Idle) {\n  case a() => {\n    receive(B, Wait(1)) {}\n  }\n}\n");
}

TEST(EmptyReceive, ABrokenCaseIsStillAnError) {
  EXPECT_NE(parse_errors("receive(Idle) { case => skip; }").find("expected a message label"), std::string::npos);
  EXPECT_NE(parse_errors("receive(Idle) { skip; }").find("expected 'case' or '}' in receive"), std::string::npos);
}

// ---------------------------------------------------------------- trailing commas

TEST(TrailingCommas, MotionArguments) {
  const Program p = parse_ok("Idle(1,); Go(1, x,); m_Wait(2 ,);");
  ASSERT_EQ(p.body.size(), 3u);
  EXPECT_EQ(p.body[0]->args.size(), 1u);
  EXPECT_EQ(p.body[1]->args.size(), 2u);
  EXPECT_EQ(p.body[2]->name, "Wait");
  EXPECT_EQ(p.body[2]->args.size(), 1u);
  EXPECT_EQ(round_trip("Idle(1,);"), "Idle(1);\n");
}

TEST(TrailingCommas, CaseParametersAndWaitingMotion) {
  const Program p = parse_ok("receive(A, Wait(1,)) { case c(x,) => skip; case d(x, y,) => skip; }");
  const Stmt& r = *p.body[0];
  EXPECT_EQ(r.args.size(), 1u);
  ASSERT_EQ(r.cases.size(), 2u);
  EXPECT_EQ(r.cases[0].params, (std::vector<std::string>{"x"}));
  EXPECT_EQ(r.cases[1].params, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(round_trip("receive(A, Idle) { case c(x,) => print(x,); }"),
            "receive(A, Idle) {\n  case c(x) => {\n    print(x);\n  }\n}\n");
}

TEST(TrailingCommas, CallPrintAndSendArguments) {
  const Program p = parse_ok("x = Pnt(1, 2, 3,); y = f(a,) + sin(x,); print(\"a\", x,); send(B, m, 1, 2,);");
  ASSERT_EQ(p.body.size(), 4u);
  EXPECT_EQ(p.body[0]->value->args.size(), 3u);
  EXPECT_EQ(p.body[1]->value->args[0]->args.size(), 1u);
  EXPECT_EQ(p.body[2]->args.size(), 2u);
  EXPECT_EQ(p.body[3]->args.size(), 2u);
  EXPECT_EQ(round_trip("x = Pnt(1, 2, 3,);"), "x = Pnt(1, 2, 3);\n");
}

TEST(TrailingCommas, OnlyOneAndNeverAlone) {
  EXPECT_NE(parse_errors("Idle(,);").find("expected expression, found ','"), std::string::npos);
  EXPECT_NE(parse_errors("Idle(1,,);").find("expected expression, found ','"), std::string::npos);
  EXPECT_NE(parse_errors("x = f(,);").find("expected expression, found ','"), std::string::npos);
  EXPECT_NE(parse_errors("receive(Idle) { case c(,) => skip; }").find("expected a parameter name"),
            std::string::npos);
  EXPECT_NE(parse_errors("print(1,,);").find("expected expression, found ','"), std::string::npos);
}

}  // namespace
}  // namespace pgcd::frontend
