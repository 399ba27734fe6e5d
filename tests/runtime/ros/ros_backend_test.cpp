// pgcd-run --backend ros against a real ROS master on 127.0.0.1 (started here, on a free port, and stopped
// here): the as-intended Fetch and Handover run as one node per process, and their events, the payloads
// after tf2's shift and the final states are those of the embedded simulator's run of the same model;
// twenty runs in a row lose no message; a deadlock is found and reported; --bag records the topics.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "loopback.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A real ROS master on 127.0.0.1 for the whole suite.
class RosMaster : public ::testing::Environment {
 public:
  void SetUp() override {
    port_ = pgcd::runtime::free_loopback_port();
    uri_ = "http://127.0.0.1:" + std::to_string(port_) + "/";
    log_dir_ = fs::temp_directory_path() / ("pgcd-ros-test-" + std::to_string(getpid()));
    fs::create_directories(log_dir_);
    setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    setenv("ROS_LOG_DIR", log_dir_.c_str(), 1);
    const std::string p = std::to_string(port_);
    std::vector<std::string> args{"/usr/bin/rosmaster", "--core", "-p", p, "-w", "4"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    ASSERT_EQ(posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ), 0) << "cannot start rosmaster";
    posix_spawn_file_actions_destroy(&actions);
    for (int i = 0; i < 400 && !pgcd::runtime::loopback_port_answers(port_); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(pgcd::runtime::loopback_port_answers(port_)) << "rosmaster does not answer on port " << port_;
  }
  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGINT);
      int st = 0;
      waitpid(pid_, &st, 0);
    }
    std::error_code ec;
    fs::remove_all(log_dir_, ec);
  }
  static const std::string& uri() { return uri_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  fs::path log_dir_;
  static inline std::string uri_;
};

struct RunOutput {
  int status = -1;
  std::string out;
  json result;
};

// pgcd-run as a user runs it (its own OS process: the ROS backend starts one more per node); its stderr
// is dropped, or read with stdout when `with_stderr`.
RunOutput pgcd_run(const std::string& arguments, const std::string& env_prefix = "", bool with_stderr = false) {
  const std::string command = env_prefix + std::string(PGCD_RUN_BINARY) + " " + arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
  RunOutput r;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (r.out.find('{') != std::string::npos) r.result = json::parse(r.out.substr(r.out.find('{')), nullptr, false);
  return r;
}

std::string model(const std::string& name) { return std::string(PGCD_SOURCE_ROOT) + "/models/" + name + "/as-intended.pgcdm"; }

// The numbers of a text, and its text with each number replaced by '#'.
std::pair<std::string, std::vector<double>> split_numbers(const std::string& s) {
  static const std::regex number(R"(-?\d+(\.\d+)?(e[-+]?\d+)?)");
  std::string skeleton;
  std::vector<double> xs;
  std::size_t last = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator(); ++it) {
    skeleton += s.substr(last, static_cast<std::size_t>(it->position()) - last) + "#";
    xs.push_back(std::stod(it->str()));
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  return {skeleton + s.substr(last), xs};
}

// Texts equal but for their numbers, which agree within `tol`.
::testing::AssertionResult same_text(const std::string& a, const std::string& b, double tol = 1e-6) {
  const auto [sa, xa] = split_numbers(a);
  const auto [sb, xb] = split_numbers(b);
  if (sa != sb || xa.size() != xb.size()) return ::testing::AssertionFailure() << "'" << a << "' vs '" << b << "'";
  for (std::size_t i = 0; i < xa.size(); ++i)
    if (std::abs(xa[i] - xb[i]) > tol) return ::testing::AssertionFailure() << "'" << a << "' vs '" << b << "'";
  return ::testing::AssertionSuccess();
}

// What each process did, in its own order: the motions it started, what it printed, the messages it
// received (label, sender and payload as the receiver holds it), and its end. A simulator's send event
// "send(...): R receives l(payload)" belongs to the receiver R, as the ROS node's "receives l(payload) from S".
std::map<std::string, std::vector<std::string>> per_process(const json& result, bool from_ros) {
  std::map<std::string, std::vector<std::string>> out;
  static const std::regex sim_receipt(R"(^send\((\w+), .*\): (\w+) receives (.*)$)");
  static const std::regex ros_receipt(R"(^receives (.*) from (\w+)$)");
  for (const json& e : result["events"]) {
    const std::string kind = e["kind"], process = e["process"], what = e["what"];
    std::smatch m;
    if (kind == "motion-start") {
      // A receive's waiting motion runs only while the receiver waits, and whether it waits depends on
      // who comes first: the simulator's maximal progress or the nodes' clocks. It is not compared.
      if (what.find(" (waiting)") == std::string::npos) out[process].push_back("motion " + what);
    } else if (kind == "print" || kind == "terminate") {
      out[process].push_back(kind + " " + what);
    } else if (kind == "step" && !from_ros && std::regex_match(what, m, sim_receipt)) {
      out[m[2].str()].push_back("receive " + m[3].str() + " from " + process);
    } else if (kind == "step" && from_ros && std::regex_match(what, m, ros_receipt)) {
      out[process].push_back("receive " + m[1].str() + " from " + m[2].str());
    }
  }
  return out;
}

void expect_same_run(const json& sim, const json& ros) {
  ASSERT_EQ(sim["status"], "completed") << sim.dump(1);
  ASSERT_EQ(ros["status"], "completed") << ros.dump(1);
  const auto a = per_process(sim, false), b = per_process(ros, true);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 2u);
  for (const auto& [process, steps] : a) {
    ASSERT_TRUE(b.count(process)) << process;
    const std::vector<std::string>& other = b.at(process);
    EXPECT_GE(steps.size(), 3u) << process;
    ASSERT_EQ(steps.size(), other.size()) << process << ": " << json(steps).dump() << "\nover ROS: " << json(other).dump();
    for (std::size_t i = 0; i < steps.size(); ++i) EXPECT_TRUE(same_text(steps[i], other[i])) << process << " step " << i;
  }
  for (const auto& [key, value] : sim["final_state"].items()) {
    ASSERT_TRUE(ros["final_state"].contains(key)) << key;
    EXPECT_NEAR(value.get<double>(), ros["final_state"][key].get<double>(), 1e-6) << key;
  }
}

int receipts(const json& result) {
  int n = 0;
  for (const auto& [p, steps] : per_process(result, true))
    for (const std::string& s : steps) n += s.rfind("receive ", 0) == 0;
  return n;
}

// The model's run in the simulator and over ROS, each exit 0 and the two the same run.
RunOutput expect_ros_run_as_simulated(const std::string& name) {
  const RunOutput sim = pgcd_run(model(name) + " --json");
  const RunOutput ros = pgcd_run(model(name) + " --backend ros --time-scale 0.02 --json");
  EXPECT_EQ(sim.status, 0) << sim.out;
  EXPECT_EQ(ros.status, 0) << ros.out;
  expect_same_run(sim.result, ros.result);
  return ros;
}

// A model file of its own, removed at the end of the scope.
struct TempModel {
  explicit TempModel(const std::string& name, const std::string& text)
      : dir(fs::temp_directory_path() / ("pgcd-ros-" + name + "-" + std::to_string(getpid()))) {
    fs::create_directories(dir);
    std::ofstream(dir / "model.pgcdm") << text;
  }
  ~TempModel() { fs::remove_all(dir); }
  std::string path() const { return (dir / "model.pgcdm").string(); }
  fs::path dir;
};

TEST(RosBackend, FetchRunsAsInTheSimulator) {
  const RunOutput ros = expect_ros_run_as_simulated("fetch");
  // The grab point goes from the cart's frame into the arm's through tf2: the cart has driven to x = 2
  // and the arm sits on it, so Pnt(2.2, 0, 0) of the world is Pnt(0.2, 0, -0.09) in the arm's root frame.
  bool shifted = false;
  for (const json& e : ros.result["events"])
    if (e["process"] == "A" && same_text(e["what"], "receives grab(Pnt(0.2, 0, -0.09)) from C")) shifted = true;
  EXPECT_TRUE(shifted) << ros.out;
}

TEST(RosBackend, HandoverRunsAsInTheSimulator) { expect_ros_run_as_simulated("handover"); }

TEST(RosBackend, TwentyRunsLoseNoMessage) {
  const RunOutput sim = pgcd_run(model("handover") + " --json");
  int want = 0;
  for (const auto& [p, steps] : per_process(sim.result, false))
    for (const std::string& s : steps) want += s.rfind("receive ", 0) == 0;
  ASSERT_GT(want, 0);
  for (int i = 0; i < 20; ++i) {
    const RunOutput ros = pgcd_run(model("handover") + " --backend ros --time-scale 0.01 --json");
    ASSERT_EQ(ros.status, 0) << "run " << i << ": " << ros.out;
    EXPECT_EQ(receipts(ros.result), want) << "run " << i;
    expect_same_run(sim.result, ros.result);
  }
}

TEST(RosBackend, ADeadlockIsFoundAndEveryProcessListed) {
  const TempModel m("deadlock", R"(
type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Stay() { modifies; }
  motion Go(t: scalar) { modifies x; post x == t; }
}
process A : Block on world program { Go(1); send(B, ping, 0); receive(Stay) { case pong() => skip; } }
process B : Block on world.m program { send(A, pong, 0); receive(Stay) { case ping() => skip; } }
world { mount m = translate(0, 5, 0); }
initial A { x = 0; }
initial B { x = 0; }
)");
  const RunOutput ros = pgcd_run(m.path() + " --backend ros --time-scale 0.02 --json");
  EXPECT_EQ(ros.status, 1) << ros.out;
  EXPECT_EQ(ros.result["status"], "deadlock") << ros.out;
  ASSERT_EQ(ros.result["deadlocked"].size(), 2u) << ros.out;
  EXPECT_EQ(ros.result["deadlocked"][0]["status"], "send-blocked") << ros.out;
  EXPECT_EQ(ros.result["deadlocked"][1]["status"], "send-blocked") << ros.out;
  EXPECT_NEAR(ros.result["final_state"]["A.x"].get<double>(), 1.0, 1e-9) << ros.out;
}

TEST(RosBackend, TheBagHoldsTheRun) {
  const fs::path bag = fs::temp_directory_path() / ("pgcd-ros-" + std::to_string(getpid()) + ".bag");
  const RunOutput ros = pgcd_run(model("fetch") + " --backend ros --time-scale 0.02 --quiet --bag " + bag.string());
  EXPECT_EQ(ros.status, 0) << ros.out;
  std::ifstream in(bag, std::ios::binary);
  ASSERT_TRUE(in) << "no bag written";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(bag);
  EXPECT_EQ(bytes.rfind("#ROSBAG V2.0\n", 0), 0u);
  for (const char* topic : {"/C/joint_states", "/A/joint_states", "/A/grab", "/C/folded", "/tf", "sensor_msgs/JointState"})
    EXPECT_NE(bytes.find(topic), std::string::npos) << topic;
}

TEST(RosBackend, WithoutRosMasterUriItStartsAndStopsItsOwnMaster) {
  const RunOutput ros = pgcd_run(model("fetch") + " --backend ros --time-scale 0.02 --json", "env -u ROS_MASTER_URI ");
  EXPECT_EQ(ros.status, 0) << ros.out;
  EXPECT_EQ(ros.result["status"], "completed") << ros.out;
}

TEST(RosBackend, AProgramErrorIsReportedAtItsPlace) {
  const TempModel m("error", R"(type Block {
  state x between -10 and 10;
  footprint own = box(root * translate(x, 0, 0), point(0, 0, 0.25), vector(0.25, 0.25, 0.25));
  motion Go(t: scalar) { modifies x; post x == t; }
}
process A : Block on world program { Go(y); }
initial A { x = 0; }
)");
  const RunOutput r = pgcd_run(m.path() + " --backend ros", "", true);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(m.path() + ":6:41: error: 'y' has no value here"), std::string::npos) << r.out;
}

TEST(RosBackend, SimulatorOnlyOptionsAreRejected) {
  EXPECT_EQ(pgcd_run(model("fetch") + " --backend ros --seed 3").status, 2);
  EXPECT_EQ(pgcd_run(model("fetch") + " --backend ros --html /tmp/x.html").status, 2);
  EXPECT_EQ(pgcd_run(model("fetch") + " --bag /tmp/x.bag").status, 2);
  EXPECT_EQ(pgcd_run(model("fetch") + " --backend ros --time-scale 0").status, 2);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new RosMaster);
  return RUN_ALL_TESTS();
}
