// What the programs of a system can say to each other, read from their statements: the topics the ROS
// backend needs before the nodes start (every node connects all of them first, so no message is sent into
// a connection that is not up yet).
#pragma once

#include <map>
#include <set>
#include <string>
#include <utility>

#include "pgcd/checker/system.h"

namespace pgcd::runtime {

struct RosWiring {
  std::map<std::string, std::set<std::pair<std::string, std::string>>> sends;  // P -> (receiver, label)
  std::map<std::string, std::set<std::string>> receives;                     // P -> labels of its receives
  std::map<std::string, std::set<std::string>> senders;                      // R -> every process sending to it
};

RosWiring ros_wiring(const checker::SystemSpec& system);

// The topic names (ros_backend.h).
std::string label_topic(const std::string& receiver, const std::string& label);  // "/R/l"
std::string ready_topic(const std::string& receiver);                            // "/R/pgcd/ready"
std::string ack_topic(const std::string& sender);                                // "/S/pgcd/ack"
std::string joint_states_topic(const std::string& process);                      // "/P/joint_states"

}  // namespace pgcd::runtime
