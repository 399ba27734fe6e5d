// The commands of pgcd-mc. Each loads its inputs, calls the library, and prints the result; the only
// decisions made here are exit codes and output formats.
#include "pgcd/cli/run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "collisions_report.h"
#include "inputs.h"
#include "json_report.h"
#include "options.h"
#include "pgcd/checker/check.h"
#include "pgcd/checker/promela.h"
#include "pgcd/frontend/parser.h"
#include "pgcd/frontend/printer.h"
#include "pgcd/geometry/collisions.h"
#include "pgcd/geometry/model_state.h"
#include "pgcd/geometry/show.h"
#include "text_report.h"

namespace pgcd::cli {

namespace {

int usage_error(std::ostream& err, const std::string& message) {
  err << "pgcd-mc: " << message << "\n" << "try 'pgcd-mc --help'\n";
  return kExitInputError;
}

int run_parse(const Options& o, std::ostream& out, std::ostream& err) {
  int status = kExitOk;
  for (const auto& path : o.inputs) {
    std::string why;
    auto file = frontend::read_source_file(path, &why);
    if (!file) return usage_error(err, "cannot read '" + path + "': " + why);
    frontend::Diagnostics diags;
    auto program = frontend::parse_program(file, diags);
    diags.print(err);
    if (!program) {
      status = kExitInputError;
      continue;
    }
    if (o.inputs.size() > 1) out << "# " << path << "\n";
    out << frontend::print_program(*program);
  }
  return status;
}

checker::CheckOptions communication_options(const Options& o, bool err_is_terminal) {
  checker::CheckOptions co = o.check;
  // Progress goes to stderr also when it is not a terminal (a log, CI), less often.
  co.progress = !o.quiet;
  co.progress_interval_seconds = err_is_terminal ? 1.0 : 5.0;
  return co;
}

// A single argument that is not NAME=FILE is a model file (docs/model-language.md).
bool is_model_form(const Options& o) { return o.inputs.size() == 1 && !split_binding(o.inputs[0]); }

// Runs the communication check on a loaded system. Returns the exit code when the inputs were not usable
// (diagnostics printed, and the JSON error object with --json); otherwise nullopt and the result in `r`.
std::optional<int> communicate(const Options& o, LoadStatus st, const std::string& error, const checker::SystemSpec& system,
                               frontend::Diagnostics& diags, checker::CheckResult& r, std::ostream& out,
                               std::ostream& err, bool err_is_terminal) {
  if (st == LoadStatus::UsageError) return usage_error(err, error);
  if (st == LoadStatus::ParseError) {
    diags.print(err);
    if (o.json) out << json_input_error("syntax errors", diags) << "\n";
    return kExitInputError;
  }
  r = checker::check_communication(system, communication_options(o, err_is_terminal), diags);
  diags.print(err);
  if (diags.has_errors()) {
    if (o.json) out << json_input_error("input errors", diags) << "\n";
    return kExitInputError;
  }
  return std::nullopt;
}

int run_deadlock(const Options& o, std::ostream& out, std::ostream& err, bool err_is_terminal) {
  LoadedSystem loaded;
  LoadedModel model;
  frontend::Diagnostics diags;
  std::string error;
  const LoadStatus st = is_model_form(o) ? load_model_system(o.inputs[0], model, diags, error)
                                         : load_system(o.inputs, loaded, diags, error);
  if (is_model_form(o)) loaded.system = model.system;
  checker::CheckResult r;
  if (const auto failed = communicate(o, st, error, loaded.system, diags, r, out, err, err_is_terminal)) return *failed;
  if (o.json) out << json_report(r) << "\n";
  else print_text_report(r, out);
  switch (r.verdict) {
    case checker::Verdict::Ok: return kExitOk;
    case checker::Verdict::Deadlock:
    case checker::Verdict::Zeno: return kExitViolation;
    case checker::Verdict::Unknown: break;
  }
  return kExitUnknown;
}

// The communication check first (a deadlock or an incomplete search stops it), then every VC.
int run_collisions(const Options& o, std::ostream& out, std::ostream& err, bool err_is_terminal) {
  LoadedModel model;
  frontend::Diagnostics diags;
  std::string error;
  const LoadStatus st = load_model_system(o.inputs[0], model, diags, error);
  checker::CheckResult r;
  if (const auto failed = communicate(o, st, error, model.system, diags, r, out, err, err_is_terminal)) return *failed;
  if (r.verdict != checker::Verdict::Ok || !r.complete) {
    // No VC is meaningful without the complete set of combinations.
    if (o.json) out << json_report(r) << "\n";
    else print_text_report(r, out);
    err << "pgcd-mc: the VCs were not checked: the communication check "
        << (r.verdict == checker::Verdict::Ok ? "was not exhaustive" : std::string("found: ") + checker::to_string(r.verdict))
        << "\n";
    return r.verdict == checker::Verdict::Deadlock || r.verdict == checker::Verdict::Zeno ? kExitViolation : kExitUnknown;
  }
  geometry::DischargeOptions dopt = o.discharge;
  // --time-limit bounds the whole run: the VCs get what the communication check left.
  if (o.check.time_limit_seconds > 0)
    dopt.time_limit_seconds = std::max(1e-3, o.check.time_limit_seconds - r.stats.seconds);
  if (!o.quiet) {
    // Progress on stderr: every VC that takes a while, and a count every two seconds (calls are serialised).
    auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    dopt.on_done = [&err, last](const geometry::Vc& vc, const geometry::VcResult& res, std::size_t done, std::size_t total) {
      const auto now = std::chrono::steady_clock::now();
      if (res.seconds >= 1.0) {
        err << "pgcd-mc: [" << done << "/" << total << "] " << geometry::to_string(res.verdict) << " after "
            << static_cast<int>(res.seconds) << " s: " << vc.id << "\n";
        *last = now;
      } else if (now - *last >= std::chrono::seconds(2)) {
        err << "pgcd-mc: [" << done << "/" << total << "] VCs decided\n";
        *last = now;
      }
    };
  }
  geometry::CollisionReport report = geometry::check_collisions(*model.info, r, dopt);
  if (o.smt2_dir && !geometry::write_smt2(report, *o.smt2_dir, &error)) {
    err << "pgcd-mc: --emit-smt2: " << error << "\n";
    return kExitInputError;
  }
  if (o.svg_dir) {
    const int n = geometry::write_svgs(report, *o.svg_dir, o.svg_all, &error);
    if (n < 0) {
      err << "pgcd-mc: --svg: " << error << "\n";
      return kExitInputError;
    }
    if (!o.quiet) err << "pgcd-mc: wrote " << n << " picture" << (n == 1 ? "" : "s") << " to " << *o.svg_dir << "\n";
  }
  if (o.json) out << collisions_json(r, report) << "\n";
  else print_collisions_text(r, report, out);
  if (report.summary.refuted > 0) return kExitViolation;
  if (report.summary.unknown > 0) return kExitUnknown;
  return kExitOk;
}

int run_emit_promela(const Options& o, std::ostream& out, std::ostream& err) {
  LoadedSystem loaded;
  frontend::Diagnostics diags;
  std::string error;
  const LoadStatus st = load_system(o.inputs, loaded, diags, error);
  if (st == LoadStatus::UsageError) return usage_error(err, error);
  if (st == LoadStatus::ParseError) {
    diags.print(err);
    return kExitInputError;
  }
  const auto model = checker::emit_promela(loaded.system, o.check.data, diags);
  diags.print(err);
  if (!model) return kExitInputError;
  out << *model;
  return kExitOk;
}

int run_show(const Options& o, std::ostream& out, std::ostream& err) {
  LoadedModel model;
  frontend::Diagnostics diags;
  std::string error;
  const LoadStatus st = load_model_system(o.inputs[0], model, diags, error);
  if (st == LoadStatus::UsageError) return usage_error(err, error);
  diags.print(err);
  if (st == LoadStatus::ParseError) return kExitInputError;
  frontend::Diagnostic why;
  std::optional<geometry::StateValues> state = geometry::initial_state(*model.info, &why);
  if (!state) {
    err << frontend::format_diagnostic(why);
    return kExitInputError;
  }
  for (const std::string& assignment : o.state) {
    if (!geometry::apply_assignment(*model.info, assignment, *state, &error)) return usage_error(err, "--state: " + error);
  }
  out << geometry::show_model(*model.info, *state);
  return kExitOk;
}

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool err_is_terminal) {
  std::string error;
  const auto opts = parse_options(args, error);
  if (!opts) return usage_error(err, error);
  const Options& o = *opts;
  switch (o.command) {
    case Command::Help: out << help_text(); return kExitOk;
    case Command::Version: out << "pgcd-mc " << PGCD_VERSION << "\n"; return kExitOk;
    case Command::Parse: return run_parse(o, out, err);
    case Command::Deadlock: return run_deadlock(o, out, err, err_is_terminal);
    case Command::EmitPromela: return run_emit_promela(o, out, err);
    case Command::Show: return run_show(o, out, err);
    case Command::Collisions: return run_collisions(o, out, err, err_is_terminal);
    case Command::None:
      for (const auto& a : o.inputs)
        if (split_binding(a)) return usage_error(err, "no command given (did you mean --deadlock?)");
      return usage_error(err, "no command given (did you mean --collisions or --deadlock?)");
  }
  return kExitInputError;
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return run(args, std::cout, std::cerr, isatty(STDERR_FILENO) != 0);
  } catch (const std::bad_alloc&) {
    std::cerr << "pgcd-mc: out of memory (try a smaller --max-memory or --max-states)\n";
    return kExitUnknown;
  } catch (const std::exception& e) {
    // A broken invariant (PGCD_CHECK) or an unexpected failure: never a verdict.
    std::cerr << "pgcd-mc: internal error: " << e.what() << "\n"
              << "pgcd-mc: this is a bug of pgcd-mc, not of the input; no verdict was reached\n";
    return kExitInternalError;
  }
}

}  // namespace pgcd::cli
