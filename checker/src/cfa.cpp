#include "cfa.h"
#include "pgcd/frontend/internal_error.h"


#include "pgcd/frontend/printer.h"

namespace pgcd::checker {

using frontend::ExprKind;
using frontend::Stmt;
using frontend::StmtKind;

namespace {

class Builder {
 public:
  explicit Builder(Cfa& cfa) : cfa_(cfa) {}

  // Builds the locations of `s` and returns its entry; control leaves `s` to `next`.
  // Sequences are built back to front so that every location's successor is known when it is made.
  std::uint32_t build(const Stmt& s, std::uint32_t next) {
    switch (s.kind) {
      case StmtKind::Block: {
        for (auto it = s.stmts.rbegin(); it != s.stmts.rend(); ++it) next = build(**it, next);
        return next;
      }
      case StmtKind::Skip:
      case StmtKind::Print:
      case StmtKind::Checkpoint: {  // a zero-time no-op (SEMANTICS §2), shown in traces as written
        const auto id = make(s, LocKind::Local);
        loc(id).next = next;
        return id;
      }
      case StmtKind::Assign: {
        const auto id = make(s, LocKind::Local);
        loc(id).next = next;
        const frontend::Expr* t = s.target.get();
        while (t && t->kind == ExprKind::Field && !t->args.empty()) t = t->args[0].get();
        if (t && t->kind == ExprKind::Ident) {
          loc(id).assign_var = t->text;
          if (s.target->kind == ExprKind::Ident) loc(id).assign_value = s.value.get();
        }
        return id;
      }
      case StmtKind::Send: {
        const auto id = make(s, LocKind::Send);
        auto& l = loc(id);
        l.next = next;
        l.dest = s.name;
        l.message = s.message;
        for (const auto& a : s.args) l.payload.push_back(a.get());
        return id;
      }
      case StmtKind::Motion: {
        const auto id = make(s, LocKind::Motion);
        loc(id).next = next;
        set_motion(id, s);
        return id;
      }
      case StmtKind::Exit: return make(s, LocKind::Exit);
      case StmtKind::If: {
        const auto id = make(s, LocKind::Branch);
        loc(id).cond = s.cond.get();
        const auto t = s.body ? build(*s.body, next) : next;
        const auto f = s.else_body ? build(*s.else_body, next) : next;
        loc(id).next = t;
        loc(id).next_false = f;
        return id;
      }
      case StmtKind::While: {
        const auto id = make(s, LocKind::Branch);
        loc(id).cond = s.cond.get();
        const auto body = s.body ? build(*s.body, id) : id;
        loc(id).next = body;
        loc(id).next_false = next;
        return id;
      }
      case StmtKind::Receive: {
        const auto id = make(s, LocKind::Receive);
        loc(id).sender = s.sender;
        set_motion(id, s);
        for (const auto& c : s.cases) {
          CfaCase cc;
          cc.ast = &c;
          cc.message = c.message;
          cc.params = c.params;
          cc.target = c.body ? build(*c.body, next) : next;
          loc(id).cases.push_back(std::move(cc));
        }
        return id;
      }
    }
    internal_error("a statement kind the control-flow automaton does not know", __FILE__, __LINE__);
    return next;
  }

 private:
  CfaLoc& loc(std::uint32_t id) { return cfa_.locs[id]; }

  std::uint32_t make(const Stmt& s, LocKind kind) {
    CfaLoc l;
    l.kind = kind;
    l.stmt = &s;
    l.where = {cfa_.program->file ? cfa_.program->file->path : std::string(), s.range.begin.line,
               s.range.begin.col};
    l.text = frontend::statement_summary(s);
    l.label = s.label;
    cfa_.locs.push_back(std::move(l));
    return static_cast<std::uint32_t>(cfa_.locs.size() - 1);
  }

  void set_motion(std::uint32_t id, const Stmt& s) {
    auto& l = loc(id);
    l.motion = s.name;
    for (const auto& a : s.args) {
      l.motion_args.push_back(a.get());
      l.arg_texts.push_back(frontend::print_expr(*a));
    }
  }

  Cfa& cfa_;
};

}  // namespace

Cfa build_cfa(std::string process, const frontend::Program& program) {
  Cfa cfa;
  cfa.process = std::move(process);
  cfa.program = &program;

  CfaLoc end;
  end.kind = LocKind::End;
  end.where.file = program.file ? program.file->path : std::string();
  // Falling off the end happens after the last statement; point there (or at 1:1 when empty).
  end.where.line = 1;
  end.where.col = 1;
  if (!program.body.empty()) {
    end.where.line = program.body.back()->range.end.line;
    end.where.col = program.body.back()->range.end.col;
  }
  end.text = "end of program";
  cfa.locs.push_back(std::move(end));

  Builder b(cfa);
  std::uint32_t next = 0;  // the End location
  for (auto it = program.body.rbegin(); it != program.body.rend(); ++it) next = b.build(**it, next);
  cfa.entry = next;
  return cfa;
}

void collect_reads(const frontend::Expr& e, std::vector<std::string>& out) {
  if (e.kind == ExprKind::Ident) out.push_back(e.text);
  for (const auto& a : e.args) collect_reads(*a, out);
}

}  // namespace pgcd::checker
