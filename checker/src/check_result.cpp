#include "pgcd/checker/check_result.h"

#include "pgcd/frontend/printer.h"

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

const char* step_flags_text(const ComboEntry& e) {
  if (e.waiting) return " (waiting)";
  if (e.starts && !e.ends) return " (starts)";
  if (!e.starts && !e.ends) return " (continues)";
  if (!e.starts && e.ends) return " (ends)";
  return "";
}

std::string describe_args(const ComboEntry& e) {
  std::string out;
  std::size_t k = 0;
  auto values = [&](std::size_t n) {
    std::string v;
    for (std::size_t i = 0; i < n && k < e.args.size(); ++i, ++k) {
      if (i) v += ", ";
      v += e.args[k] ? frontend::format_number(*e.args[k]) : "?";
    }
    return v;
  };
  auto append = [&](const std::string& part) {
    if (part.empty()) return;
    if (!out.empty()) out += ", ";
    out += part;
  };
  for (const ArgFrame& f : e.arg_frames) {
    if (!f.process.empty() && f.process != e.process) {
      std::string shifted = "Pnt(";  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "..." + string
      shifted += values(f.width);
      shifted += ") from ";
      shifted += f.process;
      if (f.after_round) shifted += " before a round";
      append(shifted);
    } else {
      append(values(f.width));
    }
  }
  append(values(e.args.size() - k));  // entries without a frame record
  return out;
}

}  // namespace pgcd::checker
