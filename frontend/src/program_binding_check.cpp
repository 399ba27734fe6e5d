#include "program_binding_check.h"

#include <map>
#include <string>

namespace pgcd::frontend {

namespace {

// Program identifier -> what it denotes ("the state variable 'x' of process 'C'"), for every process:
// a program may not write another process's variables either.
struct Physical {
  std::string what;     // "the state variable 'x' of process 'C'"
  std::string changer;  // who changes it instead of the program
};

std::map<std::string, Physical> physical_names(const ModelInfo& info) {
  std::map<std::string, Physical> names;
  for (const ResolvedProcess& p : info.processes) {
    const std::string& process = p.decl->name.text;
    for (const StateDecl* s : p.type->states) {
      names.emplace(process + "_" + s->name.text, Physical{"the state variable '" + s->name.text + "' of process '" + process + "'",
                                                          "only motion primitives change it"});
    }
    for (const Name* i : p.type->inputs) {
      names.emplace(process + "_" + i->text, Physical{"the input '" + i->text + "' of process '" + process + "'",
                                                     "the process's environment sets it"});
    }
  }
  return names;
}

class BindingChecker {
 public:
  BindingChecker(const std::map<std::string, Physical>& names, const SourceFilePtr& file, Diagnostics& diags)
      : names_(names), file_(file), diags_(diags) {}

  bool ok() const { return ok_; }

  void stmts(const std::vector<StmtPtr>& list) {
    for (const StmtPtr& s : list) stmt(*s);
  }

  void stmt(const Stmt& s) {
    if (s.kind == StmtKind::Assign) {
      // `P_x = e` and `P_x.f = e` both write P_x.
      const Expr* target = s.target.get();
      while (target->kind == ExprKind::Field) target = target->args[0].get();
      if (target->kind == ExprKind::Ident) {
        report(target->text, target->range.begin, "a program cannot assign it");
      }
    }
    for (const ReceiveCase& c : s.cases) {
      for (const std::string& param : c.params) {
        report(param, c.range.begin, "a receive case cannot bind it to a payload");
      }
      stmt(*c.body);
    }
    if (s.body) stmt(*s.body);
    if (s.else_body) stmt(*s.else_body);
    stmts(s.stmts);
  }

 private:
  void report(const std::string& name, SourcePos pos, const std::string& why) {
    const auto it = names_.find(name);
    if (it == names_.end()) return;
    diags_.error(file_, pos, "'" + name + "' names " + it->second.what + "; " + why + " (" + it->second.changer + ")");
    ok_ = false;
  }

  const std::map<std::string, Physical>& names_;
  const SourceFilePtr& file_;
  Diagnostics& diags_;
  bool ok_ = true;
};

}  // namespace

bool check_program_bindings(const ModelInfo& info, Diagnostics& diags) {
  const std::map<std::string, Physical> names = physical_names(info);
  bool ok = true;
  for (const ResolvedProcess& p : info.processes) {
    if (!p.program) continue;
    BindingChecker checker(names, p.program->file, diags);
    checker.stmts(p.program->body);
    ok = checker.ok() && ok;
  }
  return ok;
}

}  // namespace pgcd::frontend
