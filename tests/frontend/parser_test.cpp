// Dialect features (fact sheet §8) and expression precedence.
#include <gtest/gtest.h>

#include "pgcd/frontend/printer.h"
#include "test_support.h"

namespace pgcd::frontend {
namespace {

using testing::parse_errors;
using testing::parse_ok;

// A fully parenthesised prefix form that shows the tree: (+ 1 (* 2 3)).
std::string sexpr(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Number: return format_number(e.number);
    case ExprKind::Bool: return e.boolean ? "#t" : "#f";
    case ExprKind::String: return "\"" + e.text + "\"";
    case ExprKind::Ident: return e.text;
    case ExprKind::Unary: return std::string("(") + spelling(e.unary_op) + " " + sexpr(*e.args[0]) + ")";
    case ExprKind::Binary:
      return std::string("(") + spelling(e.binary_op) + " " + sexpr(*e.args[0]) + " " + sexpr(*e.args[1]) + ")";
    case ExprKind::Call: {
      std::string out = "(call " + e.text;
      for (const ExprPtr& a : e.args) {
        out += ' ';
        out += sexpr(*a);
      }
      return out + ")";
    }
    case ExprKind::Field: return "(. " + sexpr(*e.args[0]) + " " + e.text + ")";
  }
  return "?";
}

// The tree of the right-hand side of `x = <text>;`.
std::string rhs(const std::string& text) {
  Program p = parse_ok("x = " + text + ";");
  if (p.body.size() != 1 || p.body[0]->kind != StmtKind::Assign) return "<no assignment>";
  return sexpr(*p.body[0]->value);
}

TEST(Precedence, ArithmeticIsConventional) {
  EXPECT_EQ(rhs("1 + 2 * 3"), "(+ 1 (* 2 3))");
  EXPECT_EQ(rhs("1 - 2 - 3"), "(- (- 1 2) 3)");
  EXPECT_EQ(rhs("8 / 4 % 3 * 2"), "(* (% (/ 8 4) 3) 2)");
  EXPECT_EQ(rhs("(1 + 2) * 3"), "(* (+ 1 2) 3)");
}

TEST(Precedence, PowerIsRightAssociativeAndBindsTighterThanUnaryMinus) {
  EXPECT_EQ(rhs("-2 ** 2"), "(- (** 2 2))");  // v1 gave (-2)**2 = 4
  EXPECT_EQ(rhs("2 ** 3 ** 2"), "(** 2 (** 3 2))");  // v1 gave (2**3)**2 = 64
  EXPECT_EQ(rhs("2 ** -1"), "(** 2 (- 1))");
  EXPECT_EQ(rhs("a * b ** 2"), "(* a (** b 2))");
}

TEST(Precedence, LogicSitsBelowComparisons) {
  EXPECT_EQ(rhs("a > 1 && b < 2"), "(&& (> a 1) (< b 2))");  // needed parentheses in v1
  EXPECT_EQ(rhs("a || b && c"), "(|| a (&& b c))");
  EXPECT_EQ(rhs("!a == b"), "(== (! a) b)");
  EXPECT_EQ(rhs("a + 1 <= b * 2 != c"), "(!= (<= (+ a 1) (* b 2)) c)");
  EXPECT_EQ(rhs("a || b || c"), "(|| (|| a b) c)");
}

TEST(Expressions, LiteralsCallsAndFields) {
  EXPECT_EQ(rhs("true"), "#t");
  EXPECT_EQ(rhs("false"), "#f");
  EXPECT_EQ(rhs("trueValue"), "trueValue");  // an identifier, not `true` followed by junk
  EXPECT_EQ(rhs("falsey && true"), "(&& falsey #t)");
  EXPECT_EQ(rhs("\"hi\""), "\"hi\"");
  EXPECT_EQ(rhs("atan2(sin(a), cos(b)) + abs(-1) + sqrt(tan(2))"),
            "(+ (+ (call atan2 (call sin a) (call cos b)) (call abs (- 1))) (call sqrt (call tan 2)))");
  EXPECT_EQ(rhs("Pnt(2.2, 0, 0)"), "(call Pnt 2.2 0 0)");
  EXPECT_EQ(rhs("Vec()"), "(call Vec)");
  EXPECT_EQ(rhs("pose.x + f(1).y.z"), "(+ (. pose x) (. (. (call f 1) y) z))");
  EXPECT_EQ(rhs(".5 + 1e-3"), "(+ 0.5 0.001)");
}

TEST(Expressions, DictLiteralIsADictCall) {
  EXPECT_EQ(rhs("{\"x\": 1, \"y\": 0.5}"), "(call Dict \"x\" 1 \"y\" 0.5)");
  EXPECT_EQ(rhs("{x: {}}"), "(call Dict \"x\" (call Dict))");
}

TEST(Statements, SimpleStatementsV1) {
  Program p = parse_ok("skip; x = 1; print(\"a\", x); exit(0); exit; Fold; Fold(); Grab(Pnt(1, 2, 3));");
  ASSERT_EQ(p.body.size(), 8u);
  EXPECT_EQ(p.body[0]->kind, StmtKind::Skip);
  EXPECT_EQ(p.body[1]->kind, StmtKind::Assign);
  EXPECT_EQ(sexpr(*p.body[1]->target), "x");
  EXPECT_EQ(p.body[2]->kind, StmtKind::Print);
  EXPECT_EQ(p.body[2]->args.size(), 2u);
  EXPECT_EQ(p.body[3]->kind, StmtKind::Exit);
  ASSERT_TRUE(p.body[3]->value);
  EXPECT_EQ(sexpr(*p.body[3]->value), "0");
  EXPECT_EQ(p.body[4]->kind, StmtKind::Exit);
  EXPECT_FALSE(p.body[4]->value);
  for (int i : {5, 6}) {
    EXPECT_EQ(p.body[i]->kind, StmtKind::Motion);
    EXPECT_EQ(p.body[i]->name, "Fold");
    EXPECT_TRUE(p.body[i]->args.empty());
  }
  EXPECT_EQ(p.body[7]->name, "Grab");
  ASSERT_EQ(p.body[7]->args.size(), 1u);
  EXPECT_EQ(sexpr(*p.body[7]->args[0]), "(call Pnt 1 2 3)");
}

TEST(Statements, SendForms) {
  Program p = parse_ok("send(Cart, OK, 1.0); send(A, l, ); send(B, go); send(id_cart, msg_OK, 1, x + 1);");
  ASSERT_EQ(p.body.size(), 4u);
  EXPECT_EQ(p.body[0]->name, "Cart");
  EXPECT_EQ(p.body[0]->message, "OK");
  EXPECT_EQ(p.body[0]->args.size(), 1u);
  EXPECT_TRUE(p.body[1]->args.empty());  // `send(A, l, )` is legal v1
  EXPECT_TRUE(p.body[2]->args.empty());  // v2 may omit the arguments
  EXPECT_EQ(p.body[3]->name, "cart");    // id_ and msg_ prefixes are stripped
  EXPECT_EQ(p.body[3]->message, "OK");
  EXPECT_EQ(p.body[3]->args.size(), 2u);
}

TEST(Statements, MotionPrefixIsStripped) {
  Program p = parse_ok("m_Fold; m_Grab(Pnt(2.2, 0, 0)); m_; m_m_Idle; m_2x;");
  ASSERT_EQ(p.body.size(), 5u);
  EXPECT_EQ(p.body[0]->name, "Fold");
  EXPECT_EQ(p.body[1]->name, "Grab");
  EXPECT_EQ(p.body[2]->name, "m_");     // nothing would be left
  EXPECT_EQ(p.body[3]->name, "Idle");   // stripped to a fixed point
  EXPECT_EQ(p.body[4]->name, "m_2x");   // `2x` is no name (fuzzer finding: printed `2x();`)
}

TEST(Statements, ReceiveV1WithoutSender) {
  Program p = parse_ok("receive(m_Idle) { case OK() => skip; case moveTo(x, y) => { Go(x, y); } case stop => exit(0); }");
  ASSERT_EQ(p.body.size(), 1u);
  const Stmt& r = *p.body[0];
  EXPECT_EQ(r.kind, StmtKind::Receive);
  EXPECT_FALSE(r.sender);
  EXPECT_EQ(r.name, "Idle");
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_EQ(r.cases[0].message, "OK");
  EXPECT_TRUE(r.cases[0].params.empty());
  // Every case body is a block, so that the printer can brace it and read back the same tree.
  ASSERT_EQ(r.cases[0].body->kind, StmtKind::Block);
  ASSERT_EQ(r.cases[0].body->stmts.size(), 1u);
  EXPECT_EQ(r.cases[0].body->stmts[0]->kind, StmtKind::Skip);
  EXPECT_EQ(r.cases[1].params, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(r.cases[1].body->stmts[0]->name, "Go");
  EXPECT_EQ(r.cases[2].message, "stop");
  EXPECT_EQ(r.cases[2].body->stmts[0]->kind, StmtKind::Exit);
}

TEST(Statements, ReceiveV2WithSenderAndWaitingMotionArguments) {
  Program p = parse_ok("receive(dummy_sender, idle) { case Point(x, y, z) => print(x); }\n"
                       "receive(id_producer, m_wait(1)) { case Ok() => skip; }");
  ASSERT_EQ(p.body.size(), 2u);
  EXPECT_EQ(p.body[0]->sender, "dummy_sender");
  EXPECT_EQ(p.body[0]->name, "idle");
  EXPECT_EQ(p.body[0]->cases[0].params.size(), 3u);
  EXPECT_EQ(p.body[1]->sender, "producer");
  EXPECT_EQ(p.body[1]->name, "wait");
  ASSERT_EQ(p.body[1]->args.size(), 1u);
}

TEST(Statements, ReceiveV0Tuples) {
  Program p = parse_ok("receive( m_Idle ){ (msg_OK, var, { skip; m_Go }) , (msg_Stop, { exit(1) }) };\nm_Idle");
  ASSERT_EQ(p.body.size(), 2u);
  const Stmt& r = *p.body[0];
  ASSERT_EQ(r.cases.size(), 2u);
  EXPECT_EQ(r.cases[0].message, "OK");
  EXPECT_EQ(r.cases[0].params, (std::vector<std::string>{"var"}));
  ASSERT_EQ(r.cases[0].body->stmts.size(), 2u);
  EXPECT_EQ(r.cases[0].body->stmts[1]->name, "Go");
  EXPECT_EQ(r.cases[1].message, "Stop");
  EXPECT_TRUE(r.cases[1].params.empty());
  EXPECT_EQ(p.body[1]->name, "Idle");
}

TEST(Statements, CasesSeparatedByCommas) {
  Program p = parse_ok("receive(Idle) { case a() => { skip; }, case b() => { skip; } }");
  EXPECT_EQ(p.body[0]->cases.size(), 2u);
}

TEST(Statements, NestedReceives) {
  Program p = parse_ok("receive(Idle) { case a() => receive(Idle) { case b() => receive(Idle) { case c() => skip; } } }");
  const Stmt& inner = *p.body[0]->cases[0].body->stmts[0];
  ASSERT_EQ(inner.kind, StmtKind::Receive);
  EXPECT_EQ(inner.cases[0].message, "b");
  EXPECT_EQ(inner.cases[0].body->stmts[0]->kind, StmtKind::Receive);
}

TEST(Statements, V0SeparatorsAllowNoSemicolonAtTheEnd) {
  Program p = parse_ok("x = 1;\nif (x == 1) { m_Go(1); m_Stop } else { skip };\nwhile (false) { m_Idle }\nm_Last # done");
  ASSERT_EQ(p.body.size(), 4u);
  EXPECT_EQ(p.body[1]->kind, StmtKind::If);
  EXPECT_EQ(p.body[1]->body->stmts.size(), 2u);
  EXPECT_EQ(p.body[3]->name, "Last");
}

TEST(Statements, IfElseAndWhile) {
  Program p = parse_ok("if (x == 0) send(c, Green); else send(c, Red);\nif (a) skip;\nwhile (true) { Idle; }\n"
                       "if (a) if (b) skip; else Idle;");
  ASSERT_EQ(p.body.size(), 4u);
  EXPECT_EQ(p.body[0]->body->message, "Green");
  ASSERT_TRUE(p.body[0]->else_body);
  EXPECT_EQ(p.body[0]->else_body->message, "Red");
  EXPECT_FALSE(p.body[1]->else_body);
  EXPECT_EQ(p.body[2]->kind, StmtKind::While);
  EXPECT_EQ(sexpr(*p.body[2]->cond), "#t");
  // A dangling else belongs to the nearest if.
  EXPECT_FALSE(p.body[3]->else_body);
  ASSERT_TRUE(p.body[3]->body->else_body);
}

TEST(Statements, LabelsOnAnyStatement) {
  Program p = parse_ok("A0: receive(Idle) { case OK() => A1: skip; }\nB0: { x = 1; }\nC0: while (true) D0: Idle;\nE0: Fold;");
  ASSERT_EQ(p.body.size(), 4u);
  EXPECT_EQ(p.body[0]->label, "A0");
  EXPECT_EQ(p.body[0]->label_range.begin, (SourcePos{1, 1}));
  EXPECT_EQ(p.body[0]->range.begin, (SourcePos{1, 5}));
  EXPECT_EQ(p.body[0]->cases[0].body->stmts[0]->label, "A1");
  EXPECT_EQ(p.body[1]->label, "B0");
  EXPECT_EQ(p.body[1]->kind, StmtKind::Block);
  EXPECT_EQ(p.body[2]->body->label, "D0");
  EXPECT_EQ(p.body[3]->label, "E0");
}

TEST(Statements, FieldAssignment) {
  Program p = parse_ok("position.y = pose.y + 1; a.b.c = 2; true = 1;");
  EXPECT_EQ(sexpr(*p.body[0]->target), "(. position y)");
  EXPECT_EQ(sexpr(*p.body[1]->target), "(. (. a b) c)");
  EXPECT_EQ(sexpr(*p.body[2]->target), "true");  // a target is a name, even a boolean's spelling
}

TEST(Statements, LowerCaseRuntimeMotions) {
  Program p = parse_ok("idle; moveCart(-300); wait(1); stop(); read();");
  ASSERT_EQ(p.body.size(), 5u);
  EXPECT_EQ(p.body[1]->name, "moveCart");
  EXPECT_EQ(sexpr(*p.body[1]->args[0]), "(- 300)");
}

TEST(Statements, RangesCoverTheStatement) {
  Program p = parse_ok("  send(A, l, 1);\nx = 1 + 2;");
  EXPECT_EQ(p.body[0]->range.begin, (SourcePos{1, 3}));
  EXPECT_EQ(p.body[0]->range.end, (SourcePos{1, 16}));
  EXPECT_EQ(p.body[1]->value->range.begin, (SourcePos{2, 5}));
  EXPECT_EQ(p.body[1]->value->range.end, (SourcePos{2, 10}));
}

TEST(Statements, EmptyProgramsParse) {
  EXPECT_TRUE(parse_ok("").body.empty());
  EXPECT_TRUE(parse_ok("# only a comment").body.empty());
  EXPECT_TRUE(parse_ok(";;").body.empty());
}

TEST(Statements, ProgramKeepsItsFile) {
  Program p = parse_ok("skip;", "some/path.pgcd");
  ASSERT_TRUE(p.file);
  EXPECT_EQ(p.file->path, "some/path.pgcd");
}

TEST(Statements, KeywordsAreIdentifiersOutsideStatementHeads) {
  Program p = parse_ok("receive(Idle) { case skip() => skip; } send(A, if, while);");
  EXPECT_EQ(p.body[0]->cases[0].message, "skip");
  EXPECT_EQ(p.body[1]->message, "if");
}

TEST(Statements, KeywordsCannotStartAMotion) {
  EXPECT_NE(parse_errors("else;").find("'else' without a matching 'if'"), std::string::npos);
  EXPECT_NE(parse_errors("case a() => skip;").find("'case' outside a receive"), std::string::npos);
}

}  // namespace
}  // namespace pgcd::frontend
