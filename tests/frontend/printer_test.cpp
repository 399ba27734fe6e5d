// The canonical printer: minimal, precedence-correct parentheses; exact numbers; round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pgcd/frontend/printer.h"
#include "test_support.h"

namespace pgcd::frontend {
namespace {

using testing::parse_ok;

std::string reprint_expr(const std::string& text) {
  Program p = parse_ok("x = " + text + ";");
  return p.body.empty() ? "<none>" : print_expr(*p.body[0]->value);
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(format_number(1.0), "1");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(2.2689280275926285), "2.2689280275926285");
  EXPECT_EQ(format_number(0.87266462599716477), "0.8726646259971648");
  EXPECT_EQ(format_number(-0.3490658503988659), "-0.3490658503988659");
  EXPECT_EQ(format_number(1e21), "1e+21");
  EXPECT_EQ(format_number(std::numeric_limits<double>::denorm_min()), "5e-324");
  for (double v : {1.7443951023931953, 1.023553390594, 1e-300, 123456789.125}) {
    EXPECT_EQ(std::stod(format_number(v)), v);
  }
}

TEST(PrintExpr, MinimalParentheses) {
  EXPECT_EQ(reprint_expr("((1 + 2)) * 3"), "(1 + 2) * 3");
  EXPECT_EQ(reprint_expr("1 + (2 * 3)"), "1 + 2 * 3");
  EXPECT_EQ(reprint_expr("(1 - 2) - 3"), "1 - 2 - 3");
  EXPECT_EQ(reprint_expr("1 - (2 - 3)"), "1 - (2 - 3)");
  EXPECT_EQ(reprint_expr("(a < b) < c"), "a < b < c");
  EXPECT_EQ(reprint_expr("a < (b < c)"), "a < (b < c)");
  EXPECT_EQ(reprint_expr("(a || b) && c"), "(a || b) && c");
  EXPECT_EQ(reprint_expr("!(a && b)"), "!(a && b)");
  EXPECT_EQ(reprint_expr("-(2 ** 2)"), "-2 ** 2");
  EXPECT_EQ(reprint_expr("(-2) ** 2"), "(-2) ** 2");
  EXPECT_EQ(reprint_expr("(2 ** 3) ** 2"), "(2 ** 3) ** 2");
  EXPECT_EQ(reprint_expr("2 ** (3 ** 2)"), "2 ** 3 ** 2");
  EXPECT_EQ(reprint_expr("2 ** (-1)"), "2 ** -1");
  EXPECT_EQ(reprint_expr("(a + b).x"), "(a + b).x");
  EXPECT_EQ(reprint_expr("--x"), "--x");
}

TEST(PrintExpr, LiteralsAndCalls) {
  EXPECT_EQ(reprint_expr("\"a\\\"b\\\\c\\n\\t\\r\\x01\""), "\"a\\\"b\\\\c\\n\\t\\r\\x01\"");
  EXPECT_EQ(reprint_expr("{\"x\": 1, y: {}}"), "{\"x\": 1, \"y\": {}}");
  EXPECT_EQ(reprint_expr("Dict(1, 2)"), "Dict(1, 2)");  // not dict-shaped: stays a call
  EXPECT_EQ(reprint_expr("Pnt(2.2, 0, -0.5)"), "Pnt(2.2, 0, -0.5)");
  EXPECT_EQ(reprint_expr("true && false"), "true && false");
}

TEST(PrintExpr, BuiltNegativeNumbersAreParenthesisedLikeUnaryMinus) {
  Expr pow;
  pow.kind = ExprKind::Binary;
  pow.binary_op = BinaryOp::Pow;
  for (double v : {-2.0, 3.0}) {
    auto e = std::make_unique<Expr>();
    e->number = v;
    pow.args.push_back(std::move(e));
  }
  EXPECT_EQ(print_expr(pow), "(-2) ** 3");
}

TEST(PrintProgram, CanonicalSyntax) {
  Program p = parse_ok(
      "A0: receive( m_Idle ){ (msg_OK, v, { m_Go(v) }) , (msg_No, { skip }) };\n"
      "if (x) { Fold } else if (y) Idle; else { exit }\n"
      "while (true) receive(S, idle) { case a() => skip; }\n"
      "send(id_C, msg_ok, ); print(\"p\", 1)");
  EXPECT_EQ(print_program(p),
            "A0: receive(Idle) {\n"
            "  case OK(v) => {\n"
            "    Go(v);\n"
            "  }\n"
            "  case No() => {\n"
            "    skip;\n"
            "  }\n"
            "}\n"
            "if (x) {\n"
            "  Fold();\n"
            "} else if (y)\n"
            "  Idle();\n"
            "else {\n"
            "  exit;\n"
            "}\n"
            "while (true)\n"
            "  receive(S, idle) {\n"
            "    case a() => {\n"
            "      skip;\n"
            "    }\n"
            "  }\n"
            "send(C, ok);\n"
            "print(\"p\", 1);\n");
}

TEST(PrintProgram, MotionNamedLikeAKeywordKeepsItsPrefix) {
  Program p = parse_ok("m_skip; m_if(1);");
  EXPECT_EQ(print_program(p), "m_skip();\nm_if(1);\n");
  EXPECT_EQ(p.body[0]->name, "skip");
}

TEST(PrintStmt, IndentAndLabel) {
  Program p = parse_ok("L: { x = 1; {} }");
  EXPECT_EQ(print_stmt(*p.body[0], 1), "  L: {\n    x = 1;\n    {}\n  }\n");
}

TEST(StatementSummary, OneLinePerStatement) {
  Program p = parse_ok(
      "send(B, ok, 1); receive(Idle) { case a() => skip; } receive(S, Idle) { case a() => skip; }\n"
      "x = x + 1; if (x > 0) { skip; } while (a) Idle; Fold; exit(0); exit; print(\"a\\nb\"); skip; {}");
  std::vector<std::string> got;
  for (const StmtPtr& s : p.body) got.push_back(statement_summary(*s));
  EXPECT_EQ(got, (std::vector<std::string>{"send(B, ok, 1)", "receive(Idle)", "receive(S, Idle)", "x = x + 1",
                                           "if (x > 0)", "while (a)", "Fold()", "exit(0)", "exit",
                                           "print(\"a\\nb\")", "skip", "{ ... }"}));
  for (const std::string& s : got) EXPECT_EQ(s.find('\n'), std::string::npos);
}

TEST(AstEqual, IgnoresRangesButNotContent) {
  Program a = parse_ok("x = 1 + 2; A: Go(Pnt(1, 2, 3));");
  Program b = parse_ok("x   =   1+2 ;\n\nA:Go(Pnt(1,2,3));");
  Program c = parse_ok("x = 1 + 2; A: Go(Pnt(1, 2, 4));");
  Program d = parse_ok("x = 1 + 2; B: Go(Pnt(1, 2, 3));");
  EXPECT_TRUE(ast_equal(a, b));
  EXPECT_FALSE(ast_equal(a, c));
  EXPECT_FALSE(ast_equal(a, d));
  Program e = parse_ok("x = 0;");
  Program f = parse_ok("x = -0;");
  EXPECT_FALSE(ast_equal(*e.body[0], *f.body[0]));
}

TEST(Spelling, Operators) {
  EXPECT_STREQ(spelling(UnaryOp::Neg), "-");
  EXPECT_STREQ(spelling(UnaryOp::Not), "!");
  EXPECT_STREQ(spelling(BinaryOp::Pow), "**");
  EXPECT_STREQ(spelling(BinaryOp::Ne), "!=");
  EXPECT_STREQ(spelling(BinaryOp::Or), "||");
}

// For every program file: parse(print(parse(x))) equals parse(x), and printing is idempotent.
TEST(RoundTrip, EveryCorpusFile) {
  const auto files = testing::corpus_files();
  ASSERT_GE(files.size(), 28u);  // 13 models and the dialect corpus
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    Program original = testing::parse_file_ok(path);
    ASSERT_FALSE(original.body.empty());
    const std::string printed = print_program(original);
    Program reparsed = parse_ok(printed, "printed.pgcd");
    EXPECT_TRUE(ast_equal(original, reparsed)) << printed;
    EXPECT_EQ(print_program(reparsed), printed);
  }
}

// Inputs the fuzzer found; each one once broke the round trip.
TEST(RoundTrip, FuzzerRegressions) {
  for (const char* text : {
           "m_2setAngleCart(90);",  // stripping m_ left `2setAngleCart`, printed as a number
       }) {
    SCOPED_TRACE(text);
    Program original = parse_ok(text);
    const std::string printed = print_program(original);
    Program reparsed = parse_ok(printed, "printed.pgcd");
    EXPECT_TRUE(ast_equal(original, reparsed)) << printed;
  }
}

}  // namespace
}  // namespace pgcd::frontend
