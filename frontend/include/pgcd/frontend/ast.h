// The abstract syntax of PGCD programs (SEMANTICS.md §2), shared by all dialects of the fact sheet §8.
//
// Nodes are plain structs tagged by a kind; each field comment says for which kinds it is meaningful.
// Every node carries the source range it was parsed from. Dialect differences (m_ prefixes, `;`
// separators, v0 tuple cases, missing parentheses) are normalised away by the parser; the printer
// writes one canonical syntax that the parser reads back to an equal AST (see ast_equal).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/frontend/source.h"

namespace pgcd::frontend {

// ---------------------------------------------------------------- expressions

enum class ExprKind {
  Number,  // number
  Bool,    // boolean
  String,  // text (the unescaped string value)
  Ident,   // text (the identifier)
  Unary,   // unary_op, args[0]
  Binary,  // binary_op, args[0] (left), args[1] (right)
  Call,    // text (the callee: sin, cos, tan, atan2, abs, sqrt, Pnt, Vec or any other name), args;
           // the pre-v0 dict literal {"x": 1, "y": 2} is the Call `Dict` with args "x", 1, "y", 2
  Field,   // text (the field name), args[0] (the object): a.b
};

enum class UnaryOp { Neg, Not };

enum class BinaryOp {
  Add, Sub, Mul, Div, Mod, Pow,
  Lt, Le, Gt, Ge, Eq, Ne,
  And, Or,
};

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
  ExprKind kind = ExprKind::Number;
  SourceRange range;
  double number = 0.0;
  bool boolean = false;
  std::string text;
  UnaryOp unary_op = UnaryOp::Neg;
  BinaryOp binary_op = BinaryOp::Add;
  std::vector<ExprPtr> args;
};

// ---------------------------------------------------------------- statements

enum class StmtKind {
  Skip,     //
  Assign,   // target (Ident or Field expression), value
  Send,     // name (destination process), message (label), args (payload)
  Receive,  // sender (optional filter), name (waiting motion), args (its arguments), cases
  Motion,   // name (motion primitive, m_ prefix stripped), args
  If,       // cond, body (then), else_body (may be null)
  While,    // cond, body
  Exit,     // value (may be null: `exit` with no argument)
  Print,    // args (strings and expressions)
  Block,    // stmts
  Checkpoint,  // ids: `checkpoint(1, a)` of the failure-recovery dialect, a zero-time no-op (SEMANTICS §2)
};

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;

// One `case l(x, y) => S` of a receive. The v0 form `(msg_l, x, { S })` maps to the same node.
struct ReceiveCase {
  SourceRange range;
  std::string message;               // the label to match, prefix (msg_) stripped
  std::vector<std::string> params;   // names bound to the payload, in order
  StmtPtr body;                      // never null; the parser always makes it a Block (possibly empty)
};

struct Stmt {
  StmtKind kind = StmtKind::Skip;
  SourceRange range;                  // the statement without its label
  std::optional<std::string> label;   // the user's label `A0:` if any
  SourceRange label_range;            // meaningful when label is set

  std::string name;                   // Send: destination; Receive/Motion: motion name
  std::string message;                // Send: message label
  std::optional<std::string> sender;  // Receive: only this sender is accepted (v2 dialect)
  std::vector<ExprPtr> args;          // Send payload; Motion/Receive motion arguments; Print items
  std::vector<ReceiveCase> cases;     // Receive
  ExprPtr target;                     // Assign
  ExprPtr value;                      // Assign; Exit (may be null)
  ExprPtr cond;                       // If, While
  StmtPtr body;                       // If (then), While
  StmtPtr else_body;                  // If (may be null)
  std::vector<StmtPtr> stmts;         // Block
  std::vector<std::string> ids;       // Checkpoint: the ids as written (names, or numbers as spelled)
};

// A whole program: the statements of one process, in order. Reaching the end terminates the process.
struct Program {
  SourceFilePtr file;                 // never null for a parsed program
  std::vector<StmtPtr> body;
};

// Structural equality that ignores source ranges (used by the round-trip tests).
bool ast_equal(const Expr& a, const Expr& b);
bool ast_equal(const Stmt& a, const Stmt& b);
bool ast_equal(const Program& a, const Program& b);

// Whether `e` is a point or vector written out, `Pnt(...)` or `Vec(...)` (a motion argument read in its
// parameter's frame, docs/model-language.md §5).
bool is_point_literal(const Expr& e);

// Spelling helpers shared by the printer, the checker's traces and the Promela emitter.
const char* spelling(UnaryOp op);   // "-", "!"
const char* spelling(BinaryOp op);  // "+", "&&", ...

}  // namespace pgcd::frontend
