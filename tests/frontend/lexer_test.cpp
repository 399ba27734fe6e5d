#include <gtest/gtest.h>

#include "lexer.h"

namespace pgcd::frontend {
namespace {

std::vector<Token> lex_text(std::string_view text, Diagnostics& diags) {
  return lex(make_source_file("lex.pgcd", std::string(text)), diags, 50);
}

std::vector<TokenKind> kinds(const std::vector<Token>& tokens) {
  std::vector<TokenKind> out;
  for (const Token& t : tokens) out.push_back(t.kind);
  return out;
}

TEST(Lexer, PunctuationAndOperators) {
  Diagnostics diags;
  const auto tokens = lex_text("( ) { } , ; : . => = + - * / % ** < <= > >= == != && || !", diags);
  using K = TokenKind;
  EXPECT_EQ(kinds(tokens), (std::vector<K>{K::LParen, K::RParen, K::LBrace, K::RBrace, K::Comma, K::Semi, K::Colon,
                                           K::Dot, K::Arrow, K::Assign, K::Plus, K::Minus, K::Star, K::Slash,
                                           K::Percent, K::StarStar, K::Lt, K::Le, K::Gt, K::Ge, K::EqEq, K::Ne,
                                           K::AndAnd, K::OrOr, K::Bang, K::End}));
  EXPECT_FALSE(diags.has_errors());
}

TEST(Lexer, IdentifiersKeepTheirSpellingAndPositions) {
  Diagnostics diags;
  const auto tokens = lex_text("m_Fold\n  trueValue _x9", diags);
  ASSERT_EQ(tokens.size(), 4u);
  EXPECT_EQ(tokens[0].text, "m_Fold");
  EXPECT_EQ(tokens[0].begin, (SourcePos{1, 1}));
  EXPECT_EQ(tokens[0].end, (SourcePos{1, 7}));
  EXPECT_EQ(tokens[1].kind, TokenKind::Ident);  // not a boolean (v1 bug, fact sheet §6 item 11)
  EXPECT_EQ(tokens[1].text, "trueValue");
  EXPECT_EQ(tokens[1].begin, (SourcePos{2, 3}));
  EXPECT_EQ(tokens[2].text, "_x9");
}

TEST(Lexer, Numbers) {
  Diagnostics diags;
  const auto tokens = lex_text("12 2.5 .5 1e3 2.5E-2 2.2689280275926285 0.87266462599716477", diags);
  ASSERT_EQ(tokens.size(), 8u);
  EXPECT_EQ(tokens[0].number, 12.0);
  EXPECT_EQ(tokens[1].number, 2.5);
  EXPECT_EQ(tokens[2].number, 0.5);
  EXPECT_EQ(tokens[3].number, 1000.0);
  EXPECT_EQ(tokens[4].number, 0.025);
  EXPECT_EQ(tokens[5].number, 2.2689280275926285);
  EXPECT_EQ(tokens[6].number, 0.87266462599716477);
  EXPECT_EQ(tokens[6].text, "0.87266462599716477");
  EXPECT_FALSE(diags.has_errors());
}

TEST(Lexer, NumberFollowedByFieldAccessStaysTwoTokens) {
  Diagnostics diags;
  const auto tokens = lex_text("1.x 1e", diags);
  using K = TokenKind;
  EXPECT_EQ(kinds(tokens), (std::vector<K>{K::Number, K::Dot, K::Ident, K::Number, K::End}));
  EXPECT_TRUE(diags.has_errors());  // `1e` is an invalid number, not 1 followed by e
}

TEST(Lexer, StringEscapes) {
  Diagnostics diags;
  const auto tokens = lex_text(R"("a\"b\\c\nd\te\x41\0")", diags);
  ASSERT_EQ(tokens.size(), 2u);
  EXPECT_EQ(tokens[0].kind, TokenKind::String);
  EXPECT_EQ(tokens[0].text, std::string("a\"b\\c\nd\teA\0", 11));
  EXPECT_FALSE(diags.has_errors());
}

TEST(Lexer, CommentsAreSkipped) {
  Diagnostics diags;
  const auto tokens = lex_text("a # comment ; b\n/* block\n comment */ c # at the end without newline", diags);
  ASSERT_EQ(tokens.size(), 3u);
  EXPECT_EQ(tokens[0].text, "a");
  EXPECT_EQ(tokens[1].text, "c");
  EXPECT_EQ(tokens[1].begin, (SourcePos{3, 13}));
  EXPECT_FALSE(diags.has_errors());
}

TEST(Lexer, ColumnsCountBytes) {
  Diagnostics diags;
  const auto tokens = lex_text("\"\xc3\xa9\" x\r\n\ty", diags);  // a 2-byte character, a CRLF, a tab
  ASSERT_EQ(tokens.size(), 4u);
  EXPECT_EQ(tokens[1].begin, (SourcePos{1, 6}));
  EXPECT_EQ(tokens[2].begin, (SourcePos{2, 2}));
}

TEST(Lexer, InvalidBytesAreOneErrorPerRun) {
  Diagnostics diags;
  const auto tokens = lex_text("a \x01\x02\x03 b @", diags);
  EXPECT_EQ(tokens.size(), 3u);
  ASSERT_EQ(diags.error_count(), 2u);
  EXPECT_EQ(diags.all()[0].message, "invalid character '\\x01'");
  EXPECT_EQ(diags.all()[1].message, "invalid character '@'");
}

TEST(Lexer, StopsAfterTooManyErrors) {
  Diagnostics diags;
  lex(make_source_file("lex.pgcd", std::string(200, '@').insert(100, " ")), diags, 1);
  ASSERT_EQ(diags.error_count(), 2u);
  EXPECT_EQ(diags.all()[1].message, "too many errors, stopping");
}

TEST(Lexer, Describe) {
  Diagnostics diags;
  const auto tokens = lex_text("x 1.5 \"s\" =>", diags);
  EXPECT_EQ(describe(tokens[0]), "identifier 'x'");
  EXPECT_EQ(describe(tokens[1]), "number '1.5'");
  EXPECT_EQ(describe(tokens[2]), "string literal");
  EXPECT_EQ(describe(tokens[3]), "'=>'");
  EXPECT_EQ(describe(tokens[4]), "end of file");
}

}  // namespace
}  // namespace pgcd::frontend
