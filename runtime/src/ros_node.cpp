// One ROS node of the ROS backend (ros_backend.h): the program of one process, interpreted statement by
// statement with concrete data (program_data.h), its motions run on the ROS clock, its rendezvous over
// topics. The interpreter is a plain walk over the program's statements: a node has one thread of control
// and blocks where its process blocks (a motion, a send, a receive), as the paper's runtime did.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "monitor.h"
#include "motion_behaviour.h"
#include "pgcd/frontend/printer.h"
#include "pgcd/geometry/evaluator.h"
#include "pgcd/runtime/ros_backend.h"
#include "pgcd/runtime/ros_link.h"
#include "program_data.h"
#include "ros_wiring.h"

namespace pgcd::runtime {

namespace {

using nlohmann::json;

constexpr double kAckTimeout = 2.0;        // wall seconds before a message is sent again (answered once)
constexpr double kTransformTimeout = 5.0;  // wall seconds to wait for the frames of a payload's shift
constexpr double kMinPeriod = 0.005;       // wall seconds: a node samples at most at 200 Hz (tf2 keeps up)

struct Terminated {};  // the program ended (exit, or its last statement)
struct Stopped {};     // the node was asked to stop (SIGINT) before the program ended

json value_json(const DataValue& v) {
  switch (v.kind) {
    case DataValue::Kind::Number: return {{"number", v.number}};
    case DataValue::Kind::Bool: return {{"bool", v.boolean}};
    case DataValue::Kind::Point: return {{"point", {v.xyz.x(), v.xyz.y(), v.xyz.z()}}};
    case DataValue::Kind::Vector: return {{"vector", {v.xyz.x(), v.xyz.y(), v.xyz.z()}}};
    case DataValue::Kind::String: return {{"string", v.text}};
  }
  return {};
}

DataValue value_of(const json& j) {
  if (j.contains("number")) return DataValue::of_number(j["number"].is_null() ? NAN : j["number"].get<double>());
  if (j.contains("bool")) return DataValue::of_bool(j["bool"].get<bool>());
  const auto xyz = [](const json& a) { return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); };
  if (j.contains("point")) return DataValue::of_point(xyz(j["point"]));
  if (j.contains("vector")) return DataValue::of_vector(xyz(j["vector"]));
  DataValue s;
  s.kind = DataValue::Kind::String;
  s.text = j.value("string", "");
  return s;
}

ros_link::FrameTransform transform_of(const std::string& parent, const std::string& child, const Eigen::Isometry3d& pose) {
  ros_link::FrameTransform f;
  f.parent = parent;
  f.child = child;
  const Eigen::Quaterniond q(pose.linear());
  f.xyz = {pose.translation().x(), pose.translation().y(), pose.translation().z()};
  f.qxyzw = {q.x(), q.y(), q.z(), q.w()};
  return f;
}

// The tf2 name of frame `frame` of process `process`.
std::string tf_name(const std::string& process, const std::string& frame) { return process + "/" + frame; }

class Node {
 public:
  Node(const frontend::ModelInfo& info, const checker::SystemSpec& system, const checker::ProcessSpec& self,
       const RosOptions& opt, std::ostream& out)
      : info_(info), system_(system), self_(self), name_(self.name), opt_(opt), out_(out),
        data_(info, self.program->file), monitor_(info, opt.eps), wiring_(ros_wiring(system)) {
    state_ = opt.initial;
    if (const frontend::ResolvedProcess* rp = info.process(name_))
      for (const frontend::StateDecl* s : rp->type->states) own_.push_back(s->name.text);
  }

  int run(std::istream& control) {
    std::string error;
    link_ = ros_link::Link::start("/" + name_, "program", 30.0, &error);
    if (!link_) return fail(error);
    connect();
    if (!wait_for_connections()) return fail("the node's topics did not connect within 30 s");
    line({{"type", "ready"}});
    std::string go;
    double t0 = 0;
    if (!(control >> go >> t0) || go != "go") return fail("no start signal from the coordinator");
    t0_ = t0;
    while (link_->ok() && link_->now() < t0_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    publish_state();
    try {
      status("running");
      for (const frontend::StmtPtr& s : self_.program->body) exec(*s);
      event(EventKind::Terminate, "reaches the end of its program", "");
      throw Terminated{};
    } catch (const Terminated&) {
      status("terminated");
      state_line();
      // Stay up: the frames of a terminated process still carry the processes attached to it.
      while (link_->ok()) idle_sample();
    } catch (const Stopped&) {
    } catch (const DataError& e) {
      line({{"type", "error"}, {"message", "a program cannot go on"},
            {"diagnostic", {{"file", e.diagnostic.file ? e.diagnostic.file->path : ""}, {"line", e.diagnostic.pos.line},
                            {"col", e.diagnostic.pos.col}, {"message", e.diagnostic.message}}}});
      while (link_->ok()) idle_sample();
    } catch (const std::exception& e) {
      line({{"type", "error"}, {"message", name_ + ": " + e.what()}});
      while (link_->ok()) idle_sample();
    }
    return 0;
  }

 private:
  int fail(const std::string& message) {
    line({{"type", "error"}, {"message", name_ + ": " + message}});
    return 2;
  }

  void line(const json& j) { out_ << j.dump() << std::endl; }

  double model_now() const { return (link_->now() - t0_) / opt_.time_scale; }

  std::string where(const frontend::Stmt& s) const {
    return self_.program->file->path + ":" + std::to_string(s.range.begin.line);
  }

  void event(EventKind kind, const std::string& what, const std::string& at) {
    const char* k = kind == EventKind::MotionStart ? "motion-start"
                    : kind == EventKind::MotionEnd ? "motion-end"
                    : kind == EventKind::Print     ? "print"
                    : kind == EventKind::Terminate ? "terminate"
                    : kind == EventKind::Violation ? "violation"
                                                   : "step";
    line({{"type", "event"}, {"kind", k}, {"t", model_now()}, {"process", name_}, {"what", what}, {"where", at}});
  }

  void status(const std::string& s, const frontend::Stmt* at = nullptr, const std::string& detail = "", json extra = json::object()) {
    extra["type"] = "status";
    extra["status"] = s;
    extra["text"] = at ? frontend::statement_summary(*at) : "";
    extra["line"] = at ? at->range.begin.line : 0;
    extra["detail"] = detail;
    line(extra);
  }

  void state_line() {
    json s = json::object();
    for (const std::string& v : own_) {
      const double x = state_.count(name_ + "." + v) ? state_.at(name_ + "." + v) : NAN;
      s[name_ + "." + v] = std::isfinite(x) ? json(x) : json(nullptr);
    }
    line({{"type", "state"}, {"state", s}, {"samples", samples_}});
  }

  void report(const std::vector<Finding>& found) {
    for (const Finding& f : found) {
      if (!reported_.insert(f.check + "|" + f.message).second) continue;
      json st = json::object();
      for (const auto& [k, x] : state_) st[k] = std::isfinite(x) ? json(x) : json(nullptr);
      line({{"type", "violation"}, {"t", model_now()}, {"check", f.check}, {"components", f.components},
            {"message", f.message}, {"state", st}});
      event(EventKind::Violation, f.check + ": " + f.message, "");
    }
  }

  // The own state variables and the stamp they were published at: every message of the rendezvous carries
  // them, so that at a rendezvous each side knows the other's state exactly (the joint states travel on
  // other connections and may arrive later).
  json own_state() const {
    json s = json::object();
    for (const std::string& v : own_) {
      const double x = state_.count(name_ + "." + v) ? state_.at(name_ + "." + v) : NAN;
      s[v] = std::isfinite(x) ? json(x) : json(nullptr);
    }
    return json{{"process", name_}, {"stamp", stamp_}, {"values", s}};
  }

  void take_state(const json& m) {
    if (!m.is_object() || !m.contains("state")) return;
    const json& st = m["state"];
    const std::string q = st.value("process", "");
    const double stamp = st.value("stamp", 0.0);
    if (q.empty() || q == name_ || stamp < seen_[q]) return;
    seen_[q] = stamp;
    for (const auto& [v, x] : st["values"].items())
      if (x.is_number()) state_[q + "." + v] = x.get<double>();
  }

  // --- topics ---------------------------------------------------------------------------------------

  void connect() {
    for (const checker::ProcessSpec& q : system_) {
      if (q.name == name_) continue;
      link_->subscribe_joint_states(joint_states_topic(q.name), [this, q = q.name](const std::vector<std::string>& names,
                                                                                    const std::vector<double>& xs, double stamp) {
        if (stamp < seen_[q]) return;  // older than what a rendezvous message told us
        seen_[q] = stamp;
        for (std::size_t i = 0; i < names.size() && i < xs.size(); ++i) state_[q + "." + names[i]] = xs[i];
      });
    }
    link_->advertise_joint_states(joint_states_topic(name_));
    link_->advertise_text(ready_topic(name_), true);
    for (const std::string& label : wiring_.receives[name_])
      link_->subscribe_text(label_topic(name_, label), [this](const std::string& m) { on_message(m); });
    for (const std::string& s : wiring_.senders[name_]) link_->advertise_text(ack_topic(s), false);
    for (const auto& [receiver, label] : wiring_.sends[name_]) {
      link_->advertise_text(label_topic(receiver, label), false);
      if (!ready_.count(receiver)) {
        ready_[receiver] = json::object();
        link_->subscribe_text(ready_topic(receiver), [this, receiver = receiver](const std::string& m) {
          ready_[receiver] = json::parse(m, nullptr, false);
          take_state(ready_[receiver]);
        });
      }
    }
    link_->subscribe_text(ack_topic(name_), [this](const std::string& m) {
      const json j = json::parse(m, nullptr, false);
      take_state(j);
      if (j.is_object() && j.contains("seq")) acks_[j["seq"].get<std::uint64_t>()] = j.value("accepted", false);
    });
  }

  // Every topic of the rendezvous and the joint states connected to every node that will use it.
  bool wait_for_connections() {
    const double give_up = link_->now() + 30.0;
    while (link_->ok() && link_->now() < give_up) {
      bool up = link_->subscribers(joint_states_topic(name_)) >= static_cast<int>(system_.size()) - 1;
      for (const std::string& s : wiring_.senders[name_]) up = up && link_->subscribers(ack_topic(s)) >= 1;
      for (const auto& [receiver, label] : wiring_.sends[name_])
        if (wiring_.receives[receiver].count(label)) up = up && link_->subscribers(label_topic(receiver, label)) >= 1;
      if (!wiring_.senders[name_].empty()) up = up && link_->subscribers(ready_topic(name_)) >= 1;
      if (up) return true;
      link_->spin_once();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  // Publishes the own state variables and frames now; remembers the stamp (the frames a payload is in).
  void publish_state() {
    const double stamp = link_->now();
    std::vector<double> xs;
    for (const std::string& v : own_) xs.push_back(state_.count(name_ + "." + v) ? state_.at(name_ + "." + v) : NAN);
    link_->publish_joint_state(joint_states_topic(name_), own_, xs, stamp);
    link_->broadcast(frames(), stamp);
    stamp_ = stamp;
    ++samples_;
  }

  std::vector<ros_link::FrameTransform> frames() {
    std::vector<ros_link::FrameTransform> out;
    const frontend::ResolvedProcess* rp = info_.process(name_);
    if (!rp) return out;
    geometry::ModelEvaluator ev(info_, state_);
    frontend::Diagnostic err;
    const auto root = ev.frame(name_, std::string(frontend::kRootFrame), &err);
    if (!root) return out;
    std::string parent = "world";
    Eigen::Isometry3d parent_pose = Eigen::Isometry3d::Identity();
    if (!rp->parent.empty()) {
      const auto p = ev.frame(rp->parent, rp->mount.empty() ? std::string(frontend::kRootFrame) : rp->mount, &err);
      if (p) {
        parent = tf_name(rp->parent, rp->mount.empty() ? std::string(frontend::kRootFrame) : rp->mount);
        parent_pose = *p;
      }
    }
    out.push_back(transform_of(parent, tf_name(name_, std::string(frontend::kRootFrame)), parent_pose.inverse() * *root));
    for (const frontend::FrameDecl* f : rp->type->frames) {
      if (f->name.text == frontend::kRootFrame) continue;
      if (const auto pose = ev.frame(name_, f->name.text, &err))
        out.push_back(transform_of(tf_name(name_, std::string(frontend::kRootFrame)), tf_name(name_, f->name.text), root->inverse() * *pose));
    }
    return out;
  }

  // Waits one sample (--dt on the ROS clock) while the callbacks run; the frames and state stay published.
  void idle_sample() {
    link_->spin_once();
    const double next = link_->now() + std::max(opt_.dt * opt_.time_scale, kMinPeriod);
    while (link_->ok() && link_->now() < next) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      link_->spin_once();
    }
    publish_state();
  }

  void check_ok() {
    if (!link_->ok()) throw Stopped{};
  }

  // --- the program ---------------------------------------------------------------------------------

  void exec(const frontend::Stmt& s) {
    check_ok();
    switch (s.kind) {
      case frontend::StmtKind::Skip:
      case frontend::StmtKind::Checkpoint:
        return;
      case frontend::StmtKind::Block:
        for (const frontend::StmtPtr& t : s.stmts) exec(*t);
        return;
      case frontend::StmtKind::Assign: {
        DataValue v = data_.evaluate(*s.value, store_, state_);
        event(EventKind::Step, frontend::statement_summary(s) + "  -> " + to_text(v), where(s));
        data_.assign(*s.target, std::move(v), store_);
        return;
      }
      case frontend::StmtKind::Print: {
        std::string text;
        for (const frontend::ExprPtr& a : s.args) {
          if (!text.empty()) text += ' ';
          text += to_text(data_.evaluate(*a, store_, state_));
        }
        event(EventKind::Print, text, where(s));
        return;
      }
      case frontend::StmtKind::If:
        if (data_.truth(*s.cond, store_, state_)) exec(*s.body);
        else if (s.else_body) exec(*s.else_body);
        return;
      case frontend::StmtKind::While:
        while (data_.truth(*s.cond, store_, state_)) exec(*s.body);
        return;
      case frontend::StmtKind::Exit:
        event(EventKind::Terminate, frontend::statement_summary(s), where(s));
        throw Terminated{};
      case frontend::StmtKind::Motion:
        motion(s);
        return;
      case frontend::StmtKind::Send:
        send(s);
        return;
      case frontend::StmtKind::Receive:
        receive(s);
        return;
    }
  }

  std::optional<ActiveMotion> begin(const frontend::Stmt& s, bool waiting) {
    std::vector<const frontend::Expr*> args;
    for (const frontend::ExprPtr& a : s.args) args.push_back(a.get());
    std::string error;
    auto m = begin_motion(info_, name_, s.name, args, waiting, data_, store_, state_, model_now(), opt_.eps, &error);
    if (!m) throw std::runtime_error(error.empty() ? "the motion " + s.name + " cannot be started" : error);
    m->label = s.label;
    return m;
  }

  void follow_to(const ActiveMotion& m, double s) {
    frontend::Diagnostics diags;
    std::string error;
    if (!follow(info_, m, s, state_, diags, &error)) throw std::runtime_error(error);
  }

  void motion(const frontend::Stmt& s) {
    ActiveMotion m = *begin(s, false);
    status("in-motion", &s);
    event(EventKind::MotionStart, m.text, where(s));
    std::vector<Finding> found;
    monitor_.at_start(m, state_, found);
    report(found);
    const double t_end = m.t_start + m.duration;
    while (true) {
      check_ok();
      const double t = model_now();
      if (t >= t_end) break;
      follow_to(m, (t - m.t_start) / m.duration);
      found.clear();
      monitor_.during(m, state_, found);
      report(found);
      idle_sample();
    }
    follow_to(m, 1.0);
    found.clear();
    monitor_.at_end(m, state_, found);
    report(found);
    publish_state();
    event(EventKind::MotionEnd, m.text + " ends", "");
    state_line();
    status("running");
  }

  void send(const frontend::Stmt& s) {
    json values = json::array();
    std::string payload;
    for (const frontend::ExprPtr& a : s.args) {
      const DataValue v = data_.evaluate(*a, store_, state_);
      values.push_back(value_json(v));
      payload += (payload.empty() ? "" : ", ") + to_text(v);
    }
    const std::string& receiver = s.name;
    status("send-blocked", &s, "waits for " + receiver + " to receive " + s.message, {{"to", receiver}, {"label", s.message}});
    publish_state();
    while (true) {
      // Until the receiver accepts this label from us, under some epoch.
      std::int64_t epoch = -1;
      while (epoch < 0) {
        check_ok();
        const json& r = ready_[receiver];
        if (r.is_object() && r.contains("labels")) {
          bool accepts = false;
          for (const json& l : r["labels"]) accepts = accepts || l == s.message;
          const std::string only = r.value("sender", "");
          if (accepts && (only.empty() || only == name_)) epoch = r["epoch"].get<std::int64_t>();
        }
        if (epoch < 0) idle_sample();
      }
      const std::uint64_t seq = ++seq_;
      const json message{{"from", name_}, {"seq", seq}, {"epoch", epoch}, {"label", s.message}, {"values", values},
                         {"stamp", stamp_}, {"frame", tf_name(name_, std::string(frontend::kRootFrame))}, {"state", own_state()}};
      link_->publish_text(label_topic(receiver, s.message), message.dump());
      double resend = link_->now() + kAckTimeout;
      while (!acks_.count(seq)) {
        check_ok();
        if (link_->now() > resend) {
          link_->publish_text(label_topic(receiver, s.message), message.dump());  // answered once (seq)
          resend = link_->now() + kAckTimeout;
        }
        link_->spin_once();
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (acks_.at(seq)) break;
      // Another sender was first: wait for the receiver's next epoch.
      while (ready_[receiver].is_object() && ready_[receiver].value("epoch", std::int64_t{-1}) == epoch) {
        check_ok();
        idle_sample();
      }
    }
    event(EventKind::Step, frontend::statement_summary(s) + ": " + receiver + " takes it", where(s));
    status("running");
  }

  void on_message(const std::string& text) {
    const json m = json::parse(text, nullptr, false);
    if (!m.is_object() || !m.contains("from") || !m.contains("seq")) return;
    const std::string from = m["from"];
    const std::uint64_t seq = m["seq"];
    const auto key = std::make_pair(from, seq);
    bool accepted = false;
    if (const auto seen = answered_.find(key); seen != answered_.end()) {
      accepted = seen->second;
    } else {
      accepted = accepting_ && !message_ && m.value("epoch", std::int64_t{-1}) == epoch_ && accepts_.count(m.value("label", "")) &&
                 (!only_sender_ || *only_sender_ == from);
      if (accepted) {
        message_ = m;
        accepting_ = false;
      }
      answered_[key] = accepted;
    }
    if (accepted) take_state(m);
    if (wiring_.senders[name_].count(from))
      link_->publish_text(ack_topic(from), json{{"from", name_}, {"seq", seq}, {"accepted", accepted}, {"state", own_state()}}.dump());
  }

  void receive(const frontend::Stmt& s) {
    accepts_.clear();
    json labels = json::array();
    for (const frontend::ReceiveCase& c : s.cases) {
      accepts_.insert(c.message);
      labels.push_back(c.message);
    }
    only_sender_ = s.sender;
    message_.reset();
    ++epoch_;
    accepting_ = true;
    ActiveMotion m = *begin(s, true);
    m.duration = 1.0;  // a waiting motion reaches its target after one time unit and holds it
    status("receiving", &s, "waits for " + std::string(labels.dump()), {{"labels", labels}, {"sender", s.sender.value_or("")}});
    event(EventKind::MotionStart, m.text + " (waiting)", where(s));
    std::vector<Finding> found;
    monitor_.at_start(m, state_, found);
    report(found);
    publish_state();
    link_->publish_text(ready_topic(name_),
                        json{{"epoch", epoch_}, {"labels", labels}, {"sender", s.sender.value_or("")}, {"state", own_state()}}.dump());
    while (!message_) {
      check_ok();
      follow_to(m, (model_now() - m.t_start) / m.duration);
      found.clear();
      monitor_.during(m, state_, found);
      report(found);
      idle_sample();
    }
    link_->publish_text(ready_topic(name_), json{{"epoch", epoch_}, {"labels", json::array()}}.dump());
    publish_state();
    const json msg = *message_;
    const std::string label = msg["label"];
    const frontend::ReceiveCase* chosen = nullptr;
    for (const frontend::ReceiveCase& c : s.cases)
      if (c.message == label) chosen = &c;
    // The payload in our root frame: points and vectors through tf2, from the sender's frames at the send.
    std::string payload;
    const json& values = msg["values"];
    for (std::size_t i = 0; i < values.size(); ++i) {
      DataValue v = value_of(values[i]);
      if (v.kind == DataValue::Kind::Point || v.kind == DataValue::Kind::Vector) {
        std::string error;
        const auto shifted = link_->transform(v.kind == DataValue::Kind::Point, {v.xyz.x(), v.xyz.y(), v.xyz.z()},
                                              msg.value("frame", ""), msg.value("stamp", 0.0),
                                              tf_name(name_, std::string(frontend::kRootFrame)), stamp_, "world",
                                              kTransformTimeout, &error);
        if (!shifted) throw std::runtime_error("the payload of " + label + " from " + msg.value("from", "") + " cannot be shifted by tf2: " + error);
        v.xyz = Eigen::Vector3d((*shifted)[0], (*shifted)[1], (*shifted)[2]);
      }
      payload += (payload.empty() ? "" : ", ") + to_text(v);
      if (chosen && i < chosen->params.size()) store_[chosen->params[i]] = std::move(v);
    }
    event(EventKind::MotionEnd, m.text + " ends", "");
    event(EventKind::Step, "receives " + label + "(" + payload + ") from " + msg.value("from", ""), where(s));
    status("running");
    if (chosen) exec(*chosen->body);
  }

  const frontend::ModelInfo& info_;
  const checker::SystemSpec& system_;
  const checker::ProcessSpec& self_;
  std::string name_;
  const RosOptions& opt_;
  std::ostream& out_;
  ProgramData data_;
  Store store_;
  Monitor monitor_;
  RosWiring wiring_;
  std::unique_ptr<ros_link::Link> link_;
  geometry::StateValues state_;
  std::vector<std::string> own_;
  double t0_ = 0;
  double stamp_ = 0;
  std::uint64_t samples_ = 0;
  std::set<std::string> reported_;
  std::map<std::string, double> seen_;  // other process -> the stamp of the newest state we hold of it
  // The sender's side.
  std::uint64_t seq_ = 0;
  std::map<std::string, json> ready_;        // receiver -> its latest readiness
  std::map<std::uint64_t, bool> acks_;       // seq -> accepted
  // The receiver's side.
  std::int64_t epoch_ = 0;
  bool accepting_ = false;
  std::set<std::string> accepts_;
  std::optional<std::string> only_sender_;
  std::optional<json> message_;
  std::map<std::pair<std::string, std::uint64_t>, bool> answered_;
};

}  // namespace

int run_ros_node(const frontend::ModelInfo& info, const checker::SystemSpec& system, const std::string& process,
                 const RosOptions& options, std::istream& control, std::ostream& out) {
  for (const checker::ProcessSpec& p : system) {
    if (p.name != process || !p.program) continue;
    Node node(info, system, p, options, out);
    return node.run(control);
  }
  out << json{{"type", "error"}, {"message", "no process " + process + " with a program"}}.dump() << std::endl;
  return 2;
}

}  // namespace pgcd::runtime
