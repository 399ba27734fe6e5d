#include "spin_runner.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "pgcd/frontend/printer.h"

extern char** environ;

namespace pgcd::differential {
namespace {

namespace fs = std::filesystem;

// Runs `command` with sh in `dir`, stdout and stderr to `log`; returns the exit status (-1 on spawn
// failure). posix_spawn rather than std::system: cases run on several threads.
int run_shell(const std::string& dir, const std::string& command, const std::string& log) {
  const std::string full = "cd '" + dir + "' && exec > '" + log + "' 2>&1 && " + command;
  const char* argv[] = {"sh", "-c", full.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tail(const std::string& s, std::size_t n = 3000) {
  return s.size() <= n ? s : "..." + s.substr(s.size() - n);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string make_temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "pgcd-spin-XXXXXX").string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) return {};
  return std::string(buf.data());
}

// Reads the number after `key` on the first line that contains it.
bool find_number(const std::string& text, const std::string& key, std::uint64_t* out) {
  auto pos = text.find(key);
  if (pos == std::string::npos) return false;
  pos += key.size();
  while (pos < text.size() && text[pos] == ' ') ++pos;
  std::uint64_t v = 0;
  bool any = false;
  while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
    v = v * 10 + static_cast<std::uint64_t>(text[pos] - '0');
    ++pos;
    any = true;
  }
  if (any) *out = v;
  return any;
}

// The C compiler: the option, else clang (it compiles pan.c at -O0 about 1.5x faster than gcc here),
// else gcc. Probed once.
std::string compiler(const SpinOptions& options) {
  if (!options.cc.empty()) return options.cc;
  static std::once_flag once;
  static std::string chosen = "gcc";
  std::call_once(once, [] {
    std::string dir = make_temp_dir();
    if (!dir.empty() && run_shell(dir, "clang --version", "probe.log") == 0) chosen = "clang";
    std::error_code ec;
    fs::remove_all(dir, ec);
  });
  return chosen;
}

struct PanRun {
  bool ok = false;
  std::string error;
  std::string out;  // pan's output
  std::uint64_t errors = 0;
  std::uint64_t states = 0;
  double spin_seconds = 0.0;
  double cc_seconds = 0.0;
  double pan_seconds = 0.0;
  std::string work_dir;
};

// spin -a, cc, pan (with a depth retry) in a fresh directory. Fails when pan did not complete or when
// the model's range assertions fail.
PanRun run_pipeline(const std::string& promela, const SpinOptions& options) {
  PanRun r;
  const std::string dir = make_temp_dir();
  if (dir.empty()) {
    r.error = "cannot create a temporary directory";
    return r;
  }
  struct Cleanup {
    std::string dir;
    bool keep;
    ~Cleanup() {
      std::error_code ec;
      if (!keep) fs::remove_all(dir, ec);
    }
  } cleanup{dir, options.keep_files};
  if (options.keep_files) r.work_dir = dir;
  {
    std::ofstream out(dir + "/model.pml");
    out << promela;
    if (!out) {
      r.error = "cannot write " + dir + "/model.pml";
      return r;
    }
  }
  const std::string limit = "timeout " + std::to_string(options.time_limit_seconds) + " ";

  auto t0 = std::chrono::steady_clock::now();
  int rc = run_shell(dir, limit + options.spin + " -a model.pml", "spin.log");
  r.spin_seconds = seconds_since(t0);
  if (rc != 0 || !fs::exists(dir + "/pan.c")) {
    r.error = "spin -a failed (exit " + std::to_string(rc) + "):\n" + tail(read_all(dir + "/spin.log"));
    return r;
  }

  t0 = std::chrono::steady_clock::now();
  rc = run_shell(dir, limit + compiler(options) + " " + options.cflags + " -o pan pan.c", "cc.log");
  r.cc_seconds = seconds_since(t0);
  if (rc != 0) {
    r.error = "compiling pan.c failed (exit " + std::to_string(rc) + "):\n" + tail(read_all(dir + "/cc.log"));
    return r;
  }

  for (std::uint64_t depth = options.depth;; depth *= 10) {
    const std::string pan_args = " -c0 -n -m" + std::to_string(depth) + " -w" + std::to_string(options.hash_bits);
    t0 = std::chrono::steady_clock::now();
    // -c0: do not stop at the first error, so that every reachable round is printed.
    rc = run_shell(dir, limit + "./pan" + pan_args, "pan.log");
    r.pan_seconds += seconds_since(t0);
    r.out = read_all(dir + "/pan.log");
    // pan exits 0 even when it finds errors; its output is the verdict.
    if (rc != 0) {
      r.error = "pan failed (exit " + std::to_string(rc) + (rc == 124 ? ", time limit" : "") + "):\n" + tail(r.out);
      return r;
    }
    if (r.out.find("max search depth too small") != std::string::npos) {
      if (depth * 10 > options.max_depth) {
        r.error = "pan: max search depth too small even at -m" + std::to_string(depth);
        return r;
      }
      continue;
    }
    if (r.out.find("out of memory") != std::string::npos || r.out.find("Search not completed") != std::string::npos) {
      r.error = "pan did not complete the search:\n" + tail(r.out);
      return r;
    }
    if (!find_number(r.out, "errors:", &r.errors)) {
      r.error = "no 'errors:' line in pan's output:\n" + tail(r.out);
      return r;
    }
    auto pos = r.out.find(" states, stored");
    if (pos != std::string::npos) {
      auto b = r.out.rfind('\n', pos);
      r.states = std::strtoull(r.out.c_str() + (b == std::string::npos ? 0 : b + 1), nullptr, 10);
    }
    if (r.out.find("assertion violated") != std::string::npos) {
      r.error = "the model's range check failed (a value left the short range):\n" + tail(r.out);
      return r;
    }
    // With -c0 pan prints only the first error, so the count alone does not say which kind they
    // are. The models' only assertions are range checks: when there are any, a second run with -E
    // (invalid end states not reported) must find no error.
    if (r.errors > 0 && promela.find("assert(") != std::string::npos) {
      t0 = std::chrono::steady_clock::now();
      rc = run_shell(dir, limit + "./pan -E" + pan_args, "pan-e.log");
      r.pan_seconds += seconds_since(t0);
      const std::string out_e = read_all(dir + "/pan-e.log");
      std::uint64_t assertion_errors = 0;
      if (rc != 0 || !find_number(out_e, "errors:", &assertion_errors)) {
        r.error = "pan -E failed:\n" + tail(out_e);
        return r;
      }
      if (assertion_errors > 0) {
        r.error = "the model's range check failed (a value left the short range):\n" + tail(out_e);
        return r;
      }
    } else if (r.errors > 0 && r.out.find("invalid end state") == std::string::npos) {
      r.error = "pan reported errors that are not invalid end states:\n" + tail(r.out);
      return r;
    }
    r.ok = true;
    if (std::getenv("PGCD_SPIN_DEBUG") != nullptr) {
      std::fprintf(stderr, "[spin] %zu bytes of Promela: spin -a %.2f s, cc %.2f s, pan %.2f s, %llu states\n",
                   promela.size(), r.spin_seconds, r.cc_seconds, r.pan_seconds,
                   static_cast<unsigned long long>(r.states));
    }
    return r;
  }
}

// Splits pan's output into COMBO / DEADLOCK lines per case tag ("" for a single model, "#k" in a
// batch).
void collect(const std::string& out, std::map<std::string, SpinResult>& by_tag) {
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    for (const char* kind : {"COMBO", "DEADLOCK"}) {
      const std::string k = kind;
      if (line.rfind(k, 0) != 0) continue;
      std::string rest = line.substr(k.size());
      std::string tag;
      if (!rest.empty() && rest[0] == '#') {
        auto sp = rest.find(' ');
        tag = rest.substr(0, sp);
        rest = sp == std::string::npos ? std::string() : rest.substr(sp);
      }
      SpinResult& r = by_tag[tag];
      if (k == "COMBO") {
        rest.erase(0, rest.find_first_not_of(' ') == std::string::npos ? rest.size() : rest.find_first_not_of(' '));
        r.combos.insert(rest);
      } else {
        r.deadlock = true;
      }
    }
  }
}

bool is_word(char ch) {
  return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
}

bool all_digits(const std::string& s, std::size_t from, std::size_t to) {
  if (from >= to) return false;
  for (std::size_t i = from; i < to; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  return true;
}

// Renames the globals of one emitted model apart for case `c` (they follow emit_promela's naming:
// at[], last[], ch<N>, v<P>_<I>_<name>, k<P>_<I>_<name>, active proctypes) and drops its TERM define.
// The proctypes become plain (started by the batch's init); their new names go to `procs`.
std::string rename_globals(const std::string& model, const std::string& c, std::vector<std::string>& procs) {
  std::string out;
  out.reserve(model.size() + model.size() / 8);
  const std::string define = "#define TERM 255\n";
  const std::string active = "active proctype ";
  std::size_t i = 0;
  while (i < model.size()) {
    if (model.compare(i, define.size(), define) == 0) {
      i += define.size();
      continue;
    }
    if (model.compare(i, active.size(), active) == 0) {
      std::size_t b = i + active.size();
      std::size_t e = b;
      while (e < model.size() && is_word(model[e])) ++e;
      procs.push_back("C" + c + "_" + model.substr(b, e - b));
      out += "proctype " + procs.back();
      i = e;
      continue;
    }
    if (!is_word(model[i]) || (i > 0 && is_word(model[i - 1]))) {
      out += model[i++];
      continue;
    }
    std::size_t e = i;
    while (e < model.size() && is_word(model[e])) ++e;
    const std::string w = model.substr(i, e - i);
    const bool indexed = e < model.size() && model[e] == '[';
    if ((w == "at" || w == "last") && indexed) {
      out += w + "_" + c;
    } else if (w.size() > 2 && w.compare(0, 2, "ch") == 0 && all_digits(w, 2, w.size())) {
      out += "ch_" + c + "_" + w.substr(2);
    } else if ((w[0] == 'v' || w[0] == 'k') && w.size() > 1 && w[1] >= '0' && w[1] <= '9' &&
               w.find('_') != std::string::npos) {
      out += w.substr(0, 1) + "c" + c + "_" + w.substr(1);
    } else {
      out += w;
    }
    i = e;
  }
  return out;
}

}  // namespace

std::string number_text(double value) {
  if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 9.0e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return frontend::format_number(value);
}

std::string combo_text(const checker::Combination& combination) {
  std::string out;
  for (const auto& e : combination) {
    if (!out.empty()) out += ' ';
    out += e.process + "=";
    if (!e.motion) {
      out += e.loc.line == 0 ? std::string("parked@none")
                             : "parked@" + std::to_string(e.loc.line) + ":" + std::to_string(e.loc.col);
      continue;
    }
    out += std::to_string(e.loc.line) + ":" + std::to_string(e.loc.col) + ":" + *e.motion;
    if (!e.args.empty()) {
      out += '(';
      for (std::size_t i = 0; i < e.args.size(); ++i) {
        if (i > 0) out += ',';
        out += e.args[i] ? number_text(*e.args[i]) : std::string("?");
      }
      out += ')';
    }
  }
  return out;
}

bool spin_available(const SpinOptions& options, std::string* why) {
  std::string dir = make_temp_dir();
  if (dir.empty()) {
    *why = "cannot create a temporary directory";
    return false;
  }
  const std::string log = "probe.log";
  bool ok = true;
  if (run_shell(dir, options.spin + " -V", log) != 0) {
    *why = "'" + options.spin + " -V' failed: SPIN 6 must be installed and on PATH (apt-get install spin). " +
           tail(read_all(dir + "/" + log), 500);
    ok = false;
  } else if (run_shell(dir, compiler(options) + " --version", log) != 0) {
    *why = "'" + compiler(options) + " --version' failed: a C compiler is needed to build pan. " +
           tail(read_all(dir + "/" + log), 500);
    ok = false;
  } else if (run_shell(dir, "timeout --version", log) != 0) {
    *why = "coreutils 'timeout' is not available";
    ok = false;
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return ok;
}

SpinResult run_spin(const std::string& promela, const SpinOptions& options) {
  SpinResult r;
  PanRun pr = run_pipeline(promela, options);
  r.spin_seconds = pr.spin_seconds;
  r.cc_seconds = pr.cc_seconds;
  r.pan_seconds = pr.pan_seconds;
  r.work_dir = pr.work_dir;
  if (!pr.ok) {
    r.error = pr.error;
    return r;
  }
  std::map<std::string, SpinResult> by_tag;
  collect(pr.out, by_tag);
  r.combos = by_tag[""].combos;
  r.errors = pr.errors;
  r.states = pr.states;
  r.deadlock = pr.errors > 0;
  // The scheduler prints DEADLOCK exactly in the states that are invalid end states.
  if (by_tag[""].deadlock != r.deadlock) {
    r.error = "pan's error count (" + std::to_string(pr.errors) + ") and the model's DEADLOCK line disagree:\n" +
              tail(pr.out);
    return r;
  }
  r.ok = true;
  return r;
}

std::vector<SpinResult> run_spin_batch(const std::vector<std::string>& models, const SpinOptions& options) {
  if (models.size() <= 1) {
    std::vector<SpinResult> out;
    for (const auto& m : models) out.push_back(run_spin(m, options));
    return out;
  }
  // Rename every global of case k (they all follow emit_promela's naming, see its header) and start
  // one case, chosen nondeterministically, from init: only its processes exist, so `timeout` means
  // the same as in the single model.
  std::string all = "#define TERM 255\n";
  std::vector<std::vector<std::string>> procs(models.size());
  for (std::size_t k = 0; k < models.size(); ++k) {
    const std::string c = std::to_string(k);
    std::string m = rename_globals(models[k], c, procs[k]);
    for (const char* kind : {"COMBO", "DEADLOCK"}) {
      const std::string from = std::string("printf(\"") + kind;
      const std::string to = from + "#" + c + " ";
      for (std::size_t pos = m.find(from); pos != std::string::npos; pos = m.find(from, pos + to.size())) {
        m.replace(pos, from.size(), to);
      }
    }
    all += "\n/* ================ case " + c + " */\n" + m;
  }
  all += "\ninit {\n  if\n";
  for (std::size_t k = 0; k < models.size(); ++k) {
    all += "  :: atomic {";
    for (const auto& p : procs[k]) all += " run " + p + "();";
    all += " }\n";
  }
  all += "  fi\n}\n";

  PanRun pr = run_pipeline(all, options);
  std::vector<SpinResult> results(models.size());
  if (!pr.ok) {
    // One bad case must not hide the others: run them one by one.
    std::vector<SpinResult> out;
    for (const auto& m : models) out.push_back(run_spin(m, options));
    return out;
  }
  std::map<std::string, SpinResult> by_tag;
  collect(pr.out, by_tag);
  bool any_deadlock = false;
  for (std::size_t k = 0; k < models.size(); ++k) {
    SpinResult& r = results[k];
    const SpinResult& t = by_tag["#" + std::to_string(k)];
    r.combos = t.combos;
    r.deadlock = t.deadlock;
    any_deadlock = any_deadlock || t.deadlock;
    r.states = pr.states;  // of the whole batch
    const double share = 1.0 / static_cast<double>(models.size());
    r.spin_seconds = pr.spin_seconds * share;
    r.cc_seconds = pr.cc_seconds * share;
    r.pan_seconds = pr.pan_seconds * share;
    r.ok = true;
  }
  if (any_deadlock != (pr.errors > 0)) {
    std::vector<SpinResult> out;
    for (const auto& m : models) out.push_back(run_spin(m, options));
    return out;
  }
  for (auto& r : results) r.errors = r.deadlock ? 1 : 0;
  return results;
}

}  // namespace pgcd::differential
