// The runtime's only contact with ROS 1 (roscpp, tf2_ros, sensor_msgs, rosbag). ROS 1's message headers do
// not compile as C++20, so this library is built as C++17 and its interface uses only the standard library:
// the nodes and the coordinator of the ROS backend (ros_backend.h) are C++20 code on top of it.
//
// Contract: one Link per OS process (roscpp allows one node per process). Callbacks run inside spin_once(),
// on the caller's thread; tf2's listener receives on its own thread.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pgcd::runtime::ros_link {

// A transform of tf2: `child`'s pose in `parent`.
struct FrameTransform {
  std::string parent, child;
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> qxyzw{0, 0, 0, 1};
};

class Link {
 public:
  // Starts this OS process's node `name` in namespace `ns` ("/Cart"), on the master of ROS_MASTER_URI.
  // Null, with the reason in `error`, when no master answers within `timeout` wall seconds.
  static std::unique_ptr<Link> start(const std::string& ns, const std::string& name, double timeout, std::string* error);
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  bool ok() const;        // false once the node is asked to stop (SIGINT, a master shutdown)
  void spin_once();       // runs the callbacks that have arrived
  double now() const;     // ROS time, seconds

  // std_msgs/String topics (the rendezvous and the readiness of receivers carry JSON text).
  void advertise_text(const std::string& topic, bool latched);
  void publish_text(const std::string& topic, const std::string& data);
  void subscribe_text(const std::string& topic, std::function<void(const std::string&)> callback);
  // sensor_msgs/JointState.
  void advertise_joint_states(const std::string& topic);
  void publish_joint_state(const std::string& topic, const std::vector<std::string>& names,
                           const std::vector<double>& positions, double stamp);
  // The callback gets the names, the positions and the message's stamp.
  void subscribe_joint_states(const std::string& topic,
                              std::function<void(const std::vector<std::string>&, const std::vector<double>&, double)> callback);
  // Connections: subscribers of a topic this node advertises, publishers of a topic it subscribes to.
  int subscribers(const std::string& topic) const;
  int publishers(const std::string& topic) const;

  // tf2: broadcasts `frames` stamped `stamp` on /tf.
  void broadcast(const std::vector<FrameTransform>& frames, double stamp);
  // A point (or vector) given in `source` at `source_stamp`, expressed in `target` at `target_stamp`,
  // through `fixed` (tf2's lookup between two times); waits up to `timeout` wall seconds for the frames.
  std::optional<std::array<double, 3>> transform(bool is_point, const std::array<double, 3>& value,
                                                 const std::string& source, double source_stamp,
                                                 const std::string& target, double target_stamp,
                                                 const std::string& fixed, double timeout, std::string* error);

  // rosbag: records every message of the given topics (and /tf) that this node receives, to `path`.
  bool record(const std::string& path, const std::vector<std::string>& text_topics,
              const std::vector<std::string>& joint_state_topics, std::string* error);
  void stop_recording();

  struct Impl;

 private:
  explicit Link(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pgcd::runtime::ros_link
