// The Promela encoding of SEMANTICS.md §3, written straight from the AST (see promela.h for why).
//
// Encoding
// - One `active proctype` per process, and one round scheduler `Sched`.
// - `byte at[N]`: where process i is. 0: running (zero-time steps); 1..a_i: waiting at motion
//   statement k; a_i+1..b_i: waiting at receive k; 255 (TERM): terminated. A process announces a
//   motion point by writing at[i] and then blocks; the scheduler releases motion statements by
//   writing 0, and leaves receives where they are.
// - `byte last[N]`: the motion point of process i's last round (0: none yet), for parked entries.
// - One rendezvous channel (size 0) per receiver: {sender id, label id, (value, known bit)*}. A
//   receive case is a receive with constant label (and constant sender when the receive names one),
//   so SPIN's rendezvous matching is exactly SEMANTICS' matching. The receive and the reset of at[i]
//   are one atomic step.
// - The scheduler's round fires on `timeout` (no statement of any process is executable: maximal
//   progress) when every process is at a motion point and not all are terminated. It prints the
//   COMBO line, records last[], and releases the motion statements; all in one atomic step.
// - End states: the scheduler waits at an `end` label; a process is at a valid end only after it
//   terminated. So SPIN's "invalid end state" is exactly a SEMANTICS deadlock: nothing can move and
//   some process has not terminated. A system where everyone waits in receives keeps taking rounds
//   (a cycle of states), never an end state. When nothing can move and some process is not at a
//   motion point (it can only be blocked at a send), the scheduler also prints `DEADLOCK` and blocks
//   outside its end label, so each deadlock is both printed and an invalid end state.
// - Data (default): each variable that influences a condition, a payload that a receiver uses, or a
//   motion argument is a `short` value plus a `bit` known flag (value 0 when unknown, so equal data
//   is one state). A condition with all operands known takes only its branch; otherwise both. The
//   encoding handles integers and booleans; any value it cannot represent exactly (a non-integer,
//   `/`, `**`, calls, points, fields) that could be known at a place that matters is an error
//   diagnostic, never a silently different model. Values that can never be known (they read a
//   never-assigned variable such as a physical variable or a sensor) are simply unknown.
//   DataSemantics::Abstract (the paper's abstraction) tracks no variable at all: every condition but
//   the literals true/false is nondeterministic, and a motion argument is known only when it is a
//   constant expression.
//
// COMBO line format, one per round, one entry per process in SystemSpec order:
//   COMBO <process>=<line>:<col>:<motion>[(<arg>,...)] ... <process>=parked@<line>:<col> ...
// <line>:<col> is the begin of the motion or receive statement (without its label); <motion> the
// motion name (the waiting motion for a receive); each <arg> is one flattened argument value (points
// give three) written as an integer when integral, otherwise as frontend::format_number writes it,
// or `?` when unknown. The parentheses are omitted when there are no arguments. A terminated process
// is `parked@<line>:<col>` with the location of its last round's motion point, or `parked@none`
// when it never took part in a round. This carries exactly checker::ComboEntry's information (the
// label, the waiting flag and the argument texts follow from the location).
#include "pgcd/checker/promela.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pgcd/frontend/printer.h"

namespace pgcd::checker {
namespace {

using frontend::BinaryOp;
using frontend::Expr;
using frontend::ExprKind;
using frontend::Program;
using frontend::Stmt;
using frontend::StmtKind;
using frontend::UnaryOp;

constexpr int kTerm = 255;
constexpr int kNoSender = 254;  // a receive that names no process of the system never matches
constexpr double kShortMin = -32768.0;
constexpr double kShortMax = 32767.0;

// The type of a value when it is known. `Other` is anything the encoding cannot represent.
enum class Type : std::uint8_t { None, Num, Bool, Other };

Type join(Type a, Type b) {
  if (a == Type::None) return b;
  if (b == Type::None) return a;
  return a == b ? a : Type::Other;
}

struct VarInfo {
  bool maybe_known = false;  // some assignment can make it known
  Type type = Type::None;    // join of the types of the values it can be assigned when known
  bool relevant = false;     // influences a condition, a used payload or a motion argument
  std::string pname;         // Promela base name
};

// A compiled expression: `known` and `value` are Promela expressions (value meaningful only when
// known). `known == "0"` means the value is never known.
struct CompiledExpr {
  std::string known = "0";
  std::string value = "0";
  Type type = Type::None;  // None when never known
  const Expr* bad = nullptr;  // the subexpression that makes a known value unrepresentable
};

std::string or_known(const std::string& a, const std::string& b) {
  if (a == "1" || b == "1") return "1";
  if (a == "0") return b;
  if (b == "0") return a;
  if (a == b) return a;
  return "(" + a + " || " + b + ")";
}

std::string and_known(const std::string& a, const std::string& b);

// `c` as a truth value (Promela 0/1) when known: a number is true when nonzero.
std::string truth_value(const std::string& value, Type t) {
  if (t == Type::Num) return "(" + value + " != 0)";
  return value;
}

std::string not_value(const std::string& v) {
  if (v == "1") return "0";
  if (v == "0") return "1";
  return "!" + v;
}

std::string and_known(const std::string& a, const std::string& b) {
  if (a == "0" || b == "0") return "0";
  if (a == "1") return b;
  if (b == "1") return a;
  if (a == b) return a;
  return "(" + a + " && " + b + ")";
}

bool is_small_int(double d) {
  return std::isfinite(d) && d == std::floor(d) && d >= kShortMin && d <= kShortMax;
}

// Canonical text of a number: integral values as integers (as %d prints them in pan), others in the
// printer's shortest round-trip form.
std::string number_text(double d) {
  if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.0e15) {
    return std::to_string(static_cast<long long>(d));
  }
  return frontend::format_number(d);
}

// Python's float modulo (the sign follows the divisor), as the original tool computes `%`.
double floored_mod(double a, double b) {
  double r = std::fmod(a, b);
  if (r != 0.0 && ((b < 0.0) != (r < 0.0))) r += b;
  return r;
}

std::string escape_printf(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '%') {
      out += "%%";
    } else if (c == '"' || c == '\\') {
      out += '_';
    } else {
      out += c;
    }
  }
  return out;
}

std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    out += ok ? c : '_';
  }
  return out;
}

struct MotionPoint {
  const Stmt* stmt = nullptr;
  int id = 0;
  bool is_receive = false;
};

struct ProcInfo {
  std::string name;
  const Program* program = nullptr;
  std::map<std::string, VarInfo> vars;
  std::vector<MotionPoint> points;          // index id-1
  std::map<const Stmt*, int> point_id;
  int motion_count = 0;                     // ids 1..motion_count are motion statements
};

// Collects every statement of a program in order, including receive case bodies.
void walk(const Stmt* s, const std::function<void(const Stmt&)>& f) {
  if (s == nullptr) return;
  f(*s);
  switch (s->kind) {
    case StmtKind::Block:
      for (const auto& c : s->stmts) walk(c.get(), f);
      break;
    case StmtKind::If:
      walk(s->body.get(), f);
      walk(s->else_body.get(), f);
      break;
    case StmtKind::While:
      walk(s->body.get(), f);
      break;
    case StmtKind::Receive:
      for (const auto& c : s->cases) walk(c.body.get(), f);
      break;
    default:
      break;
  }
}

void walk_program(const Program& p, const std::function<void(const Stmt&)>& f) {
  for (const auto& s : p.body) walk(s.get(), f);
}

void collect_reads(const Expr& e, std::set<std::string>& out) {
  if (e.kind == ExprKind::Ident) out.insert(e.text);
  for (const auto& a : e.args) collect_reads(*a, out);
}

// The variable that an assignment writes: `x` for `x = ...` and for `x.f = ...`.
const Expr* target_base(const Expr* t) {
  while (t != nullptr && t->kind == ExprKind::Field && !t->args.empty()) t = t->args[0].get();
  return (t != nullptr && t->kind == ExprKind::Ident) ? t : nullptr;
}

bool is_bool_literal(const Expr& e) { return e.kind == ExprKind::Bool; }

class Emitter {
 public:
  Emitter(const SystemSpec& system, DataSemantics data, frontend::Diagnostics& diags)
      : system_(system), data_(data), diags_(diags) {}

  std::optional<std::string> run();

 private:
  // -------------------------------------------------------------- analysis
  bool index_processes();
  void collect_points_and_vars();
  void infer_types();
  void infer_relevance();
  void check_uses();

  CompiledExpr compile(std::size_t p, const Expr& e) const;
  CompiledExpr compile_logic(const Expr& e, const CompiledExpr& a, const CompiledExpr& b) const;
  std::string truth(const CompiledExpr& c) const;

  void error(std::size_t p, const Expr& e, const std::string& msg) {
    diags_.error(system_[p].program->file, e.range.begin, msg);
  }
  void error(std::size_t p, const Stmt& s, const std::string& msg) {
    diags_.error(system_[p].program->file, s.range.begin, msg);
  }
  // Requires `e` to be representable when known; reports an error otherwise.
  void require_representable(std::size_t p, const Expr& e, const char* where);

  // -------------------------------------------------------------- emission
  void emit_globals(std::ostringstream& out);
  void emit_process(std::ostringstream& out, std::size_t p);
  void emit_stmt(std::ostringstream& out, std::size_t p, const Stmt& s, int ind);
  void emit_seq(std::ostringstream& out, std::size_t p, const std::vector<const Stmt*>& ss, int ind);
  void emit_branch_guards(std::size_t p, const Expr& cond, std::string& gt, std::string& gf) const;
  void emit_scheduler(std::ostringstream& out);
  void emit_args(std::ostringstream& out, std::size_t p, const std::vector<frontend::ExprPtr>& args,
                 const std::string& ind);
  std::string assign_code(const VarInfo& v, const CompiledExpr& c) const;
  std::string payload_value(const CompiledExpr& c) const;

  int label_id(const std::string& l) {
    auto it = labels_.find(l);
    if (it != labels_.end()) return it->second;
    int id = static_cast<int>(labels_.size());
    labels_.emplace(l, id);
    return id;
  }

  const SystemSpec& system_;
  DataSemantics data_;
  frontend::Diagnostics& diags_;
  std::vector<ProcInfo> procs_;
  std::map<std::string, std::size_t> proc_index_;
  std::map<std::string, int> labels_;
  // (receiver, label) -> payload positions the receiver uses.
  std::map<std::pair<std::size_t, std::string>, std::set<std::size_t>> relevant_payload_;
  std::vector<std::size_t> arity_;  // per receiver channel: payload pairs
};

bool Emitter::index_processes() {
  bool ok = true;
  for (std::size_t i = 0; i < system_.size(); ++i) {
    ProcInfo info;
    info.name = system_[i].name;
    info.program = system_[i].program;
    if (info.program == nullptr) {
      diags_.error(nullptr, {}, "process '" + info.name + "' has no program");
      ok = false;
    } else if (!proc_index_.emplace(info.name, i).second) {
      diags_.error(info.program->file, {}, "duplicate process name '" + info.name + "'");
      ok = false;
    }
    procs_.push_back(std::move(info));
  }
  if (system_.size() > 250) {
    diags_.error(nullptr, {}, "the Promela encoding supports at most 250 processes");
    ok = false;
  }
  return ok;
}

void Emitter::collect_points_and_vars() {
  for (std::size_t p = 0; p < procs_.size(); ++p) {
    ProcInfo& pi = procs_[p];
    std::vector<const Stmt*> motions;
    std::vector<const Stmt*> receives;
    walk_program(*pi.program, [&](const Stmt& s) {
      if (s.kind == StmtKind::Motion) motions.push_back(&s);
      if (s.kind == StmtKind::Receive) receives.push_back(&s);
      if (s.kind == StmtKind::Assign) {
        if (const Expr* b = target_base(s.target.get())) pi.vars[b->text];
      }
      if (s.kind == StmtKind::Receive) {
        for (const auto& c : s.cases) {
          for (const auto& prm : c.params) pi.vars[prm];
        }
      }
    });
    int id = 1;
    for (const Stmt* s : motions) {
      pi.points.push_back({s, id, false});
      pi.point_id[s] = id++;
    }
    pi.motion_count = static_cast<int>(motions.size());
    for (const Stmt* s : receives) {
      pi.points.push_back({s, id, true});
      pi.point_id[s] = id++;
    }
    if (id - 1 > 250) {
      diags_.error(pi.program->file, {}, "the Promela encoding supports at most 250 motion points per process");
    }
    int n = 0;
    for (auto& [name, v] : pi.vars) v.pname = std::to_string(p) + "_" + std::to_string(n++) + "_" + sanitize(name);
  }
}

CompiledExpr Emitter::compile(std::size_t p, const Expr& e) const {
  CompiledExpr r;
  const ProcInfo& pi = procs_[p];
  auto unknown = [] { return CompiledExpr{}; };
  auto bad = [&](const Expr* at, const std::string& known) {
    CompiledExpr c;
    c.known = known;
    c.type = known == "0" ? Type::None : Type::Other;
    c.bad = known == "0" ? nullptr : at;
    return c;
  };
  switch (e.kind) {
    case ExprKind::Number:
      if (is_small_int(e.number)) {
        r.known = "1";
        r.value = number_text(e.number);
        r.type = Type::Num;
        return r;
      }
      return bad(&e, "1");
    case ExprKind::Bool:
      r.known = "1";
      r.value = e.boolean ? "1" : "0";
      r.type = Type::Bool;
      return r;
    case ExprKind::String:
      return bad(&e, "1");
    case ExprKind::Ident: {
      // Under the paper's abstraction no variable is tracked: motion arguments are known only when
      // they are constant expressions.
      if (data_ == DataSemantics::Abstract) return unknown();
      auto it = pi.vars.find(e.text);
      if (it == pi.vars.end() || !it->second.maybe_known) return unknown();
      const VarInfo& v = it->second;
      r.known = "k" + v.pname;
      r.value = "v" + v.pname;
      r.type = v.type;
      if (v.type == Type::Other) r.bad = &e;
      return r;
    }
    case ExprKind::Unary: {
      CompiledExpr a = compile(p, *e.args[0]);
      if (a.known == "0") return unknown();
      if (a.bad != nullptr) return a;
      r.known = a.known;
      if (e.unary_op == UnaryOp::Neg) {
        if (a.type != Type::Num) return bad(&e, a.known);
        r.value = "(-" + a.value + ")";
        r.type = Type::Num;
      } else {
        if (a.type != Type::Bool && a.type != Type::Num) return bad(&e, a.known);
        r.value = "(!" + a.value + ")";
        r.type = Type::Bool;
      }
      return r;
    }
    case ExprKind::Binary: {
      CompiledExpr a = compile(p, *e.args[0]);
      CompiledExpr b = compile(p, *e.args[1]);
      if (e.binary_op == BinaryOp::And || e.binary_op == BinaryOp::Or) return compile_logic(e, a, b);
      std::string k = and_known(a.known, b.known);
      if (k == "0") return unknown();
      if (a.bad != nullptr) return bad(a.bad, k);
      if (b.bad != nullptr) return bad(b.bad, k);
      r.known = k;
      const std::string op = frontend::spelling(e.binary_op);
      switch (e.binary_op) {
        case BinaryOp::Add:
        case BinaryOp::Sub:
        case BinaryOp::Mul:
          if (a.type != Type::Num || b.type != Type::Num) return bad(&e, k);
          r.value = "(" + a.value + " " + op + " " + b.value + ")";
          r.type = Type::Num;
          return r;
        case BinaryOp::Mod: {
          // Floored modulo, only by a nonzero integer constant (division by zero is not Promela's).
          const Expr& d = *e.args[1];
          if (a.type != Type::Num || d.kind != ExprKind::Number || !is_small_int(d.number) || d.number == 0) {
            return bad(&e, k);
          }
          r.value = "(((" + a.value + " % " + b.value + ") + " + b.value + ") % " + b.value + ")";
          r.type = Type::Num;
          return r;
        }
        case BinaryOp::Div:
        case BinaryOp::Pow:
          return bad(&e, k);
        case BinaryOp::Lt:
        case BinaryOp::Le:
        case BinaryOp::Gt:
        case BinaryOp::Ge:
          if (a.type != Type::Num || b.type != Type::Num) return bad(&e, k);
          r.value = "(" + a.value + " " + op + " " + b.value + ")";
          r.type = Type::Bool;
          return r;
        case BinaryOp::Eq:
        case BinaryOp::Ne:
          if (a.type != b.type || (a.type != Type::Num && a.type != Type::Bool)) return bad(&e, k);
          r.value = "(" + a.value + " " + op + " " + b.value + ")";
          r.type = Type::Bool;
          return r;
        case BinaryOp::And:
        case BinaryOp::Or:
          break;  // compile_logic
      }
      return bad(&e, k);
    }
    case ExprKind::Call:
    case ExprKind::Field: {
      std::string k = "1";
      for (const auto& a : e.args) k = and_known(k, compile(p, *a).known);
      if (k == "0") return unknown();
      return bad(&e, k);
    }
  }
  return unknown();
}

// `&&` and `||` are three-valued, as SEMANTICS' "a condition decided by tracked values takes only its
// branch" asks: `false && sensor > 0` is known false, `true || sensor > 0` known true.
CompiledExpr Emitter::compile_logic(const Expr& e, const CompiledExpr& a, const CompiledExpr& b) const {
  CompiledExpr r;
  for (const CompiledExpr* x : {&a, &b}) {
    if (x->known == "0") continue;
    if (x->bad != nullptr || (x->type != Type::Bool && x->type != Type::Num)) {
      r.known = or_known(a.known, b.known);
      r.type = Type::Other;
      r.bad = x->bad != nullptr ? x->bad : &e;
      return r;
    }
  }
  const std::string ta = a.known == "0" ? "0" : truth_value(a.value, a.type);
  const std::string tb = b.known == "0" ? "0" : truth_value(b.value, b.type);
  const bool is_and = e.binary_op == BinaryOp::And;
  // Known when both are known, or when one is known and decides (false for &&, true for ||).
  const std::string da = a.known == "0" ? "0" : and_known(a.known, is_and ? not_value(ta) : ta);
  const std::string db = b.known == "0" ? "0" : and_known(b.known, is_and ? not_value(tb) : tb);
  r.known = or_known(or_known(and_known(a.known, b.known), da), db);
  if (r.known == "0") return CompiledExpr{};
  r.type = Type::Bool;
  if (is_and) {
    // Unknown operands count as true: the value is only read when known.
    auto implied = [](const std::string& k, const std::string& t) -> std::string {
      if (k == "0") return "1";
      if (k == "1") return t;
      return "(!" + k + " || " + t + ")";
    };
    r.value = and_known(implied(a.known, ta), implied(b.known, tb));
  } else {
    r.value = or_known(and_known(a.known, ta), and_known(b.known, tb));
  }
  return r;
}

void Emitter::infer_types() {
  // Monotone fixpoint: maybe_known only turns on, types only join upwards.
  bool changed = true;
  while (changed) {
    changed = false;
    auto update = [&](VarInfo& v, const CompiledExpr& c) {
      if (c.known == "0") return;
      if (!v.maybe_known) {
        v.maybe_known = true;
        changed = true;
      }
      Type t = join(v.type, c.type);
      if (t != v.type) {
        v.type = t;
        changed = true;
      }
    };
    for (std::size_t p = 0; p < procs_.size(); ++p) {
      walk_program(*procs_[p].program, [&](const Stmt& s) {
        if (s.kind == StmtKind::Assign) {
          const Expr* b = target_base(s.target.get());
          if (b == nullptr) return;
          CompiledExpr c = compile(p, *s.value);
          if (s.target->kind != ExprKind::Ident && c.known != "0") c.type = Type::Other;
          update(procs_[p].vars[b->text], c);
        } else if (s.kind == StmtKind::Send) {
          auto it = proc_index_.find(s.name);
          if (it == proc_index_.end()) return;
          std::size_t q = it->second;
          // Every case of q for this label (any receive; the sender filter only narrows).
          walk_program(*procs_[q].program, [&](const Stmt& r) {
            if (r.kind != StmtKind::Receive) return;
            if (r.sender && *r.sender != procs_[p].name) return;
            for (const auto& c : r.cases) {
              if (c.message != s.message) continue;
              for (std::size_t j = 0; j < c.params.size() && j < s.args.size(); ++j) {
                update(procs_[q].vars[c.params[j]], compile(p, *s.args[j]));
              }
            }
          });
        }
      });
    }
  }
}

void Emitter::infer_relevance() {
  bool changed = true;
  auto mark_reads = [&](std::size_t p, const Expr& e) {
    std::set<std::string> reads;
    collect_reads(e, reads);
    for (const auto& name : reads) {
      auto it = procs_[p].vars.find(name);
      if (it != procs_[p].vars.end() && !it->second.relevant) {
        it->second.relevant = true;
        changed = true;
      }
    }
  };
  while (changed) {
    changed = false;
    for (std::size_t p = 0; p < procs_.size(); ++p) {
      walk_program(*procs_[p].program, [&](const Stmt& s) {
        switch (s.kind) {
          case StmtKind::If:
          case StmtKind::While:
            if (data_ == DataSemantics::Tracked) mark_reads(p, *s.cond);
            break;
          case StmtKind::Motion:
          case StmtKind::Receive:
            for (const auto& a : s.args) mark_reads(p, *a);
            if (s.kind == StmtKind::Receive) {
              for (const auto& c : s.cases) {
                for (std::size_t j = 0; j < c.params.size(); ++j) {
                  if (procs_[p].vars[c.params[j]].relevant) {
                    if (relevant_payload_[{p, c.message}].insert(j).second) changed = true;
                  }
                }
              }
            }
            break;
          case StmtKind::Assign: {
            const Expr* b = target_base(s.target.get());
            if (b != nullptr && procs_[p].vars[b->text].relevant) {
              mark_reads(p, *s.value);
              if (s.target->kind != ExprKind::Ident) mark_reads(p, *s.target);
            }
            break;
          }
          case StmtKind::Send: {
            auto it = proc_index_.find(s.name);
            if (it == proc_index_.end()) break;
            auto rp = relevant_payload_.find({it->second, s.message});
            if (rp == relevant_payload_.end()) break;
            for (std::size_t j : rp->second) {
              if (j < s.args.size()) mark_reads(p, *s.args[j]);
            }
            break;
          }
          default:
            break;
        }
      });
    }
  }
}

void Emitter::require_representable(std::size_t p, const Expr& e, const char* where) {
  CompiledExpr c = compile(p, e);
  if (c.known == "0") return;
  if (c.bad != nullptr || c.type == Type::Other) {
    const Expr& at = c.bad != nullptr ? *c.bad : e;
    error(p, at,
          std::string("the Promela encoding cannot represent '") + frontend::print_expr(at) + "' in " + where +
              " (it handles integers and booleans; this value can be known and the checker tracks it exactly)");
  }
}

// Constant folding of a motion argument to its flattened values (as the checker reports them).
bool fold_constant(const Expr& e, std::vector<double>& out) {
  switch (e.kind) {
    case ExprKind::Number:
      out.push_back(e.number);
      return true;
    case ExprKind::Bool:
      out.push_back(e.boolean ? 1.0 : 0.0);
      return true;
    case ExprKind::Unary: {
      std::vector<double> a;
      if (!fold_constant(*e.args[0], a) || a.size() != 1 || e.args[0]->kind == ExprKind::Bool) return false;
      if (e.unary_op != UnaryOp::Neg) return false;
      out.push_back(-a[0]);
      return true;
    }
    case ExprKind::Binary: {
      std::vector<double> a;
      std::vector<double> b;
      if (!fold_constant(*e.args[0], a) || !fold_constant(*e.args[1], b) || a.size() != 1 || b.size() != 1) {
        return false;
      }
      if (e.args[0]->kind == ExprKind::Bool || e.args[1]->kind == ExprKind::Bool) return false;
      double x = a[0];
      double y = b[0];
      switch (e.binary_op) {
        case BinaryOp::Add: out.push_back(x + y); return true;
        case BinaryOp::Sub: out.push_back(x - y); return true;
        case BinaryOp::Mul: out.push_back(x * y); return true;
        case BinaryOp::Div: out.push_back(x / y); return true;
        case BinaryOp::Mod: out.push_back(floored_mod(x, y)); return true;
        case BinaryOp::Pow: out.push_back(std::pow(x, y)); return true;
        default: return false;
      }
    }
    case ExprKind::Call: {
      std::vector<double> a;
      for (const auto& arg : e.args) {
        std::vector<double> v;
        if (!fold_constant(*arg, v) || v.size() != 1 || arg->kind == ExprKind::Bool) return false;
        a.push_back(v[0]);
      }
      const std::string& f = e.text;
      if (f == "Pnt" && a.size() == 3) {
        out.insert(out.end(), a.begin(), a.end());
        return true;
      }
      if (a.size() == 1) {
        if (f == "sin") { out.push_back(std::sin(a[0])); return true; }
        if (f == "cos") { out.push_back(std::cos(a[0])); return true; }
        if (f == "tan") { out.push_back(std::tan(a[0])); return true; }
        if (f == "abs") { out.push_back(std::fabs(a[0])); return true; }
        if (f == "sqrt") { out.push_back(std::sqrt(a[0])); return true; }
      }
      if (f == "atan2" && a.size() == 2) {
        out.push_back(std::atan2(a[0], a[1]));
        return true;
      }
      return false;
    }
    default:
      return false;
  }
}

void Emitter::check_uses() {
  for (std::size_t p = 0; p < procs_.size(); ++p) {
    walk_program(*procs_[p].program, [&](const Stmt& s) {
      switch (s.kind) {
        case StmtKind::If:
        case StmtKind::While:
          if (data_ == DataSemantics::Tracked && !is_bool_literal(*s.cond)) {
            require_representable(p, *s.cond, "a condition");
          }
          break;
        case StmtKind::Assign: {
          const Expr* b = target_base(s.target.get());
          if (b != nullptr && procs_[p].vars[b->text].relevant) {
            if (s.target->kind != ExprKind::Ident) {
              CompiledExpr c = compile(p, *s.value);
              if (c.known != "0") error(p, *s.target, "the Promela encoding cannot represent field assignments");
            } else {
              require_representable(p, *s.value, "an assignment");
            }
          }
          break;
        }
        case StmtKind::Send: {
          auto it = proc_index_.find(s.name);
          if (it == proc_index_.end()) {
            error(p, s, "send to unknown process '" + s.name + "'");
            break;
          }
          auto rp = relevant_payload_.find({it->second, s.message});
          if (rp == relevant_payload_.end()) break;
          for (std::size_t j : rp->second) {
            if (j < s.args.size()) require_representable(p, *s.args[j], "a message payload");
          }
          break;
        }
        case StmtKind::Motion:
        case StmtKind::Receive:
          for (const auto& a : s.args) {
            std::vector<double> folded;
            if (fold_constant(*a, folded)) continue;
            if (a->kind == ExprKind::Call && a->text == "Pnt" && a->args.size() == 3) {
              for (const auto& c : a->args) {
                std::vector<double> f;
                if (!fold_constant(*c, f)) require_representable(p, *c, "a motion argument");
              }
              continue;
            }
            require_representable(p, *a, "a motion argument");
          }
          break;
        default:
          break;
      }
    });
  }
}

std::string Emitter::truth(const CompiledExpr& c) const { return truth_value(c.value, c.type); }

void Emitter::emit_branch_guards(std::size_t p, const Expr& cond, std::string& gt, std::string& gf) const {
  if (is_bool_literal(cond)) {
    gt = cond.boolean ? "true" : "false";
    gf = cond.boolean ? "false" : "true";
    return;
  }
  if (data_ == DataSemantics::Abstract) {
    gt = gf = "true";
    return;
  }
  CompiledExpr c = compile(p, cond);
  if (c.known == "0") {
    gt = gf = "true";
    return;
  }
  std::string t = truth(c);
  if (c.known == "1") {
    gt = t;
    gf = "!" + t;
  } else {
    gt = "(!" + c.known + " || " + t + ")";
    gf = "(!" + c.known + " || !" + t + ")";
  }
}

std::string Emitter::payload_value(const CompiledExpr& c) const {
  if (c.known == "0") return "0";
  if (c.known == "1") return c.value;
  return "(" + c.known + " -> " + c.value + " : 0)";
}

std::string Emitter::assign_code(const VarInfo& v, const CompiledExpr& c) const {
  const std::string val = "v" + v.pname;
  const std::string kn = "k" + v.pname;
  if (c.known == "0") return "atomic { " + val + " = 0; " + kn + " = 0 }";
  std::string range = "assert(!" + c.known + " || (" + c.value + " >= -32768 && " + c.value + " <= 32767))";
  if (c.type == Type::Bool) range = "skip";
  return "atomic { " + range + "; " + val + " = " + payload_value(c) + "; " + kn + " = " + c.known + " }";
}

void Emitter::emit_globals(std::ostringstream& out) {
  const std::size_t n = procs_.size();
  out << "#define TERM " << kTerm << "\n";
  out << "byte at[" << n << "];    /* 0 running, 1.. motion point, TERM terminated */\n";
  out << "byte last[" << n << "];  /* motion point of the last round, 0 none */\n";
  for (std::size_t p = 0; p < n; ++p) {
    for (const auto& [name, v] : procs_[p].vars) {
      if (!v.relevant || !v.maybe_known) continue;
      out << (v.type == Type::Bool ? "bit" : "short") << " v" << v.pname << "; bit k" << v.pname << ";  /* "
          << procs_[p].name << "." << name << " */\n";
    }
  }
  // Channel arity per receiver.
  arity_.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    walk_program(*procs_[p].program, [&](const Stmt& s) {
      if (s.kind == StmtKind::Send) {
        auto it = proc_index_.find(s.name);
        if (it != proc_index_.end()) arity_[it->second] = std::max(arity_[it->second], s.args.size());
      } else if (s.kind == StmtKind::Receive) {
        for (const auto& c : s.cases) arity_[p] = std::max(arity_[p], c.params.size());
      }
    });
  }
  for (std::size_t p = 0; p < n; ++p) {
    out << "chan ch" << p << " = [0] of { byte, byte";
    for (std::size_t j = 0; j < arity_[p]; ++j) out << ", short, bit";
    out << " };  /* to " << procs_[p].name << ": sender, label, (value, known)* */\n";
  }
}

std::string indent(int n) { return std::string(static_cast<std::size_t>(n) * 2, ' '); }

void Emitter::emit_seq(std::ostringstream& out, std::size_t p, const std::vector<const Stmt*>& ss, int ind) {
  if (ss.empty()) {
    out << indent(ind) << "skip\n";
    return;
  }
  for (std::size_t i = 0; i < ss.size(); ++i) {
    emit_stmt(out, p, *ss[i], ind);
    if (i + 1 < ss.size()) out << indent(ind) << ";\n";
  }
}

std::vector<const Stmt*> as_seq(const Stmt* s) {
  std::vector<const Stmt*> v;
  if (s == nullptr) return v;
  if (s->kind == StmtKind::Block) {
    for (const auto& c : s->stmts) v.push_back(c.get());
  } else {
    v.push_back(s);
  }
  return v;
}

void Emitter::emit_stmt(std::ostringstream& out, std::size_t p, const Stmt& s, int ind) {
  const std::string in = indent(ind);
  const ProcInfo& pi = procs_[p];
  out << in << "/* " << s.range.begin.line << ":" << s.range.begin.col << " "
      << escape_printf(frontend::statement_summary(s)) << " */\n";
  switch (s.kind) {
    case StmtKind::Skip:
    case StmtKind::Print:
    case StmtKind::Checkpoint:  // a zero-time no-op, as in the checker
      out << in << "skip\n";
      return;
    case StmtKind::Assign: {
      const Expr* b = target_base(s.target.get());
      auto it = b != nullptr ? pi.vars.find(b->text) : pi.vars.end();
      if (it == pi.vars.end() || !it->second.relevant || !it->second.maybe_known) {
        out << in << "skip\n";
        return;
      }
      out << in << assign_code(it->second, compile(p, *s.value)) << "\n";
      return;
    }
    case StmtKind::Send: {
      std::size_t q = proc_index_.at(s.name);
      auto rp = relevant_payload_.find({q, s.message});
      std::string fields;
      std::string checks;
      for (std::size_t j = 0; j < arity_[q]; ++j) {
        bool used = rp != relevant_payload_.end() && rp->second.count(j) > 0 && j < s.args.size();
        if (!used) {
          fields += ", 0, 0";
          continue;
        }
        CompiledExpr c = compile(p, *s.args[j]);
        fields += ", " + payload_value(c) + ", " + c.known;
        if (c.known != "0" && c.type == Type::Num && s.args[j]->kind != ExprKind::Number &&
            s.args[j]->kind != ExprKind::Ident) {
          // The payload fields are shorts: a computed value out of range would be truncated.
          checks += (checks.empty() ? "" : "; ") + std::string("assert(!") + c.known + " || (" + c.value +
                    " >= -32768 && " + c.value + " <= 32767))";
        }
      }
      if (!checks.empty()) out << in << "atomic { " << checks << " };\n";
      out << in << "ch" << q << " ! " << p << ", " << label_id(s.message) << fields << "\n";
      return;
    }
    case StmtKind::Motion: {
      int id = pi.point_id.at(&s);
      out << in << "at[" << p << "] = " << id << ";\n" << in << "(at[" << p << "] == 0)\n";
      return;
    }
    case StmtKind::Receive: {
      int id = pi.point_id.at(&s);
      out << in << "at[" << p << "] = " << id << ";\n";
      if (s.cases.empty()) {
        out << in << "false\n";
        return;
      }
      std::string sender = "_";
      if (s.sender) {
        auto it = proc_index_.find(*s.sender);
        sender = std::to_string(it == proc_index_.end() ? kNoSender : static_cast<int>(it->second));
      }
      out << in << "if\n";
      for (const auto& c : s.cases) {
        out << in << ":: atomic { ch" << p << " ? " << sender << ", " << label_id(c.message);
        for (std::size_t j = 0; j < arity_[p]; ++j) {
          const VarInfo* v = nullptr;
          if (j < c.params.size()) {
            auto it = pi.vars.find(c.params[j]);
            if (it != pi.vars.end() && it->second.relevant && it->second.maybe_known) v = &it->second;
          }
          if (v != nullptr) {
            out << ", v" << v->pname << ", k" << v->pname;
          } else {
            out << ", _, _";
          }
        }
        out << " -> at[" << p << "] = 0 };\n";
        emit_seq(out, p, as_seq(c.body.get()), ind + 1);
      }
      out << in << "fi\n";
      return;
    }
    case StmtKind::If: {
      std::string gt;
      std::string gf;
      emit_branch_guards(p, *s.cond, gt, gf);
      out << in << "if\n" << in << ":: " << gt << " ->\n";
      emit_seq(out, p, as_seq(s.body.get()), ind + 1);
      out << in << ":: " << gf << " ->\n";
      emit_seq(out, p, as_seq(s.else_body.get()), ind + 1);
      out << in << "fi\n";
      return;
    }
    case StmtKind::While: {
      std::string gt;
      std::string gf;
      emit_branch_guards(p, *s.cond, gt, gf);
      out << in << "do\n" << in << ":: " << gt << " ->\n";
      emit_seq(out, p, as_seq(s.body.get()), ind + 1);
      if (gf != "false") out << in << ":: " << gf << " -> break\n";
      out << in << "od\n";
      return;
    }
    case StmtKind::Exit:
      out << in << "goto terminate\n";
      return;
    case StmtKind::Block:
      emit_seq(out, p, as_seq(&s), ind);
      return;
  }
}

void Emitter::emit_process(std::ostringstream& out, std::size_t p) {
  const ProcInfo& pi = procs_[p];
  out << "\n/* process " << pi.name << " (" << pi.program->file->path << ") */\n";
  out << "active proctype P" << p << "_" << sanitize(pi.name) << "() {\n";
  std::vector<const Stmt*> body;
  for (const auto& s : pi.program->body) body.push_back(s.get());
  emit_seq(out, p, body, 1);
  out << "  ;\nterminate:\n  at[" << p << "] = TERM\n}\n";
}

void Emitter::emit_args(std::ostringstream& out, std::size_t p, const std::vector<frontend::ExprPtr>& args,
                        const std::string& in) {
  if (args.empty()) return;
  std::vector<std::string> parts;  // Promela statements printing one flattened value each
  auto print_dynamic = [&](const Expr& e) {
    CompiledExpr c = compile(p, e);
    if (c.known == "0") {
      parts.push_back("printf(\"?\")");
    } else if (c.known == "1") {
      parts.push_back("printf(\"%d\", " + c.value + ")");
    } else {
      parts.push_back("if :: " + c.known + " -> printf(\"%d\", " + c.value + ") :: else -> printf(\"?\") fi");
    }
  };
  for (const auto& a : args) {
    std::vector<double> folded;
    if (fold_constant(*a, folded)) {
      for (double d : folded) parts.push_back("printf(\"" + escape_printf(number_text(d)) + "\")");
    } else if (a->kind == ExprKind::Call && a->text == "Pnt" && a->args.size() == 3) {
      for (const auto& c : a->args) {
        std::vector<double> f;
        if (fold_constant(*c, f) && f.size() == 1) {
          parts.push_back("printf(\"" + escape_printf(number_text(f[0])) + "\")");
        } else {
          print_dynamic(*c);
        }
      }
    } else {
      print_dynamic(*a);
    }
  }
  out << in << "printf(\"(\");\n";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out << in << "printf(\",\");\n";
    out << in << parts[i] << ";\n";
  }
  out << in << "printf(\")\");\n";
}

void Emitter::emit_scheduler(std::ostringstream& out) {
  const std::size_t n = procs_.size();
  out << "\n/* the round scheduler: maximal progress via timeout */\nactive proctype Sched() {\n";
  // Nothing can move and someone stands at a send (at == 0 only there when nothing can move): a
  // deadlock. Say so, then block: SPIN reports the state as an invalid end state.
  out << "end_rounds:\n  do\n  :: atomic { timeout && (false";
  for (std::size_t p = 0; p < n; ++p) out << " || at[" << p << "] == 0";
  out << ") -> printf(\"DEADLOCK\\n\") };\n     false\n";
  out << "  :: atomic { timeout";
  for (std::size_t p = 0; p < n; ++p) out << " && at[" << p << "] != 0";
  out << " && !(true";
  for (std::size_t p = 0; p < n; ++p) out << " && at[" << p << "] == TERM";
  out << ") ->\n";
  out << "       printf(\"COMBO\");\n";
  for (std::size_t p = 0; p < n; ++p) {
    const ProcInfo& pi = procs_[p];
    const std::string name = escape_printf(pi.name);
    auto loc = [](const Stmt* s) { return std::to_string(s->range.begin.line) + ":" + std::to_string(s->range.begin.col); };
    out << "       if\n";
    out << "       :: at[" << p << "] == TERM ->\n";
    out << "          if\n          :: last[" << p << "] == 0 -> printf(\" " << name << "=parked@none\")\n";
    for (const auto& mp : pi.points) {
      out << "          :: last[" << p << "] == " << mp.id << " -> printf(\" " << name << "=parked@" << loc(mp.stmt)
          << "\")\n";
    }
    out << "          fi\n";
    for (const auto& mp : pi.points) {
      out << "       :: at[" << p << "] == " << mp.id << " ->\n";
      out << "          printf(\" " << name << "=" << loc(mp.stmt) << ":" << escape_printf(mp.stmt->name) << "\");\n";
      emit_args(out, p, mp.stmt->args, "          ");
      out << "          skip\n";
    }
    out << "       fi;\n";
  }
  out << "       printf(\"\\n\");\n";
  for (std::size_t p = 0; p < n; ++p) {
    out << "       if :: at[" << p << "] != TERM -> last[" << p << "] = at[" << p << "] :: else fi;\n";
  }
  for (std::size_t p = 0; p < n; ++p) {
    if (procs_[p].motion_count == 0) continue;
    out << "       if :: at[" << p << "] <= " << procs_[p].motion_count << " -> at[" << p
        << "] = 0 :: else fi;\n";
  }
  out << "       skip\n     }\n  od\n}\n";
}

std::optional<std::string> Emitter::run() {
  const std::size_t errors_before = diags_.error_count();
  if (!index_processes()) return std::nullopt;
  collect_points_and_vars();
  infer_types();
  infer_relevance();
  check_uses();
  if (diags_.error_count() > errors_before) return std::nullopt;

  std::ostringstream out;
  std::ostringstream globals;
  emit_globals(globals);  // also fixes the channel arities that the processes use
  std::ostringstream body;
  for (std::size_t p = 0; p < procs_.size(); ++p) emit_process(body, p);
  if (labels_.size() > 250) {
    diags_.error(nullptr, {}, "the Promela encoding supports at most 250 distinct message labels");
    return std::nullopt;
  }
  out << "/* Generated by pgcd-mc --emit-promela: SEMANTICS.md section 3, data semantics "
      << (data_ == DataSemantics::Tracked ? "tracked" : "abstract") << ". */\n";
  out << "/* message labels:";
  for (const auto& [label, id] : labels_) out << " " << id << "=" << escape_printf(label);
  out << " */\n";
  out << globals.str() << body.str();
  emit_scheduler(out);
  return out.str();
}

}  // namespace

std::optional<std::string> emit_promela(const SystemSpec& system, DataSemantics data,
                                        frontend::Diagnostics& diags) {
  return Emitter(system, data, diags).run();
}

}  // namespace pgcd::checker
