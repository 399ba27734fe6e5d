#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include "monitor.h"
#include "motion_behaviour.h"
#include "pgcd/checker/motion_paths.h"
#include "pgcd/checker/semantics.h"
#include "pgcd/runtime/simulation.h"
#include "program_data.h"

namespace pgcd::runtime {

using checker::SemanticStep;
using checker::StepKind;
using geometry::StateValues;

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Completed: return "completed";
    case RunStatus::UntilReached: return "until-reached";
    case RunStatus::Violation: return "violation";
    case RunStatus::Deadlock: return "deadlock";
    case RunStatus::IdleForever: return "idle-forever";
    case RunStatus::Limit: return "limit";
    case RunStatus::ReplayEnded: return "replay-ended";
    case RunStatus::ReplayDiverged: return "replay-diverged";
    case RunStatus::InputError: return "input-error";
  }
  return "?";
}

namespace {

// Exact time as a fraction (SEMANTICS §3: durations add up without drift).
struct Time {
  std::int64_t num = 0, den = 1;
  double value() const { return static_cast<double>(num) / static_cast<double>(den); }
  std::string text() const {
    if (den == 1) return std::to_string(num);
    return std::to_string(num) + "/" + std::to_string(den);
  }
  Time plus(std::int64_t n, std::int64_t d) const {
    const std::int64_t g = std::gcd(den, d);
    Time t{num * (d / g) + n * (den / g), den / g * d};
    const std::int64_t h = std::gcd(t.num < 0 ? -t.num : t.num, t.den);
    if (h > 1) {
      t.num /= h;
      t.den /= h;
    }
    return t;
  }
};

std::string where(const checker::StmtLocation& loc) {
  if (loc.line == 0) return "";
  return loc.file + ":" + std::to_string(loc.line);
}

class Simulator {
 public:
  Simulator(const frontend::ModelInfo& info, const checker::SystemSpec& system, const SimulationOptions& opt,
            const SampleSink& sink)
      : info_(info), system_(system), opt_(opt), sink_(sink), monitor_(info, opt.eps) {
    if (opt.seed) rng_.seed(*opt.seed);
  }

  SimulationResult run() {
    semantics_ = checker::Semantics::build(system_, checker::DataSemantics{}, result_.diagnostics);
    if (!semantics_) return finish(RunStatus::InputError, "the programs cannot be run");
    for (const checker::ProcessSpec& p : system_) {
      stores_.emplace_back();
      data_.emplace_back(info_, p.program->file);
    }
    state_ = opt_.initial;
    std::vector<Finding> found;
    monitor_.invariants(state_, found);
    if (report(found)) return finish(RunStatus::Violation, "the initial state violates the model");
    checker::SystemState s = semantics_->initial();
    try {
      while (true) {
        std::uint64_t zero = 0;
        while (true) {
          std::vector<SemanticStep> steps = semantics_->zero_time_steps(s);
          if (steps.empty()) break;
          if (++zero > opt_.max_zero_time_steps)
            return finish(RunStatus::Limit, std::to_string(opt_.max_zero_time_steps) +
                                                " zero-time steps in a row without time passing (a zero-time cycle)");
          if (opt_.replay && replayed_ == opt_.replay->size()) return replay_end(s);
          const SemanticStep* chosen = opt_.replay ? replay_step(steps) : choose(steps);
          if (opt_.replay && !chosen) return finish(RunStatus::ReplayDiverged, divergence_);
          if (!chosen) return finish(RunStatus::InputError, "no zero-time step agrees with the programs' data");
          apply(*chosen);
          last_activity_ = now_;
          s = chosen->next;
        }
        if (semantics_->all_terminated(s)) {
          sample_now(s, true);
          if (stopped_) return finish(RunStatus::Violation, "the monitor found a violation");
          return finish(violations_seen_ ? RunStatus::Violation : RunStatus::Completed, "every process terminated");
        }
        if (opt_.replay) {
          if (replayed_ == opt_.replay->size()) return replay_end(s);
          const ReplayStep& want = (*opt_.replay)[replayed_];
          if (want.kind != "round") {
            return finish(RunStatus::ReplayDiverged, "step " + std::to_string(replayed_ + 1) + " of the trace (" + want.text +
                                                         ") is not possible here: no zero-time step is, time passes");
          }
          ++replayed_;
        }
        std::string error;
        const auto step = semantics_->time_step(s, &error);
        if (!step) {
          if (!error.empty()) return finish(RunStatus::InputError, error);
          result_.deadlocked = semantics_->processes(s);
          add_event(EventKind::Deadlock, "", "no step is possible and some process has not terminated", "");
          return finish(RunStatus::Deadlock, "deadlock at time " + now_.text());
        }
        if (opt_.until && now_.value() >= *opt_.until) return finish(RunStatus::UntilReached, "stopped at --until " + now_.text());
        if (++result_.time_steps > opt_.max_time_steps)
          return finish(RunStatus::Limit, std::to_string(opt_.max_time_steps) + " time steps (--max-steps)");
        const StateValues before = state_;
        if (!time_step(*step)) {
          if (input_error_) return finish(RunStatus::InputError, input_error_message_);
          if (until_reached_ && !stopped_) return finish(RunStatus::UntilReached, "stopped at --until " + time_text());
          return finish(RunStatus::Violation, "the monitor found a violation");
        }
        const bool only_waiting = std::all_of(step->step.motions.begin(), step->step.motions.end(),
                                              [](const checker::ComboEntry& e) { return !e.motion || e.waiting; });
        if (step->next == s && only_waiting && state_ == before) {
          add_event(EventKind::Deadlock, "", "every process left waits in a receive that nothing can serve", "");
          result_.deadlocked = semantics_->processes(s);
          return finish(violations_seen_ ? RunStatus::Violation : RunStatus::IdleForever,
                        "waiting forever since t=" + last_activity_.text() +
                            ": every process left waits in a receive that nothing can serve");
        }
        s = step->next;
      }
    } catch (const DataError& e) {
      result_.diagnostics.error(e.diagnostic.file, e.diagnostic.pos, e.diagnostic.message);
      return finish(RunStatus::InputError, "a program cannot go on");
    }
  }

 private:
  SimulationResult finish(RunStatus status, std::string message) {
    // --keep-going: a run that goes on after violations still ends as a violation (exit 1), also at --until.
    if ((status == RunStatus::Completed || status == RunStatus::UntilReached) && violations_seen_) status = RunStatus::Violation;
    result_.status = status;
    result_.message = std::move(message);
    result_.end_time = time_text();  // a violation between two step boundaries ends the run at its sample
    result_.final_state = state_;
    result_.undecided.assign(undecided_.begin(), undecided_.end());
    return std::move(result_);
  }

  void add_event(EventKind kind, const std::string& process, std::string what, std::string at) {
    result_.events.push_back(Event{kind, time_text(), t_, process, std::move(what), std::move(at)});
  }

  std::string time_text() const {
    if (t_ == now_.value()) return now_.text();
    std::ostringstream s;
    s.precision(6);
    s << t_;
    return s.str();
  }

  // Records the findings; true when the run must stop.
  bool report(const std::vector<Finding>& found) {
    for (const Finding& f : found) {
      const std::string key = f.check + "|" + f.message;
      if (!active_keys_.insert(key).second) continue;  // the same violation, still going on
      ++violations_seen_;
      result_.violations.push_back(Violation{time_text(), t_, f.check, f.components, f.message, state_});
      add_event(EventKind::Violation, f.components.empty() ? "" : f.components.front(), f.check + ": " + f.message, "");
      if (!opt_.keep_going) stopped_ = true;
    }
    return stopped_;
  }

  // --replay: the zero-time step that the trace takes next, if the concrete data allow it.
  const SemanticStep* replay_step(const std::vector<SemanticStep>& steps) {
    const ReplayStep& want = (*opt_.replay)[replayed_];
    const std::string where_text = "step " + std::to_string(replayed_ + 1) + " of the trace (" +
                                   (want.process.empty() ? "" : want.process + ": ") + want.text + ")";
    if (want.kind == "round") {
      divergence_ = where_text + " is not possible here: zero-time steps are enabled, so time cannot pass";
      return nullptr;
    }
    for (const SemanticStep& st : steps) {
      if (checker::to_string(st.step.kind) != want.kind || st.step.process != want.process || st.step.text != want.text ||
          st.step.loc.line != want.line || st.step.loc.col != want.col)
        continue;
      if (st.step.kind == StepKind::Branch && st.statement && st.statement->cond) {
        const std::size_t p = semantics_->process_index(st.step.process);
        const bool truth = data_[p].truth(*st.statement->cond, stores_[p], state_);
        if ((st.choice == 0) != truth) {
          divergence_ = where_text + " cannot be taken: with the concrete data the condition is " +
                        (truth ? "true" : "false") + " here (the verifier's trace chose a branch the data rule out)";
          return nullptr;
        }
      }
      ++replayed_;
      return &st;
    }
    std::string possible;
    for (const SemanticStep& st : steps) possible += (possible.empty() ? "" : "; ") + st.step.process + ": " + st.step.text;
    divergence_ = where_text + " is not possible here; possible: " + possible;
    return nullptr;
  }

  SimulationResult replay_end(const checker::SystemState& s) {
    if (semantics_->deadlocked(s)) {
      result_.deadlocked = semantics_->processes(s);
      add_event(EventKind::Deadlock, "", "no step is possible and some process has not terminated", "");
      return finish(RunStatus::Deadlock, "the trace's " + std::to_string(replayed_) + " steps end in the deadlock, at time " + now_.text());
    }
    if (semantics_->all_terminated(s)) return finish(RunStatus::Completed, "the trace ends with every process terminated");
    return finish(RunStatus::ReplayEnded, "every one of the trace's " + std::to_string(replayed_) + " steps was taken, at time " + now_.text());
  }

  // The first zero-time step (declaration order of its process) whose branch the data takes; with a
  // seed, one of them at random.
  const SemanticStep* choose(const std::vector<SemanticStep>& steps) {
    std::vector<const SemanticStep*> agreeing;
    for (const SemanticStep& st : steps) {
      if (st.step.kind == StepKind::Branch) {
        const std::size_t p = semantics_->process_index(st.step.process);
        if (!st.statement || !st.statement->cond) continue;
        const bool truth = data_[p].truth(*st.statement->cond, stores_[p], state_);
        if ((st.choice == 0) != truth) continue;
      }
      agreeing.push_back(&st);
    }
    if (agreeing.empty()) return nullptr;
    if (opt_.seed) {
      std::uniform_int_distribution<std::size_t> pick(0, agreeing.size() - 1);
      return agreeing[pick(rng_)];
    }
    return *std::min_element(agreeing.begin(), agreeing.end(), [&](const SemanticStep* a, const SemanticStep* b) {
      return semantics_->process_index(a->step.process) < semantics_->process_index(b->step.process);
    });
  }

  Eigen::Isometry3d root_of(const std::string& name) { return root_frame(info_, state_, name); }

  void apply(const SemanticStep& st) {
    const std::size_t p = semantics_->process_index(st.step.process);
    const std::string at = where(st.step.loc);
    switch (st.step.kind) {
      case StepKind::Local:
        if (st.statement && st.statement->kind == frontend::StmtKind::Assign) {
          DataValue v = data_[p].evaluate(*st.statement->value, stores_[p], state_);
          add_event(EventKind::Step, st.step.process, st.step.text + "  -> " + to_text(v), at);
          data_[p].assign(*st.statement->target, std::move(v), stores_[p]);
          return;
        }
        if (st.statement && st.statement->kind == frontend::StmtKind::Print) {
          std::string line;
          for (const frontend::ExprPtr& a : st.statement->args) {
            if (!line.empty()) line += " ";
            line += to_text(data_[p].evaluate(*a, stores_[p], state_));
          }
          add_event(EventKind::Print, st.step.process, line, at);
          return;
        }
        add_event(EventKind::Step, st.step.process, st.step.text, at);
        return;
      case StepKind::Branch:
        add_event(EventKind::Step, st.step.process, st.step.text, at);  // the text says which branch
        return;
      case StepKind::Send: {
        const std::size_t q = semantics_->process_index(st.step.partner);
        if (!st.statement || !st.partner_statement || q >= stores_.size() || st.choice >= st.partner_statement->cases.size()) {
          add_event(EventKind::Step, st.step.process, st.step.text, at);
          return;
        }
        // The payload in the sender's store, shifted into the receiver's root frame (SEMANTICS §3).
        const Eigen::Isometry3d shift = root_of(st.step.partner).inverse() * root_of(st.step.process);
        const frontend::ReceiveCase& c = st.partner_statement->cases[st.choice];
        std::string payload;
        for (std::size_t i = 0; i < st.statement->args.size(); ++i) {
          DataValue v = data_[p].evaluate(*st.statement->args[i], stores_[p], state_);
          if (v.kind == DataValue::Kind::Point) v.xyz = shift * v.xyz;
          if (v.kind == DataValue::Kind::Vector) v.xyz = shift.linear() * v.xyz;
          payload += (payload.empty() ? "" : ", ") + to_text(v);
          if (i < c.params.size()) stores_[q][c.params[i]] = std::move(v);
        }
        add_event(EventKind::Step, st.step.process,
                  st.step.text.substr(0, st.step.text.find(" -> ")) + ": " + st.step.partner + " receives " + st.step.message + "(" + payload + ")", at);
        return;
      }
      case StepKind::Exit:
      case StepKind::End:
        add_event(EventKind::Terminate, st.step.process, st.step.kind == StepKind::Exit ? st.step.text : "reaches the end of its program", at);
        return;
      case StepKind::Receive:
      case StepKind::Round:
        add_event(EventKind::Step, st.step.process, st.step.text, at);
        return;
    }
  }

  // The motion of `entry` starting now: its arguments from the program's data, its target, its duration.
  std::optional<ActiveMotion> start_motion(const checker::ComboEntry& entry) {
    const std::size_t p = semantics_->process_index(entry.process);
    if (!entry.motion || p >= system_.size()) return std::nullopt;
    std::vector<const frontend::Expr*> args;
    if (const auto st = checker::motion_statement(*system_[p].program, entry.loc)) args = st->args;
    std::string error;
    auto am = begin_motion(info_, entry.process, *entry.motion, args, entry.waiting, data_[p], stores_[p], state_,
                           now_.value(), opt_.eps, &error);
    if (!am) {
      if (!error.empty()) fail_input(error);
      return std::nullopt;
    }
    am->label = entry.label;
    return am;
  }

  void fail_input(std::string message) {
    input_error_ = true;
    input_error_message_ = std::move(message);
  }

  // The physical state at time t: each motion's modified variables where its behaviour has them at the
  // fraction of its duration elapsed.
  bool move_to(double t) {
    for (const auto& [name, m] : active_) {
      std::string error;
      if (!follow(info_, m, (t - m.t_start) / m.duration, state_, result_.diagnostics, &error)) {
        if (!input_error_) fail_input(error);
        return false;
      }
    }
    return true;
  }

  // Judges the shapes (and the invariants) of the current state; `phase_of` says where each motion stands.
  void judge_shapes(const std::map<std::string, MotionPhase>& phases) {
    std::map<std::string, std::pair<const ActiveMotion*, MotionPhase>> moving;
    for (const auto& [name, m] : active_) {
      const auto it = phases.find(name);
      moving[name] = {&m, it == phases.end() ? MotionPhase::During : it->second};
    }
    std::vector<Finding> found;
    monitor_.invariants(state_, found);
    monitor_.footprints(state_, moving, found, undecided_);
    report(found);
    ++result_.samples;
    if (sink_) sink_(t_, state_);
  }

  void sample_now(const checker::SystemState&, bool) {
    t_ = now_.value();
    judge_shapes({});
  }

  // One time step: motions start, the state moves sample by sample, motions end. False: stop.
  bool time_step(const SemanticStep& step) {
    t_ = now_.value();
    std::map<std::string, MotionPhase> phases;
    std::vector<Finding> found;
    for (const checker::ComboEntry& e : step.step.motions) {
      if (!e.motion) {
        active_.erase(e.process);  // parked: it stays where its last motion left it
        continue;
      }
      if (!e.starts && active_.count(e.process)) continue;
      auto m = start_motion(e);
      if (!m) {
        if (!input_error_) fail_input(e.process + ": the motion " + *e.motion + " cannot be started");
        return false;
      }
      // A waiting motion runs step by step (checker/check_result.h): it reaches its target at the step's end.
      if (m->waiting) m->duration = std::max(1e-12, static_cast<double>(step.length_num) / static_cast<double>(step.length_den));
      add_event(EventKind::MotionStart, e.process, m->text + (m->waiting ? " (waiting)" : ""), where(e.loc));
      monitor_.at_start(*m, state_, found);
      phases[e.process] = MotionPhase::Start;
      active_[e.process] = std::move(*m);
    }
    if (report(found)) return false;
    judge_shapes(phases);
    if (stopped_) return false;
    const Time end = now_.plus(step.length_num, step.length_den);
    const double t0 = now_.value(), t1 = end.value();
    for (std::uint64_t k = 1;; ++k) {
      double t = t0 + static_cast<double>(k) * opt_.dt;
      if (t >= t1 - 1e-12) break;
      // --until inside the step: the last sample is at that time, and the run stops there.
      const bool last = opt_.until && t >= *opt_.until;
      if (last) t = *opt_.until;
      t_ = t;
      if (!move_to(t)) return false;
      found.clear();
      for (const auto& [name, m] : active_) monitor_.during(m, state_, found);
      if (report(found)) return false;
      judge_shapes({});
      if (stopped_) return false;
      if (last) {
        until_reached_ = true;
        return false;
      }
    }
    now_ = end;
    t_ = t1;
    if (!move_to(t1)) return false;
    found.clear();
    std::map<std::string, MotionPhase> end_phases;
    std::vector<std::string> ended;
    for (const checker::ComboEntry& e : step.step.motions) {
      if (!e.motion || !active_.count(e.process)) continue;
      ActiveMotion& m = active_.at(e.process);
      if (e.ends) {
        monitor_.at_end(m, state_, found);
        end_phases[e.process] = MotionPhase::End;
        ended.push_back(e.process);
      } else {
        monitor_.during(m, state_, found);
      }
    }
    if (report(found)) return false;
    judge_shapes(end_phases);
    if (stopped_) return false;
    for (const std::string& p : ended) {
      if (!active_.at(p).waiting) last_activity_ = now_;
      add_event(EventKind::MotionEnd, p, active_.at(p).text + " ends", "");
      active_.erase(p);
    }
    return true;
  }

  const frontend::ModelInfo& info_;
  const checker::SystemSpec& system_;
  const SimulationOptions& opt_;
  const SampleSink& sink_;
  Monitor monitor_;
  std::unique_ptr<checker::Semantics> semantics_;
  std::vector<Store> stores_;
  std::vector<ProgramData> data_;
  StateValues state_;
  std::map<std::string, ActiveMotion> active_;
  Time now_;
  Time last_activity_;  // the last zero-time step or end of a motion that is not a receive's waiting one
  double t_ = 0;
  std::mt19937_64 rng_;
  SimulationResult result_;
  std::set<std::string> undecided_;
  std::set<std::string> active_keys_;
  std::uint64_t violations_seen_ = 0;
  bool stopped_ = false;
  bool until_reached_ = false;  // --until fell inside a step: the run stopped there
  std::size_t replayed_ = 0;  // --replay: the steps of the trace taken so far
  std::string divergence_;
  bool input_error_ = false;
  std::string input_error_message_;
};

}  // namespace

SimulationResult simulate(const frontend::ModelInfo& info, const checker::SystemSpec& system,
                          const SimulationOptions& options, const SampleSink& sink) {
  Simulator sim(info, system, options, sink);
  return sim.run();
}

}  // namespace pgcd::runtime
