#include "lexer.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

namespace pgcd::frontend {
namespace {

constexpr int kEndOfInput = -1;

bool is_ident_start(int c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(int c) { return c >= '0' && c <= '9'; }
bool is_ident_char(int c) { return is_ident_start(c) || is_digit(c); }
bool is_hex_digit(int c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
int hex_value(int c) { return is_digit(c) ? c - '0' : (c | 0x20) - 'a' + 10; }

// "'@'" for printable bytes, "'\x01'" otherwise, so a message never carries raw control bytes.
std::string quote_byte(int c) {
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  static const char* kHex = "0123456789abcdef";
  return std::string("'\\x") + kHex[(c >> 4) & 0xf] + kHex[c & 0xf] + "'";
}

class Lexer {
 public:
  Lexer(const SourceFilePtr& file, Diagnostics& diags, std::size_t max_errors)
      : file_(file), text_(file->text), diags_(diags), max_errors_(max_errors) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (!stopped_) {
      skip_whitespace_and_comments();
      if (stopped_ || at_end()) break;
      if (auto token = next_token()) tokens.push_back(std::move(*token));
    }
    Token end;
    end.kind = TokenKind::End;
    end.begin = end.end = pos();
    tokens.push_back(std::move(end));
    return tokens;
  }

 private:
  bool at_end() const { return offset_ >= text_.size(); }
  int peek(std::size_t ahead = 0) const {
    const std::size_t at = offset_ + ahead;
    return at < text_.size() ? static_cast<unsigned char>(text_[at]) : kEndOfInput;
  }
  void advance() {
    if (at_end()) return;
    if (text_[offset_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++offset_;
  }
  SourcePos pos() const { return {line_, col_}; }

  void error(SourcePos at, std::string message) {
    if (stopped_) return;
    diags_.error(file_, at, std::move(message));
    if (++errors_ >= max_errors_) {
      diags_.error(file_, at, "too many errors, stopping");
      stopped_ = true;
    }
  }

  void skip_whitespace_and_comments() {
    while (!at_end() && !stopped_) {
      const int c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
        advance();
      } else if (c == '#') {
        // To the end of the line; a comment may also end the file without a newline.
        while (!at_end() && peek() != '\n') advance();
      } else if (c == '/' && peek(1) == '*') {
        skip_block_comment();
      } else {
        return;
      }
    }
  }

  // `/* ... */` is an extension of ours (no dialect of the fact sheet §8 has it); not nested.
  void skip_block_comment() {
    const SourcePos start = pos();
    advance();
    advance();
    while (!at_end()) {
      if (peek() == '*' && peek(1) == '/') {
        advance();
        advance();
        return;
      }
      advance();
    }
    error(start, "unterminated comment");
  }

  Token make(TokenKind kind, SourcePos begin) const {
    Token token;
    token.kind = kind;
    token.begin = begin;
    token.end = pos();
    return token;
  }

  Token punct(TokenKind kind, int length) {
    const SourcePos begin = pos();
    for (int i = 0; i < length; ++i) advance();
    return make(kind, begin);
  }

  std::optional<Token> next_token() {
    const int c = peek();
    if (is_ident_start(c)) return identifier();
    if (is_digit(c) || (c == '.' && is_digit(peek(1)))) return number();
    if (c == '"') return string_literal();
    switch (c) {
      case '(': return punct(TokenKind::LParen, 1);
      case ')': return punct(TokenKind::RParen, 1);
      case '{': return punct(TokenKind::LBrace, 1);
      case '}': return punct(TokenKind::RBrace, 1);
      case ',': return punct(TokenKind::Comma, 1);
      case ';': return punct(TokenKind::Semi, 1);
      case ':': return punct(TokenKind::Colon, 1);
      case '.': return punct(TokenKind::Dot, 1);
      case '+': return punct(TokenKind::Plus, 1);
      case '-': return punct(TokenKind::Minus, 1);
      case '/': return punct(TokenKind::Slash, 1);
      case '%': return punct(TokenKind::Percent, 1);
      case '*': return peek(1) == '*' ? punct(TokenKind::StarStar, 2) : punct(TokenKind::Star, 1);
      case '<': return peek(1) == '=' ? punct(TokenKind::Le, 2) : punct(TokenKind::Lt, 1);
      case '>': return peek(1) == '=' ? punct(TokenKind::Ge, 2) : punct(TokenKind::Gt, 1);
      case '!': return peek(1) == '=' ? punct(TokenKind::Ne, 2) : punct(TokenKind::Bang, 1);
      case '=':
        if (peek(1) == '=') return punct(TokenKind::EqEq, 2);
        if (peek(1) == '>') return punct(TokenKind::Arrow, 2);
        return punct(TokenKind::Assign, 1);
      case '&':
        if (peek(1) == '&') return punct(TokenKind::AndAnd, 2);
        break;
      case '|':
        if (peek(1) == '|') return punct(TokenKind::OrOr, 2);
        break;
      default:
        break;
    }
    invalid_characters();
    return std::nullopt;
  }

  // One diagnostic for a run of invalid bytes (e.g. a UTF-8 sequence), not one per byte.
  void invalid_characters() {
    const SourcePos begin = pos();
    const int first = peek();
    std::string message = "invalid character " + quote_byte(first);
    if (first == '&') message += " (did you mean '&&'?)";
    if (first == '|') message += " (did you mean '||'?)";
    error(begin, std::move(message));
    advance();
    while (!at_end()) {
      const int c = peek();
      const bool starts_token = is_ident_char(c) || c == '"' || c == '#' || c == '.' ||
                                std::string_view("(){},;:+-*/%<>!=&| \t\r\n\f\v").find(static_cast<char>(c)) !=
                                    std::string_view::npos;
      if (starts_token) break;
      advance();
    }
  }

  Token identifier() {
    const SourcePos begin = pos();
    const std::size_t start = offset_;
    while (is_ident_char(peek())) advance();
    Token token = make(TokenKind::Ident, begin);
    token.text.assign(text_, start, offset_ - start);
    return token;
  }

  // Accepts 12, 1.5, .5 and exponents (1e-3, 2E+5); the v1 dialect has no exponents and no leading
  // dot, but accepting them costs nothing and the printer may write exponents.
  Token number() {
    const SourcePos begin = pos();
    const std::size_t start = offset_;
    while (is_digit(peek())) advance();
    if (peek() == '.' && is_digit(peek(1))) {
      advance();
      while (is_digit(peek())) advance();
    }
    if ((peek() == 'e' || peek() == 'E') &&
        (is_digit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && is_digit(peek(2))))) {
      advance();
      if (peek() == '+' || peek() == '-') advance();
      while (is_digit(peek())) advance();
    }
    bool malformed = false;
    while (is_ident_char(peek()) || (peek() == '.' && is_digit(peek(1)))) {  // 12abc, 1.2.3
      malformed = true;
      advance();
    }
    Token token = make(TokenKind::Number, begin);
    token.text.assign(text_, start, offset_ - start);
    if (malformed) {
      error(begin, "invalid number '" + token.text + "'");
      return token;
    }
    const char* first = token.text.data();
    const char* last = first + token.text.size();
    double value = 0.0;
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && !std::isfinite(value))) {
      error(begin, "number out of range");
    } else if (ec != std::errc() || end != last) {
      error(begin, "invalid number '" + token.text + "'");
    } else {
      token.number = value;
    }
    return token;
  }

  Token string_literal() {
    const SourcePos begin = pos();
    advance();  // the opening quote
    std::string value;
    while (true) {
      const int c = peek();
      if (c == kEndOfInput || c == '\n') {
        error(begin, "unterminated string");
        break;
      }
      if (c == '"') {
        advance();
        break;
      }
      if (c == '\\') {
        read_escape(value);
        continue;
      }
      value += static_cast<char>(c);
      advance();
    }
    Token token = make(TokenKind::String, begin);
    token.text = std::move(value);
    return token;
  }

  void read_escape(std::string& value) {
    const SourcePos at = pos();
    advance();  // the backslash
    const int c = peek();
    switch (c) {
      case 'n': value += '\n'; break;
      case 't': value += '\t'; break;
      case 'r': value += '\r'; break;
      case '0': value += '\0'; break;
      case '\\': value += '\\'; break;
      case '"': value += '"'; break;
      case '\'': value += '\''; break;
      case 'x':
        if (is_hex_digit(peek(1)) && is_hex_digit(peek(2))) {
          value += static_cast<char>(hex_value(peek(1)) * 16 + hex_value(peek(2)));
          advance();
          advance();
          break;
        }
        error(at, "invalid escape sequence '\\x' (expected two hex digits)");
        break;
      case kEndOfInput:
      case '\n':
        return;  // the caller reports the unterminated string
      default:
        error(at, "invalid escape sequence '\\" + quote_byte(c).substr(1, quote_byte(c).size() - 2) + "'");
        value += static_cast<char>(c);
        break;
    }
    advance();
  }

  SourceFilePtr file_;
  const std::string& text_;
  Diagnostics& diags_;
  std::size_t max_errors_;
  std::size_t errors_ = 0;
  bool stopped_ = false;
  std::size_t offset_ = 0;
  std::uint32_t line_ = 1;
  std::uint32_t col_ = 1;
};

}  // namespace

const char* punctuation_spelling(TokenKind kind) {
  switch (kind) {
    case TokenKind::End:
    case TokenKind::Ident:
    case TokenKind::Number:
    case TokenKind::String: return "";
    case TokenKind::LParen: return "(";
    case TokenKind::RParen: return ")";
    case TokenKind::LBrace: return "{";
    case TokenKind::RBrace: return "}";
    case TokenKind::Comma: return ",";
    case TokenKind::Semi: return ";";
    case TokenKind::Colon: return ":";
    case TokenKind::Dot: return ".";
    case TokenKind::Arrow: return "=>";
    case TokenKind::Assign: return "=";
    case TokenKind::Plus: return "+";
    case TokenKind::Minus: return "-";
    case TokenKind::Star: return "*";
    case TokenKind::Slash: return "/";
    case TokenKind::Percent: return "%";
    case TokenKind::StarStar: return "**";
    case TokenKind::Lt: return "<";
    case TokenKind::Le: return "<=";
    case TokenKind::Gt: return ">";
    case TokenKind::Ge: return ">=";
    case TokenKind::EqEq: return "==";
    case TokenKind::Ne: return "!=";
    case TokenKind::AndAnd: return "&&";
    case TokenKind::OrOr: return "||";
    case TokenKind::Bang: return "!";
  }
  return "";
}

std::string describe(const Token& token) {
  switch (token.kind) {
    case TokenKind::End: return "end of file";
    case TokenKind::Ident: return "identifier '" + token.text + "'";
    case TokenKind::Number: return "number '" + token.text + "'";
    case TokenKind::String: return "string literal";
    default: return std::string("'") + punctuation_spelling(token.kind) + "'";
  }
}

std::vector<Token> lex(const SourceFilePtr& file, Diagnostics& diags, std::size_t max_errors) {
  return Lexer(file, diags, max_errors).run();
}

}  // namespace pgcd::frontend
