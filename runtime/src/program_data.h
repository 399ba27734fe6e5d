// The concrete data of the programs (SEMANTICS §2 and §3 "Data"), as pgcd-run executes them: every local
// variable has a value, computed in IEEE doubles as the original's Python does, and conditions are decided
// by those values (the checker tracks only part of the data; the runtime tracks all of it).
//
// Points and vectors are held in the root frame of the process that holds them; a payload is shifted into
// the receiver's root frame at the send (SEMANTICS §3), by the frames of the physical state at that moment.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/model_state.h"

namespace pgcd::runtime {

struct DataValue {
  enum class Kind { Number, Bool, Point, Vector, String };
  Kind kind = Kind::Number;
  double number = 0;          // Number; a Bool reads as 1 or 0 where it meets a number
  bool boolean = false;       // Bool
  Eigen::Vector3d xyz{0, 0, 0};  // Point, Vector
  std::string text;           // String (print only)

  static DataValue of_number(double d);
  static DataValue of_bool(bool b);
  static DataValue of_point(const Eigen::Vector3d& p);
  static DataValue of_vector(const Eigen::Vector3d& v);
};

// "3", "true", "Pnt(1, 0, 0)": the value as the event log prints it.
std::string to_text(const DataValue& v);

// One process's local store.
using Store = std::map<std::string, DataValue>;

// A run-time error of a program (an unassigned variable, an operation on the wrong kind of value): where
// it happened, as a diagnostic of the program's file.
struct DataError {
  frontend::Diagnostic diagnostic;
};

// Evaluates program expressions of one process against its store and the physical state (`P_v` reads
// process P's state variable or input v, the longest process name that fits). Throws DataError.
class ProgramData {
 public:
  ProgramData(const frontend::ModelInfo& info, const frontend::SourceFilePtr& file);

  DataValue evaluate(const frontend::Expr& e, const Store& store, const geometry::StateValues& physical) const;
  // A condition: a number is true when nonzero (NaN is nonzero); `&&` and `||` evaluate their right
  // operand only when the left does not decide.
  bool truth(const frontend::Expr& e, const Store& store, const geometry::StateValues& physical) const;
  // `target = value`: a variable, or one coordinate of a point or vector variable (`p.x = 1`).
  void assign(const frontend::Expr& target, DataValue value, Store& store) const;

  // The physical variable `name` denotes ("C.x" for C_x), if any.
  std::optional<std::string> physical_name(const std::string& name) const;

 private:
  [[noreturn]] void fail(const frontend::Expr& at, const std::string& message) const;
  double number(const DataValue& v, const frontend::Expr& at) const;

  const frontend::ModelInfo& info_;
  frontend::SourceFilePtr file_;
};

}  // namespace pgcd::runtime
