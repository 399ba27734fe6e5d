#include "spin_runner.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "pgcd/frontend/printer.h"

extern char** environ;

namespace pgcd::differential {
namespace {

namespace fs = std::filesystem;

// Runs `command` with sh in `dir`, stdout and stderr to `log`; returns the exit status (-1 on spawn
// failure). posix_spawn rather than std::system: the test runs cases on several threads.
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
  const std::string log = dir + "/probe.log";
  bool ok = true;
  if (run_shell(dir, options.spin + " -V", log) != 0) {
    *why = "'" + options.spin + " -V' failed: SPIN 6 must be installed and on PATH (apt-get install spin). " +
           tail(read_all(log), 500);
    ok = false;
  } else if (run_shell(dir, options.cc + " --version", log) != 0) {
    *why = "'" + options.cc + " --version' failed: a C compiler is needed to build pan. " + tail(read_all(log), 500);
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
  rc = run_shell(dir, limit + options.cc + " " + options.cflags + " -o pan pan.c", "cc.log");
  r.cc_seconds = seconds_since(t0);
  if (rc != 0) {
    r.error = "compiling pan.c failed (exit " + std::to_string(rc) + "):\n" + tail(read_all(dir + "/cc.log"));
    return r;
  }

  for (std::uint64_t depth = options.depth;; depth *= 10) {
    t0 = std::chrono::steady_clock::now();
    // -c0: do not stop at the first error, so that every reachable round is printed.
    rc = run_shell(dir,
                   limit + "./pan -c0 -n -m" + std::to_string(depth) + " -w" + std::to_string(options.hash_bits),
                   "pan.log");
    r.pan_seconds += seconds_since(t0);
    const std::string out = read_all(dir + "/pan.log");
    // pan exits 0 even when it finds errors; its output is the verdict.
    if (rc != 0) {
      r.error = "pan failed (exit " + std::to_string(rc) + (rc == 124 ? ", time limit" : "") + "):\n" + tail(out);
      return r;
    }
    if (out.find("max search depth too small") != std::string::npos) {
      if (depth * 10 > options.max_depth) {
        r.error = "pan: max search depth too small even at -m" + std::to_string(depth);
        return r;
      }
      continue;
    }
    if (out.find("pan: out of memory") != std::string::npos || out.find("Search not completed") != std::string::npos) {
      r.error = "pan did not complete the search:\n" + tail(out);
      return r;
    }
    if (!find_number(out, "errors:", &r.errors)) {
      r.error = "no 'errors:' line in pan's output:\n" + tail(out);
      return r;
    }
    find_number(out, "states, stored", &r.states);
    {
      // "<n> states, stored": the number is before the key.
      auto pos = out.find(" states, stored");
      if (pos != std::string::npos) {
        auto b = out.rfind('\n', pos);
        r.states = std::strtoull(out.c_str() + (b == std::string::npos ? 0 : b + 1), nullptr, 10);
      }
    }
    std::uint64_t end_states = 0;
    std::istringstream lines(out);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind("COMBO", 0) == 0) {
        r.combos.insert(line.size() > 6 ? line.substr(6) : std::string());
      } else if (line.find("invalid end state") != std::string::npos && line.rfind("pan:", 0) == 0) {
        ++end_states;
      } else if (line.find("assertion violated") != std::string::npos) {
        r.error = "the model's range check failed (a value left the short range): " + line;
        return r;
      }
    }
    if (end_states != r.errors) {
      r.error = "pan reported " + std::to_string(r.errors) + " errors but " + std::to_string(end_states) +
                " invalid end states:\n" + tail(out);
      return r;
    }
    r.deadlock = end_states > 0;
    r.ok = true;
    return r;
  }
}

}  // namespace pgcd::differential
