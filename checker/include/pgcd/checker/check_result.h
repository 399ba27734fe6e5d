// What the communication check (SEMANTICS.md §4) returns. The CLI prints it as text or JSON; it holds
// no logic beyond formatting.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "pgcd/checker/check_options.h"

namespace pgcd::frontend {
struct Expr;
}

namespace pgcd::checker {

enum class Verdict { Ok, Deadlock, Zeno, Unknown };
const char* to_string(Verdict v);  // "ok", "deadlock", "zeno", "unknown"

// A position of a statement in a program file.
struct StmtLocation {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t col = 0;
  friend auto operator<=>(const StmtLocation&, const StmtLocation&) = default;
};

// Where a motion argument's coordinates are written (SEMANTICS §3; docs/model-language.md §5).
struct ArgFrame {
  std::uint32_t width = 1;  // its entries in ComboEntry::args: 3 for a known point, else 1
  // Empty: a scalar, or a `Pnt`/`Vec` written in the call, which is read in the motion parameter's frame.
  // Otherwise the process in whose root frame the coordinates are, at the start of the round: the
  // entry's own process for a point it holds, or the sender of a point received since the last round
  // from a process attached at another place (the shift between the two frames is the VCs' business).
  std::string process;
  // A point from another process received before an earlier round: both frames may have moved since the
  // send, so the VCs know it only when neither frame depends on the physical state.
  bool after_round = false;
  friend auto operator<=>(const ArgFrame&, const ArgFrame&) = default;
};

// One process's part in a time round.
struct ComboEntry {
  std::string process;
  std::optional<std::string> motion;  // nullopt: the process has terminated (parked)
  std::optional<std::string> label;   // the user's label of the motion/receive statement, if any
  StmtLocation loc;                   // the motion or receive statement; for parked entries, the
                                      // statement of the last motion (line 0 if it never moved)
  bool waiting = false;               // true: the waiting motion of a receive
  // SEMANTICS §3 "Durations": the motion starts in this step (its pre and the annotation apply) and
  // ends at its end (its post applies); in between it continues under its inv only. Both are true
  // with unit durations, for waiting motions (which run step by step) and for parked entries.
  bool starts = true;
  bool ends = true;
  std::vector<std::optional<double>> args;  // argument values; nullopt where not known statically
                                            // (points are flattened to their coordinates)
  std::vector<std::string> arg_texts;       // the argument expressions as written (canonical form)
  std::vector<ArgFrame> arg_frames;         // one per argument, in order
  friend auto operator<=>(const ComboEntry&, const ComboEntry&) = default;
};

// The argument values of an entry as text: "2, 0, Pnt(2.2, 0, 0) from C", "?" where not known.
std::string describe_args(const ComboEntry& e);

// How the entry's motion stands in its step: " (waiting)", " (starts)", " (continues)", " (ends)", or ""
// for a motion that starts and ends in it (every motion with unit durations).
const char* step_flags_text(const ComboEntry& e);

// One entry per process, in SystemSpec order.
using Combination = std::vector<ComboEntry>;

enum class StepKind : std::uint8_t { Local, Send, Receive, Exit, End, Round, Branch };
const char* to_string(StepKind k);  // "local", "send", "receive", "exit", "end", "round", "branch"

struct TraceStep {
  StepKind kind = StepKind::Local;
  std::string process;            // for Round: empty (all processes move); for rendezvous: the sender
  std::string partner;            // for Send: the receiver
  StmtLocation loc;
  std::string text;               // the statement, canonical one-line form
  std::string message;            // for Send: the message label
  Combination motions;            // for Round: the motions executed
  std::string time;               // the time at which the step happens ("0", "3", "0.3", "1/3")
};

struct Warning {
  // "idle-forever", "cycle-without-motion", "unreceivable-label", "unknown-sender", "receive-from-self",
  // "empty-receive", "state-widened", "incomplete", "not-exhaustive"
  std::string kind;
  std::string message;  // one line
  StmtLocation loc;     // line 0 when not tied to a statement
};

// One process in a reported state (the deadlocked state of a deadlock verdict).
struct ProcessStatus {
  std::string process;
  std::string status;  // "terminated", "send-blocked", "receiving", "in-motion"
  StmtLocation loc;    // the statement it stands at (for "terminated": its last motion, line 0 if none)
  std::string text;    // that statement, canonical one-line form
  std::string detail;  // one line: why it cannot move (e.g. "B has terminated")
};

struct CheckStats {
  std::uint64_t states = 0;
  std::uint64_t transitions = 0;
  std::uint64_t rounds = 0;          // round transitions explored
  double seconds = 0.0;
  std::uint64_t peak_memory_bytes = 0;
  double bytes_per_state = 0.0;      // per stored state: the visited set (bytes or hashes, their
                                     // index, hash table) and the parent links, at their allocated
                                     // capacities
  double states_per_second = 0.0;    // states stored / seconds
  std::string store;                 // the store the search ended with: flat, codes, tree or hashes
};

// The limit of CheckOptions that stopped an incomplete search, if one did.
enum class Limit { None, States, Memory, Time };

struct CheckResult {
  CheckOptions options;                    // what the check was asked to do
  Verdict verdict = Verdict::Unknown;
  std::string reason;                      // for Unknown: which limit was hit, with a hint
  Limit stopped_by = Limit::None;
  bool abstract_data_may_help = false;     // the reason suggests DataSemantics::Abstract
  CheckStats stats;
  std::vector<Combination> combinations;   // distinct, sorted
  std::vector<std::size_t> discovery_order;  // combinations[discovery_order[k]] is the k-th one the
                                             // breadth-first search met (a readable listing order)
  // Every branch outcome taken from a reachable state: (process, condition, value). The conditions are
  // the programs' own expression nodes (the AST the check was given).
  std::set<std::tuple<std::string, const frontend::Expr*, bool>> branches_taken;
  // Every receive that took a message in the zero-time phase in which its process arrived there, before
  // any round of its waiting motion: (process, the receive statement, the case's index). The path from
  // the previous motion point goes on through that case to the next one without a round.
  std::set<std::tuple<std::string, StmtLocation, std::uint32_t>> receives_before_round;
  bool timed = false;                      // some motion takes other than one time unit (durations)
  std::vector<TraceStep> trace;            // to the deadlock, or the stem of the Zeno lasso
  std::size_t lasso_start = 0;             // for Zeno: trace[lasso_start..] is the cycle
  std::vector<Warning> warnings;
  std::vector<ProcessStatus> final_state;  // for Deadlock: every process in the deadlocked state
  std::uint64_t deadlock_states = 0;       // reachable deadlocked states found (the trace shows one)
  bool complete = true;                    // false: a limit stopped the search before it was
                                           // exhaustive (the combination set may lack entries); a
                                           // deadlock or Zeno verdict found before it still holds
  bool exhaustive = true;                  // false with hash compaction (--hash-compact): states with
                                           // equal 64-bit hashes were merged, so an Ok verdict and the
                                           // combination set are probabilistic
  double omission_probability = 0.0;       // with hash compaction: an upper bound on the probability
                                           // that any reachable state was omitted (n^2 / 2^65 for n
                                           // states, assuming a uniform hash)
};

}  // namespace pgcd::checker
