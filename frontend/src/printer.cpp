#include "pgcd/frontend/printer.h"

#include <charconv>
#include <cmath>

#include "syntax.h"

namespace pgcd::frontend {
namespace {

using syntax::Precedence;

std::string escape_string(const std::string& value) {
  static const char* kHex = "0123456789abcdef";
  std::string out = "\"";
  for (const char ch : value) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += "\\x";
          out += kHex[c >> 4];
          out += kHex[c & 0xf];
        } else {
          out += ch;  // bytes >= 0x80 (UTF-8) are kept as they are
        }
    }
  }
  return out + "\"";
}

int expr_precedence(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Unary: return Precedence::kUnary;
    case ExprKind::Binary: return syntax::precedence(e.binary_op);
    // A negative literal only comes from a built AST (the parser makes -1 a Unary); it prints as "-1",
    // which binds like a unary minus.
    case ExprKind::Number: return std::signbit(e.number) ? Precedence::kUnary : Precedence::kPostfix;
    default: return Precedence::kPostfix;
  }
}

std::string print_expr_at(const Expr& e, int min_precedence);

std::string print_list(const std::vector<ExprPtr>& args) {
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i > 0) out += ", ";
    out += print_expr_at(*args[i], Precedence::kOr);
  }
  return out;
}

bool is_dict_literal(const Expr& e) {
  if (e.text != "Dict" || e.args.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < e.args.size(); i += 2) {
    if (e.args[i]->kind != ExprKind::String) return false;
  }
  return true;
}

std::string print_unparenthesised(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Number: return format_number(e.number);
    case ExprKind::Bool: return e.boolean ? "true" : "false";
    case ExprKind::String: return escape_string(e.text);
    case ExprKind::Ident: return e.text;
    case ExprKind::Unary: return std::string(spelling(e.unary_op)) + print_expr_at(*e.args[0], Precedence::kUnary);
    case ExprKind::Binary: {
      const int p = syntax::precedence(e.binary_op);
      // Left-associative levels need parentheses on a right operand of the same level; ** is
      // right-associative, its left operand must be postfix (-2 needs parentheses) and its right
      // operand may be unary.
      const bool power = e.binary_op == BinaryOp::Pow;
      const int left_min = power ? Precedence::kPostfix : p;
      const int right_min = power ? Precedence::kUnary : p + 1;
      return print_expr_at(*e.args[0], left_min) + " " + spelling(e.binary_op) + " " +
             print_expr_at(*e.args[1], right_min);
    }
    case ExprKind::Call: {
      if (is_dict_literal(e)) {
        std::string out = "{";
        for (std::size_t i = 0; i < e.args.size(); i += 2) {
          if (i > 0) out += ", ";
          out += escape_string(e.args[i]->text) + ": " + print_expr_at(*e.args[i + 1], Precedence::kOr);
        }
        return out + "}";
      }
      return e.text + "(" + print_list(e.args) + ")";
    }
    case ExprKind::Field: return print_expr_at(*e.args[0], Precedence::kPostfix) + "." + e.text;
  }
  return "?";
}

std::string print_expr_at(const Expr& e, int min_precedence) {
  std::string text = print_unparenthesised(e);
  if (expr_precedence(e) < min_precedence) return "(" + text + ")";
  return text;
}

std::string indentation(int indent) { return std::string(static_cast<std::size_t>(std::max(indent, 0)) * 2, ' '); }

// A motion whose name is a statement keyword (from `m_skip`) keeps its prefix, or it would not read
// back as a motion.
std::string motion_name(const std::string& name) {
  return syntax::is_statement_keyword(name) ? std::string(syntax::kMotionPrefix) + name : name;
}

std::string motion_call(const Stmt& s) { return motion_name(s.name) + "(" + print_list(s.args) + ")"; }

std::string receive_header(const Stmt& s) {
  std::string out = "receive(";
  if (s.sender) out += *s.sender + ", ";
  out += motion_name(s.name);
  if (!s.args.empty()) {
    out += '(';
    out += print_list(s.args);
    out += ')';
  }
  return out + ")";
}

std::string send_text(const Stmt& s) {
  std::string out = "send(" + s.name + ", " + s.message;
  if (!s.args.empty()) {
    out += ", ";
    out += print_list(s.args);
  }
  return out + ")";
}

std::string checkpoint_text(const Stmt& s) {
  std::string out = "checkpoint(";
  for (std::size_t i = 0; i < s.ids.size(); ++i) {
    if (i > 0) out += ", ";
    out += s.ids[i];
  }
  return out + ")";
}

std::string label_prefix(const Stmt& s) { return s.label ? *s.label + ": " : ""; }

// The statement without its label and without leading indentation; `indent` applies to the lines
// after the first. Ends with a newline.
std::string print_body(const Stmt& s, int indent);

// A nested statement: a block stays on the header's line, anything else goes on its own line.
// (Built by appending: GCC 12 warns falsely, -Wrestrict, on `"literal" + std::string&&`, PR 105651.)
std::string print_nested(const Stmt& s, int indent) {
  const bool same_line = s.kind == StmtKind::Block && !s.label;
  std::string out = same_line ? " " : "\n";
  out += same_line ? print_body(s, indent) : print_stmt(s, indent + 1);
  return out;
}

std::string print_body(const Stmt& s, int indent) {
  const std::string pad = indentation(indent);
  switch (s.kind) {
    case StmtKind::Skip: return "skip;\n";
    case StmtKind::Assign: return print_expr(*s.target) + " = " + print_expr(*s.value) + ";\n";
    case StmtKind::Send: return send_text(s) + ";\n";
    case StmtKind::Motion: return motion_call(s) + ";\n";
    case StmtKind::Exit: return s.value ? "exit(" + print_expr(*s.value) + ");\n" : "exit;\n";
    case StmtKind::Print: return "print(" + print_list(s.args) + ");\n";
    case StmtKind::Checkpoint: return checkpoint_text(s) + ";\n";
    case StmtKind::Block: {
      if (s.stmts.empty()) return "{}\n";
      std::string out = "{\n";
      for (const StmtPtr& inner : s.stmts) out += print_stmt(*inner, indent + 1);
      return out + pad + "}\n";
    }
    case StmtKind::Receive: {
      if (s.cases.empty()) return receive_header(s) + " {}\n";
      std::string out = receive_header(s) + " {\n";
      for (const ReceiveCase& c : s.cases) {
        out += indentation(indent + 1) + "case " + c.message + "(";
        for (std::size_t i = 0; i < c.params.size(); ++i) out += (i > 0 ? ", " : "") + c.params[i];
        out += ") => " + label_prefix(*c.body) + print_body(*c.body, indent + 1);
      }
      return out + pad + "}\n";
    }
    case StmtKind::If: {
      std::string out = "if (" + print_expr(*s.cond) + ")" + print_nested(*s.body, indent);
      if (s.else_body) {
        const bool then_was_block = s.body->kind == StmtKind::Block && !s.body->label;
        if (then_was_block) {
          out.pop_back();  // "}\n" -> "} else ..."
          out += " else";
        } else {
          out += pad + "else";
        }
        const bool else_if = s.else_body->kind == StmtKind::If && !s.else_body->label;
        if (else_if) out += ' ';
        out += else_if ? print_body(*s.else_body, indent) : print_nested(*s.else_body, indent);
      }
      return out;
    }
    case StmtKind::While: return "while (" + print_expr(*s.cond) + ")" + print_nested(*s.body, indent);
  }
  return "skip;\n";
}

}  // namespace

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string print_expr(const Expr& expr) { return print_expr_at(expr, Precedence::kOr); }

std::string print_stmt(const Stmt& stmt, int indent) {
  return indentation(indent) + label_prefix(stmt) + print_body(stmt, indent);
}

std::string print_program(const Program& program) {
  std::string out;
  for (const StmtPtr& stmt : program.body) out += print_stmt(*stmt, 0);
  return out;
}

std::string statement_summary(const Stmt& s) {
  switch (s.kind) {
    case StmtKind::Skip: return "skip";
    case StmtKind::Assign: return print_expr(*s.target) + " = " + print_expr(*s.value);
    case StmtKind::Send: return send_text(s);
    case StmtKind::Receive: return receive_header(s);
    case StmtKind::Motion: return motion_call(s);
    case StmtKind::If: return "if (" + print_expr(*s.cond) + ")";
    case StmtKind::While: return "while (" + print_expr(*s.cond) + ")";
    case StmtKind::Exit: return s.value ? "exit(" + print_expr(*s.value) + ")" : "exit";
    case StmtKind::Print: return "print(" + print_list(s.args) + ")";
    case StmtKind::Checkpoint: return checkpoint_text(s);
    case StmtKind::Block: return "{ ... }";
  }
  return "?";
}

}  // namespace pgcd::frontend
