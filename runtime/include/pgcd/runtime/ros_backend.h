// pgcd-run's ROS 1 backend: the programs of a model run as one ROS node per process, each in its own OS
// process and in the process's namespace (`/Cart/program`), as the paper's runtime did.
//
// - A label is a topic, `/R/l` for label l received by R. The rendezvous is synchronous on top of it:
//   a receiver announces on `/R/pgcd/ready` (latched) the labels it accepts now, under a fresh epoch; a sender
//   waits until R accepts its label, publishes the message (its sender, a sequence number, the epoch, the
//   payload and the stamp of its frames), and blocks until R's acknowledgement on `/S/pgcd/ack`. R accepts the
//   first message of the epoch and rejects the others (their senders wait for the next epoch); a message
//   seen twice is answered as the first time. So a message is never lost, duplicated, or taken by a
//   receiver that is not waiting for it.
// - tf2: every node broadcasts its frames from its state, the root frame relative to the parent's mount
//   (or `world`) and the other frames relative to the root (`Cart/root`, `Cart/bed`), at every sample.
//   A receive expresses point and vector payloads in its root frame through tf2's lookup between the
//   sender's frames at the send and its own now, not through the runtime's frame code.
// - Each node publishes its state variables as sensor_msgs/JointState on `/P/joint_states` at every sample
//   (--dt) while it runs, its motions behaving as in the simulator (motion_behaviour.h), and reads the
//   other processes' from theirs. Time is the ROS clock: one time unit lasts `time_scale` seconds.
// - Each node's monitor judges its own motions: pre and annotation at the start, inv at every sample,
//   post at the end. Collisions between processes are judged by the embedded simulator only (the nodes'
//   copies of each other's states are a sample apart in time).
//
// The coordinator (`pgcd-run MODEL --backend ros`) uses ROS_MASTER_URI when it is set and otherwise starts
// its own `rosmaster` on a free loopback port and stops it at the end; it starts the nodes, releases them
// together, prints their events, detects a run-time deadlock (every process left blocked with no
// rendezvous possible, for `quiet` seconds), and with `bag` records every topic of the run with rosbag.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "pgcd/checker/system.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/model_state.h"
#include "pgcd/runtime/simulation.h"

namespace pgcd::runtime {

struct RosOptions {
  double dt = 0.01;          // time units between two samples (joint states, tf, the monitor)
  double time_scale = 1.0;   // wall seconds per time unit
  double eps = 1e-9;
  std::optional<double> until;  // stop at this time
  bool keep_going = false;   // record every violation; otherwise the first one ends the run
  std::string bag;           // record the run to this bag file; empty: no recording
  double timeout = 600;      // wall seconds for the whole run, then a limit
  double quiet = 1.0;        // wall seconds that every process must stay blocked before it is a deadlock
  geometry::StateValues initial;
  // How to start one node: this program with these arguments, followed by `--ros-node P`.
  std::string executable;
  std::vector<std::string> node_arguments;
};

// Whether this build has the ROS backend (configured with PGCD_WITH_ROS, the default).
bool ros_backend_built();

// Runs the model over ROS (the coordinator). `progress` gets one line per phase (master, nodes, start).
// The nodes read the model themselves (each is pgcd-run with the same arguments), so it needs the programs only.
SimulationResult run_over_ros(const checker::SystemSpec& system, const RosOptions& options, std::ostream& progress);

// One node (the program of `process`): waits for `go T0` on `control`, runs, and writes its events,
// status and state as JSON lines on `out` until it is stopped (SIGINT). Returns the exit status of the OS
// process (0, or 2 when it cannot start).
int run_ros_node(const frontend::ModelInfo& info, const checker::SystemSpec& system, const std::string& process,
                 const RosOptions& options, std::istream& control, std::ostream& out);

}  // namespace pgcd::runtime
