#include "pgcd/checker/semantics.h"

#include "combinations.h"
#include "model.h"
#include "state.h"
#include "trace.h"
#include "transitions.h"

namespace pgcd::checker {

struct Semantics::Impl {
  Model model;

  State decoded(const SystemState& s) const {
    State out;
    decode_state(model, s.bytes, out);
    return out;
  }
  SystemState encoded(const State& s) const {
    SystemState out;
    encode_state(model, s, out.bytes);
    return out;
  }
};

Semantics::Semantics(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Semantics::~Semantics() = default;

std::unique_ptr<Semantics> Semantics::build(const SystemSpec& system, DataSemantics data,
                                            frontend::Diagnostics& diags, std::vector<Warning>* warnings) {
  for (const auto& p : system) {
    if (!p.program) {
      diags.error(nullptr, {}, "process '" + p.name + "' has no program");
      return nullptr;
    }
  }
  std::vector<Warning> ignored;
  auto impl = std::make_unique<Impl>(Impl{build_model(system, data, diags, warnings ? *warnings : ignored)});
  if (diags.has_errors()) return nullptr;
  return std::unique_ptr<Semantics>(new Semantics(std::move(impl)));
}

std::size_t Semantics::process_count() const { return impl_->model.procs.size(); }
const std::string& Semantics::process_name(std::size_t p) const { return impl_->model.procs.at(p).name; }
std::size_t Semantics::process_index(const std::string& name) const {
  const auto& procs = impl_->model.procs;
  for (std::size_t p = 0; p < procs.size(); ++p)
    if (procs[p].name == name) return p;
  return procs.size();
}

bool Semantics::timed() const { return impl_->model.timed; }

SystemState Semantics::initial() const { return impl_->encoded(initial_state(impl_->model)); }

std::vector<SemanticStep> Semantics::zero_time_steps(const SystemState& s) const {
  const Model& m = impl_->model;
  const State before = impl_->decoded(s);
  std::vector<Successor> succs;
  checker::zero_time_steps(m, before, succs);
  std::vector<SemanticStep> out;
  out.reserve(succs.size());
  for (const Successor& sc : succs) {
    SemanticStep st;
    st.step = describe_step(m, before, sc.step);
    st.statement = m.procs[sc.step.proc].cfa.locs[before.loc[sc.step.proc]].stmt;
    if (sc.step.kind == StepKind::Send && sc.step.partner != kNoProcess)
      st.partner_statement = m.procs[sc.step.partner].cfa.locs[before.loc[sc.step.partner]].stmt;
    st.choice = sc.step.choice;
    st.next = impl_->encoded(sc.state);
    out.push_back(std::move(st));
  }
  return out;
}

std::optional<SemanticStep> Semantics::time_step(const SystemState& s, std::string* error) const {
  const Model& m = impl_->model;
  const State before = impl_->decoded(s);
  std::vector<Successor> succs;
  checker::zero_time_steps(m, before, succs);
  if (!succs.empty() || !round_ready(m, before)) return std::nullopt;  // maximal progress
  const RoundPlan plan = plan_round(m, before);
  if (!plan.error.empty()) {
    if (error) *error = plan.error;
    return std::nullopt;
  }
  SemanticStep st;
  st.step = describe_step(m, before, Step{StepKind::Round, kNoProcess, kNoProcess, 0});
  st.step.motions = make_combination(m, before, plan);
  st.length_num = plan.length.num;
  st.length_den = plan.length.den;
  st.next = impl_->encoded(round_successor(m, before, plan));
  return st;
}

bool Semantics::all_terminated(const SystemState& s) const { return checker::all_terminated(impl_->decoded(s)); }

bool Semantics::deadlocked(const SystemState& s) const {
  const Model& m = impl_->model;
  const State st = impl_->decoded(s);
  if (checker::all_terminated(st)) return false;
  std::vector<Successor> succs;
  checker::zero_time_steps(m, st, succs);
  return succs.empty() && !round_ready(m, st);
}

std::vector<ProcessStatus> Semantics::processes(const SystemState& s) const {
  return describe_state(impl_->model, impl_->decoded(s));
}

}  // namespace pgcd::checker
