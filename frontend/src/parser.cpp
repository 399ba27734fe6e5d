// Recursive-descent parser for the v0, v1 and v2 dialects (fact sheet §8). The token cursor, the
// error handling and the expression grammar are shared with the model parser (token_parser.h).
//
// Differences in expressions from the v1 parser: v1 put && || and the comparisons on one level (so `a > 1 && b < 2`
// needed parentheses there; here it means what it says); v1 bound unary minus tighter than ** and
// made ** left-associative (-2**2 was 4 and 2**3**2 was 64; here they are -4 and 512); v1 lexed any
// identifier starting with `true`/`false` as a boolean (`trueValue` is an identifier here); v1 had
// no `||` at all, broke `if ... else` and `Foo()`, and needed a newline after a `#` comment.
// The word forms `and`, `or`, `not` are not operators: no dialect uses them, and they are legal names.
//
// Errors: a SyntaxError is thrown after the diagnostic is reported and caught at the nearest
// statement or receive-case boundary, which resynchronises. ParseAbort ends the whole parse (nesting
// limit, too many errors). Neither escapes this file.
#include "pgcd/frontend/parser.h"

#include <algorithm>
#include <map>
#include <utility>

#include "lexer.h"
#include "syntax.h"
#include "token_parser.h"

namespace pgcd::frontend {
namespace {

class Parser : public TokenParser {
 public:
  using TokenParser::TokenParser;

  Program parse() {
    Program program;
    program.file = file_;
    try {
      program.body = parse_statement_list(/*inside_braces=*/false);
    } catch (const ParseAbort&) {
    }
    return program;
  }

 private:
  // Skips to a statement boundary: past a `;`, or before a `}` or a statement keyword, skipping
  // balanced braces so that a broken header does not end the enclosing block.
  void synchronize_statement() {
    int braces = 0;
    while (!at(TokenKind::End)) {
      if (braces == 0) {
        if (at(TokenKind::Semi)) {
          advance();
          return;
        }
        if (at(TokenKind::RBrace)) return;
        if (at(TokenKind::Ident) && syntax::is_statement_keyword(peek().text) && !at_word("else")) return;
      }
      if (at(TokenKind::LBrace)) ++braces;
      if (at(TokenKind::RBrace)) --braces;
      advance();
    }
  }

  // Skips to the next receive case: before `case` or the receive's `}`, or past a `,` that starts a
  // v0 tuple case.
  void synchronize_case() {
    int braces = 0;
    while (!at(TokenKind::End)) {
      if (braces == 0) {
        if (at(TokenKind::RBrace) || at_word("case")) return;
        if (at(TokenKind::Comma) && peek(1).kind == TokenKind::LParen) {
          advance();
          return;
        }
      }
      if (at(TokenKind::LBrace)) ++braces;
      if (at(TokenKind::RBrace)) --braces;
      advance();
    }
  }

  // ------------------------------------------------------------ statements

  std::vector<StmtPtr> parse_statement_list(bool inside_braces) {
    std::vector<StmtPtr> stmts;
    while (!at(TokenKind::End) && !(inside_braces && at(TokenKind::RBrace))) {
      if (accept(TokenKind::Semi)) continue;  // v0 `};` and stray separators
      const std::size_t start = index_;
      try {
        stmts.push_back(parse_statement());
      } catch (const SyntaxError&) {
        if (index_ == start) advance();
        synchronize_statement();
      }
    }
    return stmts;
  }

  // Simple statements end with `;` (v1, v2). v0 separates statements instead, so the `;` may be
  // left out before a `}` or the end of the file (and before the `,` between v0 receive cases).
  void end_simple_statement() {
    if (accept(TokenKind::Semi)) return;
    if (at(TokenKind::RBrace) || at(TokenKind::End) || at(TokenKind::Comma)) return;
    fail("expected ';' after statement, found " + describe(peek()));
  }

  StmtPtr make_stmt(StmtKind kind, SourcePos begin) {
    auto stmt = std::make_unique<Stmt>();
    stmt->kind = kind;
    stmt->range.begin = begin;
    return stmt;
  }
  void mark_end(Stmt& stmt) const { stmt.range.end = last_end_; }
  StmtPtr finish(StmtPtr stmt) const {
    mark_end(*stmt);
    return stmt;
  }

  StmtPtr parse_statement() {
    NestingGuard guard(*this, statement_depth_, "statements");
    if (at(TokenKind::Ident) && peek(1).kind == TokenKind::Colon) {
      const Token& label = advance();
      advance();  // ':'
      std::string name = label.text;
      const SourceRange label_range{label.begin, label.end};
      // A second label would need a statement of its own; report it and keep the first.
      while (at(TokenKind::Ident) && peek(1).kind == TokenKind::Colon) {
        error(peek().begin, "a statement can have only one label");
        advance();
        advance();
      }
      define_label(name, label_range.begin);
      StmtPtr stmt = parse_unlabelled_statement();
      stmt->label = std::move(name);
      stmt->label_range = label_range;
      return stmt;
    }
    return parse_unlabelled_statement();
  }

  void define_label(const std::string& name, SourcePos pos) {
    const auto [it, inserted] = labels_.emplace(name, pos);
    if (!inserted) {
      error(pos, "duplicate label '" + name + "'");
      diags_.note(file_, it->second, "previous definition of '" + name + "' is here");
    }
  }

  StmtPtr parse_unlabelled_statement() {
    const SourcePos begin = peek().begin;
    if (at(TokenKind::LBrace)) return parse_block();
    if (!at(TokenKind::Ident)) fail("expected statement, found " + describe(peek()));
    const std::string& word = peek().text;
    if (word == "skip") {
      advance();
      StmtPtr stmt = finish(make_stmt(StmtKind::Skip, begin));
      end_simple_statement();
      return stmt;
    }
    if (word == "if") return parse_if();
    if (word == "while") return parse_while();
    if (word == "send") return parse_send();
    if (word == "receive") return parse_receive();
    if (word == "exit") return parse_exit();
    if (word == "print") return parse_print();
    if (word == "else") fail("'else' without a matching 'if'");
    if (word == "case") fail("'case' outside a receive");
    if (peek(1).kind == TokenKind::Assign || peek(1).kind == TokenKind::Dot) return parse_assignment();
    if (word == "checkpoint") return parse_checkpoint();
    return parse_motion();
  }

  StmtPtr parse_block() {
    StmtPtr block = make_stmt(StmtKind::Block, peek().begin);
    expect(TokenKind::LBrace, "");
    block->stmts = parse_statement_list(/*inside_braces=*/true);
    expect(TokenKind::RBrace, "at the end of the block");
    return finish(std::move(block));
  }

  ExprPtr parse_condition(const char* keyword) {
    expect(TokenKind::LParen, (std::string("after '") + keyword + "'").c_str());
    ExprPtr cond = parse_expression().expr;
    expect(TokenKind::RParen, "after the condition");
    return cond;
  }

  StmtPtr parse_if() {
    StmtPtr stmt = make_stmt(StmtKind::If, advance().begin);
    stmt->cond = parse_condition("if");
    stmt->body = parse_statement();
    if (at_word("else")) {
      advance();
      stmt->else_body = parse_statement();
    }
    return finish(std::move(stmt));
  }

  StmtPtr parse_while() {
    StmtPtr stmt = make_stmt(StmtKind::While, advance().begin);
    stmt->cond = parse_condition("while");
    stmt->body = parse_statement();
    return finish(std::move(stmt));
  }

  // send(Dest, label, args...) with `send(Dest, label)` (v2) and `send(Dest, label, )` (v1).
  StmtPtr parse_send() {
    StmtPtr stmt = make_stmt(StmtKind::Send, advance().begin);
    expect(TokenKind::LParen, "after 'send'");
    stmt->name = syntax::strip_prefix(expect_ident("the destination process").text, syntax::kProcessPrefix);
    expect(TokenKind::Comma, "after the destination");
    stmt->message = syntax::strip_prefix(expect_ident("a message label").text, syntax::kMessagePrefix);
    if (accept(TokenKind::Comma)) {
      while (!at(TokenKind::RParen)) {
        stmt->args.push_back(parse_expression().expr);
        if (!accept(TokenKind::Comma)) break;
      }
    }
    expect(TokenKind::RParen, "at the end of 'send'");
    mark_end(*stmt);
    end_simple_statement();
    return stmt;
  }

  // A motion name with optional arguments: `Idle`, `Idle()`, `Grab(Pnt(1, 2, 3))`.
  void parse_motion_call(std::string& name, std::vector<ExprPtr>& args) {
    name = syntax::strip_prefix(expect_ident("a motion primitive").text, syntax::kMotionPrefix);
    if (accept(TokenKind::LParen)) {
      args = parse_arguments();
    }
  }

  // The arguments after an opening parenthesis, through the closing one. A trailing comma is allowed,
  // as in the original parsers (`Idle(1,)`, `print(a,)`).
  std::vector<ExprPtr> parse_arguments() {
    std::vector<ExprPtr> args;
    while (!at(TokenKind::RParen)) {
      args.push_back(parse_expression().expr);
      if (!accept(TokenKind::Comma)) break;
    }
    expect(TokenKind::RParen, "after the arguments");
    return args;
  }

  // receive(Motion) { cases } (v0, v1) and receive(Sender, Motion) { cases } (v2). The cases may be
  // none, as in the original parsers: such a receive runs its waiting motion forever.
  StmtPtr parse_receive() {
    StmtPtr stmt = make_stmt(StmtKind::Receive, advance().begin);
    expect(TokenKind::LParen, "after 'receive'");
    if (at(TokenKind::Ident) && peek(1).kind == TokenKind::Comma) {
      stmt->sender = syntax::strip_prefix(advance().text, syntax::kProcessPrefix);
      advance();  // ','
    }
    parse_motion_call(stmt->name, stmt->args);
    expect(TokenKind::RParen, "after the waiting motion");
    expect(TokenKind::LBrace, "to open the receive cases");
    while (!at(TokenKind::RBrace) && !at(TokenKind::End)) {
      const std::size_t start = index_;
      try {
        stmt->cases.push_back(parse_case());
        accept(TokenKind::Comma);  // the older dialects separate cases with `,`
      } catch (const SyntaxError&) {
        if (index_ == start) advance();
        synchronize_case();
      }
    }
    expect(TokenKind::RBrace, "at the end of the receive");
    return finish(std::move(stmt));
  }

  ReceiveCase parse_case() {
    ReceiveCase c;
    c.range.begin = peek().begin;
    if (at_word("case")) {
      advance();
      c.message = syntax::strip_prefix(expect_ident("a message label").text, syntax::kMessagePrefix);
      if (accept(TokenKind::LParen)) {
        while (!at(TokenKind::RParen)) {  // a trailing comma is allowed: `case c(x,) =>`
          c.params.push_back(expect_ident("a parameter name").text);
          if (!accept(TokenKind::Comma)) break;
        }
        expect(TokenKind::RParen, "after the parameters");
      }
      expect(TokenKind::Arrow, "after the case pattern");
      c.body = as_block(parse_statement());
    } else if (at(TokenKind::LParen)) {
      // v0: (msg_label, var, ..., { stmts })
      advance();
      c.message = syntax::strip_prefix(expect_ident("a message label").text, syntax::kMessagePrefix);
      expect(TokenKind::Comma, "after the message label");
      while (at(TokenKind::Ident)) {
        c.params.push_back(advance().text);
        expect(TokenKind::Comma, "after the parameter");
      }
      if (!at(TokenKind::LBrace)) fail("expected '{' to open the case body, found " + describe(peek()));
      NestingGuard guard(*this, statement_depth_, "statements");
      c.body = parse_block();
      expect(TokenKind::RParen, "at the end of the case");
    } else {
      fail("expected 'case' or '}' in receive, found " + describe(peek()));
    }
    c.range.end = last_end_;
    return c;
  }

  // Case bodies are always blocks, so that the printer can brace every case and read back the same AST.
  static StmtPtr as_block(StmtPtr body) {
    if (body->kind == StmtKind::Block) return body;
    auto block = std::make_unique<Stmt>();
    block->kind = StmtKind::Block;
    block->range = body->range;
    if (body->label) block->range.begin = body->label_range.begin;
    block->stmts.push_back(std::move(body));
    return block;
  }

  StmtPtr parse_exit() {
    StmtPtr stmt = make_stmt(StmtKind::Exit, advance().begin);
    if (accept(TokenKind::LParen)) {
      if (!at(TokenKind::RParen)) stmt->value = parse_expression().expr;
      expect(TokenKind::RParen, "after the exit value");
    }
    mark_end(*stmt);
    end_simple_statement();
    return stmt;
  }

  // checkpoint(ids) of the failure-recovery dialect: names or numbers, kept as written; `checkpoint`
  // alone is `checkpoint()`. A zero-time no-op for the checker (SEMANTICS §2).
  StmtPtr parse_checkpoint() {
    StmtPtr stmt = make_stmt(StmtKind::Checkpoint, advance().begin);
    if (accept(TokenKind::LParen)) {
      while (!at(TokenKind::RParen)) {
        if (!at(TokenKind::Ident) && !at(TokenKind::Number)) {
          fail("expected a checkpoint id (a name or a number), found " + describe(peek()));
        }
        stmt->ids.push_back(advance().text);
        if (!accept(TokenKind::Comma)) break;
      }
      expect(TokenKind::RParen, "after the checkpoint ids");
    }
    mark_end(*stmt);
    end_simple_statement();
    return stmt;
  }

  StmtPtr parse_print() {
    StmtPtr stmt = make_stmt(StmtKind::Print, advance().begin);
    if (accept(TokenKind::LParen)) stmt->args = parse_arguments();
    mark_end(*stmt);
    end_simple_statement();
    return stmt;
  }

  // x = e;  pose.x = e;  The target is built from the tokens, not parsed as an expression, so a
  // target such as `true` stays an identifier.
  StmtPtr parse_assignment() {
    StmtPtr stmt = make_stmt(StmtKind::Assign, peek().begin);
    const Token& name = advance();
    Parsed target{make_expr(ExprKind::Ident, name.begin), 1};
    target.expr->text = name.text;
    target.expr->range.end = name.end;
    while (accept(TokenKind::Dot)) {
      const Token& field = expect_ident("a field name");
      target = make_field(std::move(target), field);
    }
    stmt->target = std::move(target.expr);
    expect(TokenKind::Assign, "in assignment");
    stmt->value = parse_expression().expr;
    mark_end(*stmt);
    end_simple_statement();
    return stmt;
  }

  StmtPtr parse_motion() {
    StmtPtr stmt = make_stmt(StmtKind::Motion, peek().begin);
    parse_motion_call(stmt->name, stmt->args);
    mark_end(*stmt);
    end_simple_statement();
    return stmt;
  }

  int statement_depth_ = 0;
  std::map<std::string, SourcePos> labels_;
};

}  // namespace

std::optional<Program> parse_program(SourceFilePtr file, Diagnostics& diags) {
  if (!file) {
    diags.error(nullptr, {}, "no source file");
    return std::nullopt;
  }
  Diagnostics local;
  std::vector<Token> tokens = lex(file, local, kMaxParseErrors);
  std::optional<Program> program;
  // After too many lexical errors the token stream is cut short; parsing it would only add noise.
  if (local.error_count() < kMaxParseErrors) {
    program = Parser(file, std::move(tokens), local, local.error_count()).parse();
  }
  const bool ok = !local.has_errors();
  diags.append(local);
  if (!ok) return std::nullopt;
  return program;
}

std::optional<Program> parse_program_text(std::string_view text, std::string path, Diagnostics& diags) {
  return parse_program(make_source_file(std::move(path), std::string(text)), diags);
}

}  // namespace pgcd::frontend
