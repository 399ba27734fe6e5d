// The system as the explorer runs it: every process's CFA with names resolved to indices (processes,
// message labels, variable slots) and expressions compiled against the slots.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cfa.h"
#include "data_analysis.h"
#include "exact_time.h"
#include "pgcd/checker/check_options.h"
#include "pgcd/checker/system.h"
#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"
#include "value.h"

namespace pgcd::checker {

inline constexpr int kAnySender = -1;
inline constexpr int kNoSender = -2;  // the filter names no process of the system: never matches

struct MCase {
  std::uint32_t message = 0;
  std::vector<int> param_slots;  // -1 for a parameter that is not tracked
  std::uint32_t target = kNoLoc;
};

struct MLoc {
  LocKind kind = LocKind::Local;
  std::uint32_t next = kNoLoc;
  std::uint32_t next_false = kNoLoc;

  int assign_slot = -1;  // Local: the slot assigned, -1 when none or untracked
  CExpr assign_value;    // Local: its new value (Unknown for field targets)

  CExpr cond;            // Branch
  bool nondet = false;   // Branch: --abstract-data and not a literal, so both branches

  int dest = -1;                // Send
  std::uint32_t message = 0;    // Send
  std::vector<CExpr> payload;   // Send

  int sender = kAnySender;    // Receive
  std::vector<MCase> cases;   // Receive

  std::vector<CExpr> motion_args;  // Motion; Receive (the waiting motion)

  // Motion: its duration (SEMANTICS §3), a constant, or computed per call from the arguments
  // `duration_params` (the motion declaration `timed` says how). A receive's waiting motion has none:
  // it runs for whatever step the others make.
  ExactTime duration = ExactTime::one();
  const frontend::MotionDecl* timed = nullptr;  // non-null: the duration reads these arguments
  std::vector<std::size_t> duration_params;
};

struct ProcessModel {
  std::string name;
  std::string place;  // ProcessSpec::place
  Cfa cfa;
  ProcessData data;
  std::vector<MLoc> locs;   // parallel to cfa.locs
  std::size_t slot_base = 0;  // the first of this process's slots in State::slots
  // The state encoding's view of each location (state.cpp), built by build_model from `data` and
  // `locs`: whether the last motion is written, whether it is a receive or a motion, and the range of
  // `live_slots` (the slots live there, in slot order) that are written.
  struct LocCode {
    enum : std::uint8_t { kLastLive = 1, kReceive = 2, kMotion = 4 };
    std::uint8_t flags = 0;
    std::uint32_t live_begin = 0, live_end = 0;
  };
  std::vector<LocCode> codes;             // parallel to locs
  std::vector<std::uint32_t> live_slots;  // the live slots of every location, back to back
  unsigned loc_bits = 0;                  // bits of a location in the encoding: bit_width(locs.size())
  const frontend::ModelInfo* info = nullptr;           // ProcessSpec::info, for timed durations
  const frontend::ResolvedProcess* resolved = nullptr;  // ProcessSpec::resolved
};

struct Model {
  std::vector<ProcessModel> procs;
  std::vector<std::string> messages;  // interned message labels
  std::size_t total_slots = 0;
  DataSemantics semantics = DataSemantics::Tracked;
  // Some motion takes other than one time unit: states carry the motions in progress and combination
  // entries their start and end flags. Without it every step is one round and nothing of that is stored.
  bool timed = false;
};

// Builds the model. Input errors that only show when processes are put together (a send to an
// unknown process, duplicate names, a program too large to encode) go to `diags` as errors and the
// model is not usable; questionable but legal programs (a label no receive of the destination can
// take, a sender filter naming no process) are warnings in `diags` and in `warnings`.
// Variables in `untracked` get no slot (data_analysis.h, bounded variables).
Model build_model(const SystemSpec& system, DataSemantics semantics, frontend::Diagnostics& diags,
                  std::vector<Warning>& warnings, const Untracked& untracked = {});

}  // namespace pgcd::checker
