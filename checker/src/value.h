// Tracked data values (SEMANTICS.md §3 "Data") and the compiled expressions that compute them.
//
// A value is either known exactly (a number, a boolean, a point whose coordinates may each be known or
// not) or Unknown. Unknown is not an error: it stands for "any value" (a physical state variable, a
// sensor, a never-assigned variable, a payload the sender does not track), and a condition that
// depends on it is a nondeterministic choice of both branches.
//
// Frames. A point (or vector) is in the root frame of the process that holds it. A point received from
// a process attached at another place (ProcessSpec::place) is shifted into the receiver's frame by a
// transform over the physical state (SEMANTICS §3), which the checker does not compute: it keeps the
// sender's coordinates and the sender (`sender_frame`), so that the VCs can build the shifted term. Such a
// value is Unknown to every operation but passing it on (a payload, a motion argument). The shift is
// taken at the state of the send, which is the state at the start of the next round (zero-time steps do
// not move anything). A round marks every such value `after_round`: the frames may have moved since, and
// the VCs can only use the point if neither frame depends on the physical state.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/frontend/ast.h"

namespace pgcd::checker {

struct Value {
  enum class Kind : std::uint8_t { Unknown, Number, Bool, Point };
  Kind kind = Kind::Unknown;
  bool boolean = false;              // Bool
  std::array<double, 3> v{0, 0, 0};  // Number: v[0]; Point: the coordinates
  std::uint8_t known = 0;            // Point: bit i set when v[i] is known
  std::uint16_t sender_frame = 0;    // Point: 0, or 1 + the process in whose root frame v is written
  bool after_round = false;          // Point in a sender's frame: a round has passed since the send

  static Value unknown() { return {}; }
  static Value number(double d);
  static Value from_bool(bool b);
  static Value point(std::array<std::optional<double>, 3> c);

  bool is_unknown() const { return kind == Kind::Unknown; }
  bool in_sender_frame() const { return sender_frame != 0; }
  friend bool operator==(const Value&, const Value&) = default;
};

// Three-valued truth of a condition.
enum class Truth { False, True, Unknown };

// A number is true when nonzero (NaN is nonzero); a boolean is itself; anything else is Unknown.
Truth truth_of(const Value& v);

// The argument values of a motion as the combinations report them: a number is one entry, a point
// its three coordinates, a boolean 1 or 0, anything else one unknown entry; NaN is unknown.
void flatten_args(const Value& v, std::vector<std::optional<double>>& out);

// One-line text of a value for traces and hints ("3", "true", "Pnt(1, ?, 0)", "?").
std::string to_text(const Value& v);

// An expression compiled against one process's variable slots. Identifiers become slot reads (or
// constant Unknown when the variable is not tracked), so evaluation never looks up names.
struct CExpr {
  enum class Op : std::uint8_t {
    Const,    // value
    Slot,     // slot
    Unary,    // unary, args[0]
    Binary,   // binary, args[0], args[1]
    Call,     // call, args
    Field,    // field (0, 1, 2 for x, y, z; -1 unknown field), args[0]
  };
  enum class Fn : std::uint8_t { Sin, Cos, Tan, Atan2, Abs, Sqrt, Pnt, Other };

  Op op = Op::Const;
  Value value;
  std::int32_t slot = -1;
  frontend::UnaryOp unary = frontend::UnaryOp::Neg;
  frontend::BinaryOp binary = frontend::BinaryOp::Add;
  Fn fn = Fn::Other;
  std::int8_t field = -1;
  std::vector<CExpr> args;
};

// Compiles `e`; `slot_of` maps an identifier to its slot, or -1 when the variable is not tracked.
CExpr compile_expr(const frontend::Expr& e, const std::function<int(const std::string&)>& slot_of);

// Evaluates `e` over the slot values `slots` (the process's tracked variables). IEEE double
// arithmetic throughout; `%` is the floored modulo of the original Python tool.
Value eval(const CExpr& e, const Value* slots);

// True when `e` is the literal `true` or `false` (the only conditions --abstract-data decides).
bool is_bool_literal(const frontend::Expr& e);

}  // namespace pgcd::checker
