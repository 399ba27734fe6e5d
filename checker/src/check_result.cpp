#include "pgcd/checker/check_result.h"

namespace pgcd::checker {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Ok: return "ok";
    case Verdict::Deadlock: return "deadlock";
    case Verdict::Zeno: return "zeno";
    case Verdict::Unknown: return "unknown";
  }
  return "unknown";
}

const char* to_string(StepKind k) {
  switch (k) {
    case StepKind::Local: return "local";
    case StepKind::Send: return "send";
    case StepKind::Receive: return "receive";
    case StepKind::Exit: return "exit";
    case StepKind::End: return "end";
    case StepKind::Round: return "round";
    case StepKind::Branch: return "branch";
  }
  return "local";
}

}  // namespace pgcd::checker
