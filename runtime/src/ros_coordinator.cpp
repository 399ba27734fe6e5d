// The coordinator of the ROS backend (ros_backend.h): a master, one OS process per node, their release at
// one moment, their events gathered, and the end of the run decided (every process terminated, a deadlock,
// --until, the timeout).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "pgcd/runtime/ros_backend.h"
#include "pgcd/runtime/ros_link.h"
#include "loopback.h"
#include "ros_wiring.h"

extern char** environ;

namespace pgcd::runtime {

bool ros_backend_built() { return true; }

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// SIGINT or SIGTERM to the coordinator: stop the nodes and the master before leaving, not orphan them.
volatile std::sig_atomic_t interrupted = 0;
void on_signal(int) { interrupted = 1; }

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string time_text(double t) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << t;
  return s.str();
}

// A child OS process with its stdin and stdout on pipes.
struct Child {
  std::string process;
  pid_t pid = -1;
  int in = -1;   // we write
  int out = -1;  // we read
  std::string buffer;
  bool exited = false;
  int exit_status = 0;
};

bool spawn(const std::string& exe, const std::vector<std::string>& args, const std::vector<std::string>& env_extra, Child& child,
           bool pipes, std::string* error) {
  int to_child[2] = {-1, -1}, from_child[2] = {-1, -1};
  if (pipes && (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0)) {
    *error = "cannot make a pipe";
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pipes) {
    posix_spawn_file_actions_adddup2(&actions, to_child[0], 0);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], 1);
  } else {
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  }
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    bool replaced = false;
    for (const std::string& x : env_extra) replaced = replaced || kv.substr(0, kv.find('=')) == x.substr(0, x.find('='));
    if (!replaced) env.push_back(kv);
  }
  env.insert(env.end(), env_extra.begin(), env_extra.end());
  std::vector<char*> argv, envp;
  std::vector<std::string> all{exe};
  all.insert(all.end(), args.begin(), args.end());
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int rc = posix_spawn(&child.pid, exe.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (pipes) {
    close(to_child[0]);
    close(from_child[1]);
    child.in = to_child[1];
    child.out = from_child[0];
  }
  if (rc != 0) {
    *error = "cannot start " + exe + ": " + std::strerror(rc);
    return false;
  }
  return true;
}

void stop_child(Child& c, int sig) {
  if (c.pid > 0 && !c.exited) kill(c.pid, sig);
}

// Waits up to `timeout` seconds for the child to exit, then kills it.
void reap(Child& c, double timeout) {
  if (c.pid <= 0 || c.exited) return;
  const auto start = Clock::now();
  while (seconds_since(start) < timeout) {
    int st = 0;
    if (waitpid(c.pid, &st, WNOHANG) == c.pid) {
      c.exited = true;
      c.exit_status = st;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(c.pid, SIGKILL);
  int st = 0;
  waitpid(c.pid, &st, 0);
  c.exited = true;
  c.exit_status = st;
}

// What the coordinator knows of one process from its lines.
struct NodeView {
  std::string status = "starting";
  json last_status;
  bool ready = false;
  Clock::time_point changed = Clock::now();
};

class Coordinator {
 public:
  Coordinator(const checker::SystemSpec& system, const RosOptions& opt, std::ostream& progress)
      : system_(system), opt_(opt), progress_(progress), wiring_(ros_wiring(system)) {}

  SimulationResult run() {
    result_.final_state = opt_.initial;
    for (const checker::ProcessSpec& p : system_) {
      for (const auto& [receiver, label] : wiring_.sends[p.name])
        if (label == "joint_states" || label == "pgcd")
          return input_error("the label '" + label + "' of " + p.name + " would be a topic of the ROS backend itself; rename it");
    }
    if (!start_master()) return finish();
    for (const checker::ProcessSpec& p : system_) {
      if (!p.program) continue;
      Child c;
      c.process = p.name;
      std::vector<std::string> args = opt_.node_arguments;
      args.push_back("--ros-node");
      args.push_back(p.name);
      std::string error;
      if (!spawn(opt_.executable, args, env_, c, true, &error)) {
        children_.push_back(c);
        return input_error(error);
      }
      children_.push_back(c);
      views_[p.name] = NodeView{};
    }
    progress_ << "pgcd-run: " << children_.size() << " ROS nodes started (" << master_uri_ << ")\n";
    if (!opt_.bag.empty() && !start_bag()) return finish();
    // Every node connected: release them together, slightly ahead so that each has read the signal.
    const auto start = Clock::now();
    while (!std::all_of(children_.begin(), children_.end(), [&](const Child& c) { return views_[c.process].ready; })) {
      if (!pump(0.02)) return finish();
      if (seconds_since(start) > 60) {
        result_.status = RunStatus::Limit;
        result_.message = "the ROS nodes did not connect within 60 s";
        return finish();
      }
    }
    if (link_) {
      // The recorder hears every node before the start.
      while (true) {
        bool up = true;
        for (const Child& c : children_) up = up && link_->publishers(joint_states_topic(c.process)) >= 1;
        if (up) break;
        if (seconds_since(start) > 60) {
          result_.status = RunStatus::Limit;
          result_.message = "the --bag recorder did not connect to the nodes within 60 s";
          return finish();
        }
        link_->spin_once();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    t0_ = ros_now() + 0.2;
    for (Child& c : children_) {
      const std::string go = "go " + std::to_string(t0_) + "\n";
      if (write(c.in, go.data(), go.size()) < 0) return input_error("cannot start the node of " + c.process);
    }
    progress_ << "pgcd-run: released at ROS time " << std::fixed << std::setprecision(3) << t0_ << std::defaultfloat << "\n";
    const auto released = Clock::now();
    while (true) {
      if (!pump(0.01)) return finish();
      if (interrupted || (link_ && !link_->ok())) {
        result_.status = RunStatus::Limit;
        result_.message = "interrupted: the nodes and the master were stopped";
        return finish();
      }
      if (decided()) return finish();
      if (seconds_since(released) > opt_.timeout) {
        result_.status = RunStatus::Limit;
        result_.message = "the run took longer than --ros-timeout " + std::to_string(opt_.timeout) + " s";
        return finish();
      }
    }
  }

  ~Coordinator() { shut_down(); }

 private:
  double ros_now() const {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }

  SimulationResult input_error(const std::string& message) {
    result_.status = RunStatus::InputError;
    result_.message = message;
    return finish();
  }

  bool start_master() {
    if (const char* uri = std::getenv("ROS_MASTER_URI"); uri && *uri) {
      master_uri_ = uri;
      progress_ << "pgcd-run: using the ROS master at " << master_uri_ << " (ROS_MASTER_URI)\n";
    } else {
      const int port = free_loopback_port();
      if (port <= 0) {
        result_.status = RunStatus::InputError;
        result_.message = "no free loopback port for a ROS master";
        return false;
      }
      master_uri_ = "http://127.0.0.1:" + std::to_string(port) + "/";
      std::vector<std::string> env{"ROS_MASTER_URI=" + master_uri_};
      if (!std::getenv("ROS_IP") && !std::getenv("ROS_HOSTNAME")) env.push_back("ROS_IP=127.0.0.1");
      if (!std::getenv("ROS_LOG_DIR")) {
        log_dir_ = (std::filesystem::temp_directory_path() / ("pgcd-run-ros-" + std::to_string(getpid()))).string();
        std::filesystem::create_directories(log_dir_);
        env.push_back("ROS_LOG_DIR=" + log_dir_);
      }
      master_.process = "rosmaster";
      std::string error;
      if (!spawn("/usr/bin/rosmaster", {"--core", "-p", std::to_string(port), "-w", "4"}, env, master_, false, &error)) {
        result_.status = RunStatus::InputError;
        result_.message = error + " (install ROS 1's python3-rosmaster, or set ROS_MASTER_URI)";
        return false;
      }
      const auto start = Clock::now();
      while (!loopback_port_answers(port)) {
        int st = 0;
        if (waitpid(master_.pid, &st, WNOHANG) == master_.pid) {
          master_.exited = true;
          result_.status = RunStatus::InputError;
          result_.message = "rosmaster on port " + std::to_string(port) + " exited at once";
          return false;
        }
        if (seconds_since(start) > 20) {
          result_.status = RunStatus::InputError;
          result_.message = "rosmaster on port " + std::to_string(port) + " did not answer within 20 s";
          return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      env_ = env;
      progress_ << "pgcd-run: started a ROS master at " << master_uri_ << "\n";
      setenv("ROS_MASTER_URI", master_uri_.c_str(), 1);  // for our own node (--bag)
      if (!std::getenv("ROS_IP") && !std::getenv("ROS_HOSTNAME")) setenv("ROS_IP", "127.0.0.1", 1);
    }
    return true;
  }

  bool start_bag() {
    std::string error;
    link_ = ros_link::Link::start("/", "pgcd_run", 20.0, &error);
    if (!link_) {
      result_.status = RunStatus::InputError;
      result_.message = error;
      return false;
    }
    std::vector<std::string> text, joints;
    for (const checker::ProcessSpec& p : system_) {
      joints.push_back(joint_states_topic(p.name));
      for (const auto& [receiver, label] : wiring_.sends[p.name]) text.push_back(label_topic(receiver, label));
      if (!wiring_.senders[p.name].empty()) text.push_back(ready_topic(p.name));
      if (!wiring_.sends[p.name].empty()) text.push_back(ack_topic(p.name));
    }
    std::sort(text.begin(), text.end());
    text.erase(std::unique(text.begin(), text.end()), text.end());
    if (!link_->record(opt_.bag, text, joints, &error)) {
      result_.status = RunStatus::InputError;
      result_.message = "--bag " + opt_.bag + ": " + error;
      return false;
    }
    progress_ << "pgcd-run: recording to " << opt_.bag << "\n";
    return true;
  }

  // Reads what the nodes wrote for up to `wait` seconds. False: the run cannot go on (a node failed).
  bool pump(double wait) {
    if (link_) link_->spin_once();
    std::vector<pollfd> fds;
    for (const Child& c : children_) fds.push_back(pollfd{c.out, POLLIN, 0});
    const int n = poll(fds.data(), fds.size(), static_cast<int>(wait * 1000));
    if (n < 0) return true;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP))) continue;
      char buf[65536];
      const ssize_t got = read(children_[i].out, buf, sizeof buf);
      if (got <= 0) {
        if (views_[children_[i].process].status != "terminated") {
          result_.status = RunStatus::InputError;
          result_.message = "the ROS node of " + children_[i].process + " stopped";
          return false;
        }
        continue;
      }
      children_[i].buffer.append(buf, static_cast<std::size_t>(got));
      std::string& b = children_[i].buffer;
      for (std::size_t nl; (nl = b.find('\n')) != std::string::npos;) {
        const std::string one = b.substr(0, nl);
        b.erase(0, nl + 1);
        if (!take(children_[i].process, one)) return false;
      }
    }
    return true;
  }

  // One line of a node. False: the run ends (an error).
  bool take(const std::string& process, const std::string& text) {
    const json j = json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("type")) return true;
    const std::string type = j["type"];
    NodeView& v = views_[process];
    if (type == "ready") {
      v.ready = true;
    } else if (type == "status") {
      v.status = j.value("status", "");
      v.last_status = j;
      v.changed = Clock::now();
    } else if (type == "state") {
      for (const auto& [k, x] : j["state"].items()) result_.final_state[k] = x.is_number() ? x.get<double>() : NAN;
      samples_[process] = j.value("samples", std::uint64_t{0});
    } else if (type == "event") {
      Event e;
      const std::string kind = j.value("kind", "step");
      e.kind = kind == "motion-start" ? EventKind::MotionStart
               : kind == "motion-end" ? EventKind::MotionEnd
               : kind == "print"      ? EventKind::Print
               : kind == "terminate"  ? EventKind::Terminate
               : kind == "violation"  ? EventKind::Violation
                                      : EventKind::Step;
      e.t = j.value("t", 0.0);
      e.time = time_text(e.t);
      e.process = process;
      e.what = j.value("what", "");
      e.where = j.value("where", "");
      last_t_ = std::max(last_t_, e.t);
      result_.events.push_back(std::move(e));
    } else if (type == "violation") {
      Violation x;
      x.t = j.value("t", 0.0);
      x.time = time_text(x.t);
      x.check = j.value("check", "");
      x.components = j.value("components", std::vector<std::string>{});
      x.message = j.value("message", "");
      for (const auto& [k, y] : j["state"].items()) x.state[k] = y.is_number() ? y.get<double>() : NAN;
      result_.violations.push_back(std::move(x));
      if (!opt_.keep_going) {
        result_.status = RunStatus::Violation;
        result_.message = "the monitor of " + process + "'s node found a violation";
        return false;
      }
    } else if (type == "error") {
      result_.status = RunStatus::InputError;
      result_.message = j.value("message", "a node failed");
      if (j.contains("diagnostic")) {
        // At its place in the program, as the simulator reports it.
        const json& d = j["diagnostic"];
        frontend::SourceFilePtr file;
        for (const checker::ProcessSpec& p : system_)
          if (p.program && p.program->file && p.program->file->path == d.value("file", "")) file = p.program->file;
        result_.diagnostics.error(file, frontend::SourcePos{d.value("line", 0u), d.value("col", 0u)}, d.value("message", ""));
      }
      return false;
    }
    return true;
  }

  // Whether the run is over: every process terminated, --until, or a deadlock.
  bool decided() {
    const double now = (ros_now() - t0_) / opt_.time_scale;
    bool all_terminated = true, all_blocked = true, all_receiving = true;
    for (const auto& [p, v] : views_) {
      if (v.status == "terminated") continue;
      all_terminated = false;
      if (v.status != "send-blocked" && v.status != "receiving") all_blocked = false;
      if (v.status != "receiving") all_receiving = false;
    }
    if (all_terminated) {
      result_.status = RunStatus::Completed;
      result_.message = "every process terminated";
      return true;
    }
    if (opt_.until && now >= *opt_.until) {
      result_.status = RunStatus::UntilReached;
      result_.message = "stopped at --until " + time_text(*opt_.until);
      last_t_ = std::max(last_t_, *opt_.until);
      return true;
    }
    if (!all_blocked) return false;
    // A sender blocked on a receiver that accepts it is a rendezvous under way, not a deadlock.
    for (const auto& [p, v] : views_) {
      if (v.status != "send-blocked") continue;
      const auto r = views_.find(v.last_status.value("to", ""));
      if (r == views_.end() || r->second.status != "receiving") continue;
      const std::string only = r->second.last_status.value("sender", "");
      for (const json& l : r->second.last_status["labels"])
        if (l == v.last_status.value("label", "") && (only.empty() || only == p)) return false;
    }
    for (const auto& [p, v] : views_)
      if (seconds_since(v.changed) < opt_.quiet) return false;
    for (const checker::ProcessSpec& spec : system_) {
      const NodeView& v = views_[spec.name];
      checker::ProcessStatus s;
      s.process = spec.name;
      s.status = v.status;
      s.text = v.last_status.value("text", "");
      s.loc.line = v.last_status.value("line", 0u);
      s.detail = v.last_status.value("detail", "");
      result_.deadlocked.push_back(s);
    }
    last_t_ = std::max(last_t_, now);
    result_.events.push_back(Event{EventKind::Deadlock, time_text(now), now, "",
                                   all_receiving ? "every process left waits in a receive that nothing can serve"
                                                 : "no rendezvous is possible and some process has not terminated",
                                   ""});
    result_.status = all_receiving ? RunStatus::IdleForever : RunStatus::Deadlock;
    result_.message = all_receiving ? "waiting forever: every process left waits in a receive that nothing serves"
                                    : "deadlock: every process left is blocked and no rendezvous is possible";
    return true;
  }

  SimulationResult finish() {
    shut_down();
    if (!result_.violations.empty() && (result_.status == RunStatus::Completed || result_.status == RunStatus::UntilReached))
      result_.status = RunStatus::Violation;
    std::stable_sort(result_.events.begin(), result_.events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
    result_.end_time = time_text(last_t_);
    result_.samples = 0;
    for (const auto& [p, n] : samples_) result_.samples += n;
    return std::move(result_);
  }

  void shut_down() {
    for (Child& c : children_) stop_child(c, SIGINT);
    for (Child& c : children_) {
      reap(c, 5.0);
      if (c.in >= 0) close(c.in);
      if (c.out >= 0) close(c.out);
      c.in = c.out = -1;
    }
    if (link_) {
      link_->stop_recording();
      link_.reset();
    }
    if (master_.pid > 0 && !master_.exited) {
      stop_child(master_, SIGINT);
      reap(master_, 5.0);
    }
    if (!log_dir_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(log_dir_, ec);
      log_dir_.clear();
    }
  }

  const checker::SystemSpec& system_;
  const RosOptions& opt_;
  std::ostream& progress_;
  RosWiring wiring_;
  std::vector<Child> children_;
  std::map<std::string, NodeView> views_;
  std::map<std::string, std::uint64_t> samples_;  // published by each node (its last state line)
  Child master_;
  std::string master_uri_;
  std::vector<std::string> env_;
  std::string log_dir_;
  std::unique_ptr<ros_link::Link> link_;
  SimulationResult result_;
  double t0_ = 0;
  double last_t_ = 0;
};

}  // namespace

SimulationResult run_over_ros(const checker::SystemSpec& system, const RosOptions& options, std::ostream& progress) {
  struct sigaction action {}, old_int{}, old_term{};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  interrupted = 0;
  SimulationResult r;
  {
    Coordinator c(system, options, progress);
    r = c.run();
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return r;
}

}  // namespace pgcd::runtime
