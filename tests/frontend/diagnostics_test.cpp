// Every user error is a diagnostic with its exact clang-form text; no input crashes or hangs.
#include <gtest/gtest.h>

#include <sstream>

#include "pgcd/frontend/internal_error.h"
#include "test_support.h"

namespace pgcd::frontend {
namespace {

using testing::parse_errors;

TEST(Diagnostics, FormatWithSourceLineAndCaret) {
  auto file = make_source_file("f.pgcd", "skip;\n  x = 1;\n");
  const Diagnostic d{Severity::Error, file, {2, 3}, "something is wrong"};
  EXPECT_EQ(format_diagnostic(d), "f.pgcd:2:3: error: something is wrong\n  x = 1;\n  ^\n");
}

TEST(Diagnostics, FormatKeepsTabsInTheCaretLine) {
  auto file = make_source_file("f.pgcd", "\t\tx = @;\n");
  const Diagnostic d{Severity::Warning, file, {1, 7}, "w"};
  EXPECT_EQ(format_diagnostic(d), "f.pgcd:1:7: warning: w\n\t\tx = @;\n\t\t    ^\n");
}

TEST(Diagnostics, FormatWithoutPositionOrFile) {
  auto file = make_source_file("f.pgcd", "");
  EXPECT_EQ(format_diagnostic({Severity::Note, file, {}, "n"}), "f.pgcd: note: n\n");
  EXPECT_EQ(format_diagnostic({Severity::Error, nullptr, {}, "no such file"}), "error: no such file\n");
  // A position in no loaded file (an expression built by a tool) keeps its line and column.
  EXPECT_EQ(format_diagnostic({Severity::Error, nullptr, {3, 4}, "e"}), "3:4: error: e\n");
}

TEST(Diagnostics, LocatedMessageIsOneLineWithoutSeverity) {
  auto file = make_source_file("m.pgcdm", "type T {\n  def d = x % 2;\n}\n");
  EXPECT_EQ(located_message({Severity::Error, file, {2, 11}, "'%' has no symbolic form"}),
            "m.pgcdm:2:11: '%' has no symbolic form");
  EXPECT_EQ(located_message({Severity::Error, file, {}, "m"}), "m.pgcdm: m");
  EXPECT_EQ(located_message({Severity::Error, nullptr, {}, "unknown process 'Q'"}), "unknown process 'Q'");
  std::ostringstream out;
  out << Diagnostic{Severity::Error, file, {2, 11}, "e"};
  EXPECT_EQ(out.str(), "m.pgcdm:2:11: error: e\n  def d = x % 2;\n          ^\n");
}

TEST(Diagnostics, CollectCountAppendAndPrint) {
  auto file = make_source_file("f.pgcd", "a\n");
  Diagnostics first;
  first.warning(file, {1, 1}, "w");
  EXPECT_FALSE(first.has_errors());
  Diagnostics second;
  second.error(file, {1, 1}, "e");
  second.note(file, {1, 1}, "n");
  first.append(second);
  EXPECT_EQ(first.error_count(), 1u);
  EXPECT_EQ(first.all().size(), 3u);
  std::ostringstream out;
  first.print(out);
  EXPECT_EQ(out.str(), "f.pgcd:1:1: warning: w\na\n^\nf.pgcd:1:1: error: e\na\n^\nf.pgcd:1:1: note: n\na\n^\n");
}

TEST(Diagnostics, LineTextHandlesCrlfAndOutOfRange) {
  auto file = make_source_file("f.pgcd", "one\r\ntwo\nthree");
  EXPECT_EQ(file->line_text(1), "one");
  EXPECT_EQ(file->line_text(2), "two");
  EXPECT_EQ(file->line_text(3), "three");
  EXPECT_EQ(file->line_text(4), "");
  EXPECT_EQ(file->line_text(0), "");
}

TEST(Diagnostics, ReadSourceFileReportsMissingFiles) {
  std::string error;
  EXPECT_EQ(read_source_file("/nonexistent/dir/x.pgcd", &error), nullptr);
  EXPECT_EQ(error, "No such file or directory");
}

TEST(ParseErrors, UnexpectedTokenSaysWhatWasExpectedAndFound) {
  EXPECT_EQ(parse_errors("send(A);"),
            "test.pgcd:1:7: error: expected ',' after the destination, found ')'\nsend(A);\n      ^\n");
  EXPECT_EQ(parse_errors("if x skip;"),
            "test.pgcd:1:4: error: expected '(' after 'if', found identifier 'x'\nif x skip;\n   ^\n");
  EXPECT_EQ(parse_errors("\tx = (1 + );"),
            "test.pgcd:1:11: error: expected expression, found ')'\n\tx = (1 + );\n\t         ^\n");
  EXPECT_EQ(parse_errors("x = 1\ny = 2;"),
            "test.pgcd:2:1: error: expected ';' after statement, found identifier 'y'\ny = 2;\n^\n");
  EXPECT_EQ(parse_errors("receive(Idle) { skip; }"),
            "test.pgcd:1:17: error: expected 'case' or '}' in receive, found identifier 'skip'\n"
            "receive(Idle) { skip; }\n                ^\n");
  EXPECT_EQ(parse_errors("{ skip;"),
            "test.pgcd:1:8: error: expected '}' at the end of the block, found end of file\n{ skip;\n       ^\n");
}

TEST(ParseErrors, UnterminatedStringAndComment) {
  EXPECT_EQ(parse_errors("x = \"abc\n"), "test.pgcd:1:5: error: unterminated string\nx = \"abc\n    ^\n");
  EXPECT_EQ(parse_errors("skip;\n  /* abc"), "test.pgcd:2:3: error: unterminated comment\n  /* abc\n  ^\n");
}

TEST(ParseErrors, InvalidCharacterAndEscape) {
  EXPECT_EQ(parse_errors("x = 1 @ 2;"),
            "test.pgcd:1:7: error: invalid character '@'\nx = 1 @ 2;\n      ^\n"
            "test.pgcd:1:9: error: expected ';' after statement, found number '2'\nx = 1 @ 2;\n        ^\n");
  EXPECT_EQ(parse_errors("x = a & b;"),
            "test.pgcd:1:7: error: invalid character '&' (did you mean '&&'?)\nx = a & b;\n      ^\n"
            "test.pgcd:1:9: error: expected ';' after statement, found identifier 'b'\nx = a & b;\n        ^\n");
  EXPECT_EQ(parse_errors("x = \"\\q\";"), "test.pgcd:1:6: error: invalid escape sequence '\\q'\nx = \"\\q\";\n     ^\n");
}

TEST(ParseErrors, NumbersOutOfRangeAndMalformed) {
  EXPECT_EQ(parse_errors("x = 1e999;"), "test.pgcd:1:5: error: number out of range\nx = 1e999;\n    ^\n");
  EXPECT_EQ(parse_errors("x = 1e-400;"), "test.pgcd:1:5: error: number out of range\nx = 1e-400;\n    ^\n");
  EXPECT_EQ(parse_errors("x = 12ab;"), "test.pgcd:1:5: error: invalid number '12ab'\nx = 12ab;\n    ^\n");
}

TEST(ParseErrors, DuplicateLabelWithNoteAtTheFirstDefinition) {
  EXPECT_EQ(parse_errors("A0: skip;\nreceive(Idle) { case a() => A0: Idle; }"),
            "test.pgcd:2:29: error: duplicate label 'A0'\nreceive(Idle) { case a() => A0: Idle; }\n"
            "                            ^\n"
            "test.pgcd:1:1: note: previous definition of 'A0' is here\nA0: skip;\n^\n");
}

TEST(ParseErrors, TwoLabelsOnOneStatement) {
  EXPECT_EQ(parse_errors("A: B: skip;"), "test.pgcd:1:4: error: a statement can have only one label\nA: B: skip;\n   ^\n");
}

// A receive without cases is no error (the original parsers accept it): original_syntax_test.cpp.

TEST(ParseErrors, RecoveryReportsSeveralErrors) {
  const std::string text = "x = @ ;\n\ty = 1 +;\nsend(A);\nreceive(Idle) { case => skip; case b() => skip; }\nz = ;";
  Diagnostics diags;
  EXPECT_FALSE(parse_program_text(text, "r.pgcd", diags));
  std::string all;
  for (const Diagnostic& d : diags.all()) all += format_diagnostic(d);
  EXPECT_EQ(all,
            "r.pgcd:1:5: error: invalid character '@'\nx = @ ;\n    ^\n"
            "r.pgcd:1:7: error: expected expression, found ';'\nx = @ ;\n      ^\n"
            "r.pgcd:2:9: error: expected expression, found ';'\n\ty = 1 +;\n\t       ^\n"
            "r.pgcd:3:7: error: expected ',' after the destination, found ')'\nsend(A);\n      ^\n"
            "r.pgcd:4:22: error: expected a message label, found '=>'\n"
            "receive(Idle) { case => skip; case b() => skip; }\n                     ^\n"
            "r.pgcd:5:5: error: expected expression, found ';'\nz = ;\n    ^\n");
  EXPECT_GE(diags.error_count(), 2u);
}

TEST(ParseErrors, RecoveryInsideBlocksKeepsTheBlockStructure) {
  // The broken statement inside the while body must not swallow the closing brace: only one error.
  Diagnostics diags;
  EXPECT_FALSE(parse_program_text("while (true) { x = ; Idle; }\nsend(A, ok);", "r.pgcd", diags));
  EXPECT_EQ(diags.error_count(), 1u);
}

TEST(ParseErrors, TooManyErrorsStops) {
  std::string text;
  for (int i = 0; i < 500; ++i) text += "x = ;\n";
  Diagnostics diags;
  EXPECT_FALSE(parse_program_text(text, "many.pgcd", diags));
  EXPECT_EQ(diags.error_count(), 51u);
  EXPECT_EQ(diags.all().back().message, "too many errors, stopping");
}

std::string nested(const std::string& open, const std::string& middle, const std::string& close, int depth) {
  std::string text;
  for (int i = 0; i < depth; ++i) text += open;
  text += middle;
  for (int i = 0; i < depth; ++i) text += close;
  return text;
}

// Returns the one error message (without position) that a deeply nested input gives.
std::string single_error(const std::string& text) {
  Diagnostics diags;
  EXPECT_FALSE(parse_program_text(text, "deep.pgcd", diags));
  EXPECT_EQ(diags.error_count(), 1u);
  return diags.all().empty() ? "" : diags.all()[0].message;
}

TEST(Nesting, HundredThousandParenthesesIsAnErrorNotAStackOverflow) {
  const std::string text = "x = " + nested("(", "1", ")", 100000) + ";";
  Diagnostics diags;
  EXPECT_FALSE(parse_program_text(text, "deep.pgcd", diags));
  ASSERT_EQ(diags.error_count(), 1u);
  EXPECT_EQ(diags.all()[0].pos, (SourcePos{1, 205}));
  EXPECT_EQ(diags.all()[0].message, "expression nested too deeply (more than 200 levels)");
}

TEST(Nesting, EveryKindOfNestingIsBounded) {
  const std::string expr = "expression nested too deeply (more than 200 levels)";
  const std::string stmts = "statements nested too deeply (more than 200 levels)";
  EXPECT_EQ(single_error(nested("{", "", "}", 20000)), stmts);
  EXPECT_EQ(single_error(nested("if (1) ", "skip;", "", 20000)), stmts);
  EXPECT_EQ(single_error(nested("while (1) ", "skip;", "", 20000)), stmts);
  EXPECT_EQ(single_error(nested("receive(I) { case a() => ", "skip;", "}", 10000)), stmts);
  EXPECT_EQ(single_error("x = " + nested("-", "1", "", 20000) + ";"), expr);
  EXPECT_EQ(single_error("x = " + nested("!", "1", "", 20000) + ";"), expr);
  EXPECT_EQ(single_error("x = " + nested("2 ** ", "1", "", 20000) + ";"), expr);
  EXPECT_EQ(single_error("x = " + nested("f(", "1", ")", 20000) + ";"), expr);
  EXPECT_EQ(single_error("x = " + nested("{\"k\": ", "1", "}", 20000) + ";"), expr);
  // Left-associative chains are built in a loop, but the tree they build is just as deep.
  EXPECT_EQ(single_error("x = 1" + nested(" + 1", "", "", 20000) + ";"), expr);
  EXPECT_EQ(single_error("x = a" + nested(".b", "", "", 20000) + ";"), expr);
}

TEST(Nesting, NestingWithinTheLimitParses) {
  Diagnostics diags;
  EXPECT_TRUE(parse_program_text("x = " + nested("(", "1", ")", 150) + ";", "ok.pgcd", diags));
  EXPECT_TRUE(parse_program_text(nested("{", "", "}", 150), "ok.pgcd", diags));
  EXPECT_TRUE(parse_program_text("x = 1" + nested(" + 1", "", "", 150) + ";", "ok.pgcd", diags));
  EXPECT_FALSE(diags.has_errors());
}

TEST(Robustness, ArbitraryBytesNeverCrash) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  Diagnostics diags;
  EXPECT_FALSE(parse_program_text(bytes, "bytes.pgcd", diags));
  for (const Diagnostic& d : diags.all()) EXPECT_FALSE(format_diagnostic(d).empty());
}

}  // namespace
// Internal invariants are checked in every build (Release too) and say what failed and where; they
// are never user errors (those are the Diagnostics above).
TEST(InternalError, ACheckThatFailsThrowsWithWhatAndWhere) {
  EXPECT_NO_THROW(PGCD_CHECK(1 + 1 == 2, "arithmetic"));
  try {
    PGCD_CHECK(1 + 1 == 3, "arithmetic is broken");
    ADD_FAILURE() << "no throw";
  } catch (const pgcd::InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("arithmetic is broken"), std::string::npos) << what;
    EXPECT_NE(what.find("diagnostics_test.cpp:"), std::string::npos) << what;
  }
}

}  // namespace pgcd::frontend
