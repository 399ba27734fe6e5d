#include "model.h"

#include <bit>
#include <map>
#include <unordered_map>

#include "pgcd/frontend/motion_duration.h"

#include "state.h"

namespace pgcd::checker {

namespace {

frontend::SourcePos pos_of(const CfaLoc& l) { return {l.where.line, l.where.col}; }

}  // namespace

Model build_model(const SystemSpec& system, DataSemantics semantics, frontend::Diagnostics& diags,
                  std::vector<Warning>& warnings, const Untracked& untracked) {
  Model m;
  m.semantics = semantics;

  std::unordered_map<std::string, int> index;
  for (std::size_t i = 0; i < system.size(); ++i) {
    const auto& ps = system[i];
    const auto file = ps.program ? ps.program->file : nullptr;
    if (!index.emplace(ps.name, static_cast<int>(i)).second) {
      diags.error(file, {}, "two processes are named '" + ps.name + "'");
    }
  }

  std::vector<Cfa> cfas;
  for (const auto& ps : system) cfas.push_back(build_cfa(ps.name, *ps.program));

  // Cross-process checks: destinations, sender filters, labels that no receive can take.
  for (std::size_t p = 0; p < cfas.size(); ++p) {
    const auto file = system[p].program->file;
    if (cfas[p].locs.size() >= kTerminated) {
      diags.error(file, {}, "program of process '" + cfas[p].process + "' has too many statements");
    }
    for (const auto& l : cfas[p].locs) {
      if (l.kind == LocKind::Receive && l.sender && !index.count(*l.sender)) {
        const std::string msg = "receive accepts only messages from '" + *l.sender +
                                "', which is not a process of the system: it can never take one";
        diags.warning(file, pos_of(l), msg);
        warnings.push_back({"unknown-sender", msg, l.where});
      }
      if (l.kind == LocKind::Receive && l.sender && *l.sender == cfas[p].process) {
        const std::string msg = "receive accepts only messages from '" + *l.sender +
                                "', the receiving process itself: it can never take one";
        diags.warning(file, pos_of(l), msg);
        warnings.push_back({"receive-from-self", msg, l.where});
      }
      if (l.kind == LocKind::Receive && l.cases.empty()) {
        const std::string msg = "receive has no cases: it can never take a message, so it runs its waiting motion '" +
                                l.motion + "' forever";
        diags.warning(file, pos_of(l), msg);
        warnings.push_back({"empty-receive", msg, l.where});
      }
      if (l.kind != LocKind::Send) continue;
      auto it = index.find(l.dest);
      if (it == index.end()) {
        diags.error(file, pos_of(l), "send to unknown process '" + l.dest + "'");
        continue;
      }
      const Cfa& q = cfas[static_cast<std::size_t>(it->second)];
      bool label_seen = false, takeable = false;
      for (const auto& rl : q.locs) {
        if (rl.kind != LocKind::Receive) continue;
        for (const auto& c : rl.cases) {
          if (c.message != l.message) continue;
          label_seen = true;
          if (!rl.sender || *rl.sender == cfas[p].process) takeable = true;
        }
      }
      if (!takeable) {
        const std::string msg =
            label_seen ? "no receive of '" + l.dest + "' accepts message '" + l.message + "' from '" +
                             cfas[p].process + "'"
                       : "no receive of '" + l.dest + "' has a case for message '" + l.message + "'";
        diags.warning(file, pos_of(l), msg);
        warnings.push_back({"unreceivable-label", msg, l.where});
      }
    }
  }
  if (diags.has_errors()) return m;

  // Durations (SEMANTICS §3): constant ones now; those that read arguments per call, whose arguments
  // must then be tracked.
  struct Timing {
    ExactTime constant = ExactTime::one();
    const frontend::MotionDecl* decl = nullptr;  // set when the duration reads arguments
    std::vector<std::size_t> params;
  };
  std::vector<std::map<std::uint32_t, Timing>> timings(cfas.size());
  TimingArgs timing_args(cfas.size());
  for (std::size_t p = 0; p < cfas.size(); ++p) {
    const ProcessSpec& ps = system[p];
    if (!ps.info || !ps.resolved || !ps.resolved->type) continue;
    for (std::uint32_t at = 0; at < cfas[p].locs.size(); ++at) {
      const CfaLoc& l = cfas[p].locs[at];
      if (l.kind != LocKind::Motion) continue;
      const auto it = ps.resolved->type->motions.find(l.motion);
      if (it == ps.resolved->type->motions.end()) continue;
      const frontend::MotionDuration d = frontend::motion_duration(*ps.info, *ps.resolved, *it->second);
      Timing t;
      if (d.constant) {
        const auto exact = exact_time_of(*d.constant);
        if (!exact || exact->is_zero()) {
          diags.error(system[p].program->file, pos_of(l),
                      "the duration of motion '" + l.motion + "' is not a positive number that exact time can hold (a fraction of 64-bit integers)");
          continue;
        }
        t.constant = *exact;
        if (t.constant == ExactTime::one()) continue;
      } else {
        t.decl = it->second;
        t.params = d.params_read;
        timing_args[p][at] = d.params_read;
      }
      m.timed = true;
      timings[p][at] = std::move(t);
    }
  }
  if (diags.has_errors()) return m;

  std::vector<ProcessData> data = analyse_data(cfas, semantics, untracked, timing_args);

  // A duration that reads an argument computed from untracked data cannot say when the motion ends.
  for (std::size_t p = 0; p < cfas.size(); ++p) {
    for (const auto& [at, t] : timings[p]) {
      if (!t.decl) continue;
      const CfaLoc& l = cfas[p].locs[at];
      for (const std::size_t i : t.params) {
        if (i >= l.motion_args.size()) continue;
        std::vector<std::string> reads;
        collect_reads(*l.motion_args[i], reads);
        for (const std::string& v : reads) {
          if (data[p].slot(v) >= 0) continue;
          diags.error(system[p].program->file, pos_of(l),
                      "the duration of motion '" + l.motion + "' reads its parameter '" + t.decl->params[i].name.text +
                          "', and its argument here reads '" + v +
                          "', which the checker does not track (a physical state, an input, a variable never "
                          "assigned or an untracked payload" +
                          (semantics == DataSemantics::Abstract ? std::string(", or any variable under the abstract data semantics")
                                                                : std::string()) +
                          "): a duration must be known");
        }
      }
    }
  }
  if (diags.has_errors()) return m;

  std::unordered_map<std::string, std::uint32_t> msg_ids;
  auto intern = [&](const std::string& s) {
    auto [it, fresh] = msg_ids.emplace(s, static_cast<std::uint32_t>(m.messages.size()));
    if (fresh) m.messages.push_back(s);
    return it->second;
  };

  for (std::size_t p = 0; p < cfas.size(); ++p) {
    ProcessModel pm;
    pm.name = cfas[p].process;
    pm.place = system[p].place;
    pm.data = std::move(data[p]);
    pm.slot_base = m.total_slots;
    pm.info = system[p].info;
    pm.resolved = system[p].resolved;
    m.total_slots += pm.data.slot_names.size();
    const ProcessData& d = pm.data;
    auto slot_of = [&d](const std::string& name) { return d.slot(name); };
    auto compile = [&](const frontend::Expr* e) {
      return e ? compile_expr(*e, slot_of) : CExpr{};
    };
    for (const auto& l : cfas[p].locs) {
      MLoc ml;
      ml.kind = l.kind;
      ml.next = l.next;
      ml.next_false = l.next_false;
      switch (l.kind) {
        case LocKind::Local:
          if (l.assign_var) {
            ml.assign_slot = d.slot(*l.assign_var);
            ml.assign_value = compile(l.assign_value);
          }
          break;
        case LocKind::Branch:
          ml.cond = compile(l.cond);
          ml.nondet = semantics == DataSemantics::Abstract && !is_bool_literal(*l.cond);
          break;
        case LocKind::Send:
          ml.dest = index.at(l.dest);
          ml.message = intern(l.message);
          for (const auto* a : l.payload) ml.payload.push_back(compile(a));
          break;
        case LocKind::Receive:
          if (l.sender) {
            auto it = index.find(*l.sender);
            ml.sender = it == index.end() ? kNoSender : it->second;
          }
          for (const auto& c : l.cases) {
            MCase mc;
            mc.message = intern(c.message);
            mc.target = c.target;
            for (const auto& prm : c.params) mc.param_slots.push_back(d.slot(prm));
            ml.cases.push_back(std::move(mc));
          }
          [[fallthrough]];
        case LocKind::Motion:
          for (const auto* a : l.motion_args) ml.motion_args.push_back(compile(a));
          break;
        default: break;
      }
      if (const auto t = timings[p].find(static_cast<std::uint32_t>(pm.locs.size())); t != timings[p].end()) {
        ml.duration = t->second.constant;
        ml.timed = t->second.decl;
        ml.duration_params = t->second.params;
      }
      pm.locs.push_back(std::move(ml));
    }
    pm.loc_bits = static_cast<unsigned>(std::bit_width(pm.locs.size()));
    for (std::size_t k = 0; k < pm.locs.size(); ++k) {
      ProcessModel::LocCode c;
      if (pm.data.last_live[k]) c.flags |= ProcessModel::LocCode::kLastLive;
      if (pm.locs[k].kind == LocKind::Receive) c.flags |= ProcessModel::LocCode::kReceive;
      if (pm.locs[k].kind == LocKind::Motion) c.flags |= ProcessModel::LocCode::kMotion;
      c.live_begin = static_cast<std::uint32_t>(pm.live_slots.size());
      for (std::size_t i = 0; i < pm.data.live[k].size(); ++i)
        if (pm.data.live[k][i]) pm.live_slots.push_back(static_cast<std::uint32_t>(i));
      c.live_end = static_cast<std::uint32_t>(pm.live_slots.size());
      pm.codes.push_back(c);
    }
    pm.cfa = std::move(cfas[p]);
    m.procs.push_back(std::move(pm));
  }
  return m;
}

}  // namespace pgcd::checker
