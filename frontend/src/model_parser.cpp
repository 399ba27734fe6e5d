// Recursive-descent parser for model files (docs/model-language.md §1). Keywords are identifiers
// recognised by position, as in programs, so `state`, `pre` or `world` stay usable as names of
// frames and labels in places where no keyword is expected.
#include "pgcd/frontend/model_parser.h"

#include <set>
#include <utility>

#include "lexer.h"
#include "pgcd/frontend/parser.h"
#include "token_parser.h"

namespace pgcd::frontend {
namespace {

bool is_item_keyword(std::string_view word) {
  return word == "import" || word == "type" || word == "world" || word == "process" || word == "obstacle" ||
         word == "connect" || word == "touching" || word == "initial" || word == "annotate";
}

// Byte offset of a 1-based position in `text` (positions count bytes).
std::size_t offset_of(const std::string& text, SourcePos pos) {
  std::size_t offset = 0;
  for (std::uint32_t line = 1; line < pos.line && offset < text.size(); ++offset) {
    if (text[offset] == '\n') ++line;
  }
  return std::min(text.size(), offset + (pos.col == 0 ? 0 : pos.col - 1));
}

class ModelParser : public TokenParser {
 public:
  using TokenParser::TokenParser;

  ModelFile parse() {
    ModelFile model;
    model.file = file_;
    try {
      while (!at(TokenKind::End)) {
        const std::size_t start = index_;
        try {
          parse_item(model);
        } catch (const SyntaxError&) {
          if (index_ == start) advance();
          synchronize_item();
        }
      }
    } catch (const ParseAbort&) {
    }
    return model;
  }

  // The ranges [begin, end) of inline program bodies, whose lexical errors the program parser reports.
  const std::vector<SourceRange>& inline_ranges() const { return inline_ranges_; }

 private:
  // ------------------------------------------------------------ recovery

  // Skips to the next declaration keyword that follows a `;` or `}` outside braces.
  void synchronize_item() {
    int braces = 0;
    while (!at(TokenKind::End)) {
      const bool after_end = index_ == 0 || tokens_[index_ - 1].kind == TokenKind::Semi ||
                             tokens_[index_ - 1].kind == TokenKind::RBrace;
      if (braces == 0 && after_end && at(TokenKind::Ident) && is_item_keyword(peek().text)) return;
      if (at(TokenKind::LBrace)) ++braces;
      if (at(TokenKind::RBrace) && --braces < 0) braces = 0;
      advance();
    }
  }

  // Skips past the `;` that ends a member, or to the `}` that closes the enclosing block.
  void synchronize_member() {
    int braces = 0;
    while (!at(TokenKind::End)) {
      if (braces == 0) {
        if (at(TokenKind::Semi)) {
          advance();
          return;
        }
        if (at(TokenKind::RBrace)) return;
      }
      if (at(TokenKind::LBrace)) ++braces;
      if (at(TokenKind::RBrace)) --braces;
      advance();
    }
  }

  // Parses `{ member* }` with recovery per member.
  template <typename ParseMember>
  void parse_block(std::string_view what, ParseMember parse_member) {
    expect(TokenKind::LBrace, "to open the " + std::string(what));
    NestingGuard guard(*this, block_depth_, "blocks");
    while (!at(TokenKind::RBrace) && !at(TokenKind::End)) {
      const std::size_t start = index_;
      try {
        parse_member();
      } catch (const SyntaxError&) {
        if (index_ == start) advance();
        synchronize_member();
      }
    }
    expect(TokenKind::RBrace, "at the end of the " + std::string(what));
  }

  // ------------------------------------------------------------ helpers

  Name name_of(const Token& token) const { return Name{token.text, SourceRange{token.begin, token.end}}; }
  Name expect_name(std::string_view what) { return name_of(expect_ident(what)); }
  ExprPtr expression() { return parse_expression().expr; }
  void end_member() { expect(TokenKind::Semi, "at the end of the declaration"); }

  std::vector<Name> name_list(std::string_view what) {
    std::vector<Name> names;
    do {
      names.push_back(expect_name(what));
    } while (accept(TokenKind::Comma));
    return names;
  }

  // ------------------------------------------------------------ items

  void parse_item(ModelFile& model) {
    if (!at(TokenKind::Ident) || !is_item_keyword(peek().text)) {
      fail("expected a declaration (import, type, world, process, obstacle, connect, touching, initial, "
           "annotate), found " + describe(peek()));
    }
    const std::string word = peek().text;
    const SourcePos begin = advance().begin;
    if (word == "import") {
      const Token& path = expect(TokenKind::String, "after 'import'");
      model.imports.push_back(ImportDecl{name_of(path)});
      end_member();
    } else if (word == "type") {
      model.types.push_back(parse_type());
    } else if (word == "world") {
      if (!model.has_world) model.world_range = {begin, begin};
      model.has_world = true;
      parse_block("world", [&] {
        expect_word("mount", "in the world");
        WorldMount mount;
        mount.name = expect_name("a mount name");
        expect(TokenKind::Assign, "after the mount name");
        mount.value = expression();
        end_member();
        model.world_mounts.push_back(std::move(mount));
      });
    } else if (word == "process") {
      model.processes.push_back(parse_process());
    } else if (word == "obstacle") {
      ObstacleDecl obstacle;
      obstacle.name = expect_name("an obstacle name");
      obstacle.place.range = {obstacle.name.range.end, obstacle.name.range.end};
      if (accept_word("on")) obstacle.place = parse_place();
      expect(TokenKind::Assign, "before the obstacle's shape");
      obstacle.shape = expression();
      end_member();
      model.obstacles.push_back(std::move(obstacle));
    } else if (word == "connect") {
      ConnectDecl connect;
      connect.range.begin = begin;
      connect.from_component = expect_name("a process name");
      expect(TokenKind::Dot, "between the process and its variable");
      connect.from_var = expect_name("a state variable");
      expect_word("to", "in 'connect'");
      connect.to_component = expect_name("a process name");
      expect(TokenKind::Dot, "between the process and its input");
      connect.to_input = expect_name("an input");
      connect.range.end = last_end_;
      end_member();
      model.connects.push_back(std::move(connect));
    } else if (word == "touching") {
      TouchingDecl touching;
      touching.range.begin = begin;
      touching.first = expect_name("a process or obstacle name");
      expect(TokenKind::Comma, "between the two names");
      touching.second = expect_name("a process or obstacle name");
      touching.range.end = last_end_;
      end_member();
      model.touchings.push_back(std::move(touching));
    } else if (word == "initial") {
      InitialDecl initial;
      initial.process = expect_name("a process name");
      parse_block("initial state", [&] {
        Assignment assignment;
        assignment.var = expect_name("a state variable");
        expect(TokenKind::Assign, "after the variable");
        assignment.value = expression();
        end_member();
        initial.values.push_back(std::move(assignment));
      });
      model.initials.push_back(std::move(initial));
    } else {  // annotate
      AnnotateDecl annotate;
      annotate.process = expect_name("a process name");
      parse_block("annotations", [&] {
        Annotation annotation;
        annotation.labels = name_list("a label");
        expect(TokenKind::Colon, "after the labels");
        annotation.formula = expression();
        end_member();
        annotate.annotations.push_back(std::move(annotation));
      });
      model.annotates.push_back(std::move(annotate));
    }
  }

  Place parse_place() {
    Place place;
    place.range.begin = peek().begin;
    Name first = expect_name("'world' or a process name");
    if (first.text == "world") {
      if (accept(TokenKind::Dot)) place.mount = expect_name("a world mount");
    } else {
      place.component = std::move(first);
      expect(TokenKind::Dot, "between the process and its mount");
      place.mount = expect_name("a mount name");
    }
    place.range.end = last_end_;
    return place;
  }

  ProcessDecl parse_process() {
    ProcessDecl process;
    process.name = expect_name("a process name");
    expect(TokenKind::Colon, "after the process name");
    process.type = expect_name("a type name");
    if (accept(TokenKind::LParen)) {
      do {
        ParamDecl param;
        param.name = expect_name("a parameter name");
        expect(TokenKind::Assign, "after the parameter name");
        param.value = expression();
        process.overrides.push_back(std::move(param));
      } while (accept(TokenKind::Comma));
      expect(TokenKind::RParen, "after the parameters");
    }
    expect_word("on", "after the process type");
    process.place = parse_place();
    if (accept_word("runs")) {
      process.program_path = name_of(expect(TokenKind::String, "after 'runs'"));
      end_member();
    } else if (at_word("program")) {
      advance();
      process.inline_program = parse_inline_program();
    } else {
      fail("expected 'runs' or 'program' after the place, found " + describe(peek()));
    }
    return process;
  }

  // The body between balanced braces goes to the program parser, on a copy of the model text with
  // everything outside the braces blanked (newlines kept), so its positions are the model file's.
  std::optional<Program> parse_inline_program() {
    const Token& open = expect(TokenKind::LBrace, "to open the program");
    const SourcePos body_begin = open.end;
    int depth = 1;
    while (!at(TokenKind::End)) {
      if (at(TokenKind::LBrace)) ++depth;
      if (at(TokenKind::RBrace) && --depth == 0) break;
      advance();
    }
    const SourcePos body_end = peek().begin;
    expect(TokenKind::RBrace, "at the end of the program");
    inline_ranges_.push_back({body_begin, body_end});
    std::string text = file_->text;
    const std::size_t from = offset_of(text, body_begin);
    const std::size_t to = offset_of(text, body_end);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if ((i < from || i >= to) && text[i] != '\n') text[i] = ' ';
    }
    Diagnostics local;
    std::optional<Program> program = parse_program(make_source_file(file_->path, std::move(text)), local);
    // Positions in the blanked copy are the model file's: report (and keep) them against the model
    // file, so that diagnostics and traces show its real lines.
    for (const Diagnostic& d : local.all()) {
      if (d.severity == Severity::Error) diags_.error(file_, d.pos, d.message);
      if (d.severity == Severity::Warning) diags_.warning(file_, d.pos, d.message);
      if (d.severity == Severity::Note) diags_.note(file_, d.pos, d.message);
    }
    errors_ += local.error_count();
    if (!program) return std::nullopt;
    program->file = file_;
    return program;
  }

  // ------------------------------------------------------------ types

  TypeDecl parse_type() {
    TypeDecl type;
    type.name = expect_name("a type name");
    if (accept_word("extends")) type.base = expect_name("a base type");
    parse_block("type", [&] { parse_member(type); });
    return type;
  }

  void parse_member(TypeDecl& type) {
    if (!at(TokenKind::Ident)) fail("expected a type member, found " + describe(peek()));
    const std::string word = peek().text;
    const SourcePos begin = peek().begin;
    if (word == "param") {
      advance();
      ParamDecl param;
      param.name = expect_name("a parameter name");
      expect(TokenKind::Assign, "after the parameter name");
      param.value = expression();
      end_member();
      type.params.push_back(std::move(param));
    } else if (word == "state") {
      advance();
      StateDecl state;
      state.name = expect_name("a state variable name");
      if (accept_word("between")) {
        state.lower = expression();
        expect_word("and", "between the bounds");
        state.upper = expression();
      }
      end_member();
      type.states.push_back(std::move(state));
    } else if (word == "input") {
      advance();
      type.inputs.push_back(expect_name("an input name"));
      end_member();
    } else if (word == "invariant") {
      advance();
      type.invariants.push_back(expression());
      end_member();
    } else if (word == "def" || word == "shape") {
      advance();
      MacroDecl macro;
      macro.is_shape = word == "shape";
      macro.name = expect_name("a definition name");
      if (accept(TokenKind::LParen)) {
        if (!at(TokenKind::RParen)) macro.params = name_list("a parameter name");
        expect(TokenKind::RParen, "after the parameters");
      }
      expect(TokenKind::Assign, "after the definition's name");
      macro.body = expression();
      end_member();
      type.macros.push_back(std::move(macro));
    } else if (word == "frame" || word == "mount") {
      advance();
      FrameDecl frame;
      frame.is_mount = word == "mount";
      frame.name = expect_name("a frame name");
      expect(TokenKind::Assign, "after the frame name");
      frame.value = expression();
      end_member();
      type.frames.push_back(std::move(frame));
    } else if (word == "footprint") {
      advance();
      FootprintDecl footprint;
      footprint.range.begin = begin;
      if (accept_word("own")) {
        footprint.role = FootprintRole::Own;
      } else if (accept_word("abstract")) {
        footprint.role = FootprintRole::Abstract;
      } else {
        fail("expected 'own' or 'abstract' after 'footprint', found " + describe(peek()));
      }
      expect(TokenKind::Assign, "after the footprint role");
      footprint.shape = expression();
      footprint.range.end = last_end_;
      end_member();
      type.footprints.push_back(std::move(footprint));
    } else if (word == "motion") {
      advance();
      type.motions.push_back(parse_motion());
    } else {
      fail("expected a type member (param, state, input, invariant, def, shape, frame, mount, footprint, "
           "motion), found " + describe(peek()));
    }
  }

  MotionParam parse_motion_param() {
    MotionParam param;
    param.name = expect_name("a parameter name");
    expect(TokenKind::Colon, "after the parameter name");
    const Token& sort = expect_ident("a parameter sort (scalar, point, vector)");
    if (sort.text == "scalar") {
      param.sort = Sort::Scalar;
    } else if (sort.text == "point") {
      param.sort = Sort::Point;
    } else if (sort.text == "vector") {
      param.sort = Sort::Vector;
    } else {
      error(sort.begin, "unknown parameter sort '" + sort.text + "' (expected scalar, point or vector)");
      throw SyntaxError{};
    }
    if (accept_word("in")) {
      if (param.sort == Sort::Scalar) {
        error(last_end_, "a scalar parameter has no frame");
        throw SyntaxError{};
      }
      param.frame = expect_name("a frame name");
    }
    return param;
  }

  MotionDecl parse_motion() {
    MotionDecl motion;
    motion.name = expect_name("a motion name");
    expect(TokenKind::LParen, "after the motion name");
    if (!at(TokenKind::RParen)) {
      do {
        motion.params.push_back(parse_motion_param());
      } while (accept(TokenKind::Comma));
    }
    expect(TokenKind::RParen, "after the motion parameters");
    std::set<std::string> items;
    parse_block("motion", [&] { parse_motion_item(motion, items); });
    return motion;
  }

  // Each item may appear once per motion.
  void claim_item(const MotionDecl& motion, std::set<std::string>& items, const std::string& item, SourcePos at) {
    if (!items.insert(item).second) {
      error(at, "duplicate '" + item + "' in motion '" + motion.name.text + "'");
      throw SyntaxError{};
    }
  }

  void parse_motion_item(MotionDecl& motion, std::set<std::string>& items) {
    if (!at(TokenKind::Ident)) fail("expected a motion item, found " + describe(peek()));
    const std::string word = peek().text;
    const SourcePos begin = advance().begin;
    if (word == "modifies" || word == "pre" || word == "inv" || word == "post" || word == "duration") {
      claim_item(motion, items, word, begin);
    }
    if (word == "modifies") {
      motion.modifies_range.begin = begin;
      std::vector<Name> names;
      if (!at(TokenKind::Semi)) {
        do {
          Name name = expect_name("a state variable");
          // `Other.x` is parsed so that the checker can say why it is wrong.
          if (accept(TokenKind::Dot)) {
            const Token& var = expect_ident("a variable name");
            name.text += "." + var.text;
            name.range.end = var.end;
          }
          names.push_back(std::move(name));
        } while (accept(TokenKind::Comma));
      }
      motion.modifies_range.end = last_end_;
      motion.modifies = std::move(names);
      end_member();
    } else if (word == "pre" || word == "inv" || word == "post") {
      ExprPtr& slot = word == "pre" ? motion.pre : word == "inv" ? motion.inv : motion.post;
      slot = expression();
      end_member();
    } else if (word == "footprint") {
      FootprintDecl footprint;
      footprint.range.begin = begin;
      bool all = false;
      if (accept_word("pre")) {
        footprint.role = FootprintRole::Pre;
      } else if (accept_word("inv")) {
        footprint.role = FootprintRole::Inv;
      } else if (accept_word("post")) {
        footprint.role = FootprintRole::Post;
      } else {
        all = true;
        footprint.role = FootprintRole::Pre;
      }
      // `footprint = S` sets all three roles; `footprint pre = S` (before or after it) overrides one.
      if (all) {
        claim_item(motion, items, "footprint", begin);
      } else {
        claim_item(motion, items, std::string("footprint ") + footprint_role_name(footprint.role), begin);
      }
      expect(TokenKind::Assign, "after 'footprint'");
      footprint.shape = expression();
      footprint.range.end = last_end_;
      end_member();
      if (all) {
        motion.footprint_all_roles = true;
        motion.footprints.insert(motion.footprints.begin(), std::move(footprint));
      } else {
        motion.footprints.push_back(std::move(footprint));
      }
    } else if (word == "duration") {
      motion.duration_range.begin = begin;
      if (accept_word("between")) {
        motion.duration_min = expression();
        expect_word("and", "between the durations");
        motion.duration_max = expression();
      } else {
        motion.duration_min = expression();
      }
      motion.duration_range.end = last_end_;
      end_member();
    } else if (word == "trajectory") {
      TrajectoryDecl t;
      t.range.begin = begin;
      t.var = expect_name("the variable the trajectory moves");
      claim_item(motion, items, "trajectory " + t.var.text, begin);
      expect(TokenKind::LParen, "after the trajectory's variable (the time: 'trajectory x(s) = ...')");
      t.time = expect_name("the name of the normalised time");
      expect(TokenKind::RParen, "after the trajectory's time");
      expect(TokenKind::Assign, "in the trajectory");
      t.value = expression();
      t.range.end = last_end_;
      end_member();
      motion.trajectories.push_back(std::move(t));
    } else {
      error(begin, "expected a motion item (modifies, pre, inv, post, footprint, duration, trajectory), found "
                   "identifier '" + word + "'");
      throw SyntaxError{};
    }
  }

  int block_depth_ = 0;
  std::vector<SourceRange> inline_ranges_;
};

bool before(SourcePos a, SourcePos b) { return a.line < b.line || (a.line == b.line && a.col < b.col); }

}  // namespace

std::optional<ModelFile> parse_model_file(SourceFilePtr file, Diagnostics& diags) {
  if (!file) {
    diags.error(nullptr, {}, "no source file");
    return std::nullopt;
  }
  Diagnostics lexical;
  std::vector<Token> tokens = lex(file, lexical, kMaxParseErrors);
  Diagnostics parsing;
  std::optional<ModelFile> model;
  if (lexical.error_count() < kMaxParseErrors) {
    ModelParser parser(file, std::move(tokens), parsing, lexical.error_count());
    model = parser.parse();
    // Lexical errors inside an inline program were reported by the program parser already.
    Diagnostics kept;
    for (const Diagnostic& d : lexical.all()) {
      bool inside = false;
      for (const SourceRange& r : parser.inline_ranges()) {
        if (!before(d.pos, r.begin) && before(d.pos, r.end)) inside = true;
      }
      if (inside) continue;
      if (d.severity == Severity::Error) kept.error(d.file, d.pos, d.message);
      if (d.severity == Severity::Warning) kept.warning(d.file, d.pos, d.message);
      if (d.severity == Severity::Note) kept.note(d.file, d.pos, d.message);
    }
    lexical = std::move(kept);
  }
  const bool ok = !lexical.has_errors() && !parsing.has_errors();
  diags.append(lexical);
  diags.append(parsing);
  if (!ok) return std::nullopt;
  return model;
}

std::optional<ModelFile> parse_model_text(std::string_view text, std::string path, Diagnostics& diags) {
  return parse_model_file(make_source_file(std::move(path), std::string(text)), diags);
}

}  // namespace pgcd::frontend
