// The ROS backend when the build has none (configured with -DPGCD_WITH_ROS=OFF): every entry says so.
#include <ostream>

#include "pgcd/runtime/ros_backend.h"

namespace pgcd::runtime {

bool ros_backend_built() { return false; }

SimulationResult run_over_ros(const checker::SystemSpec&, const RosOptions&, std::ostream&) {
  SimulationResult r;
  r.status = RunStatus::InputError;
  r.message = "this pgcd-run was built without the ROS backend (configure with -DPGCD_WITH_ROS=ON)";
  return r;
}

int run_ros_node(const frontend::ModelInfo&, const checker::SystemSpec&, const std::string&, const RosOptions&, std::istream&,
                 std::ostream& out) {
  out << "{\"type\":\"error\",\"message\":\"this pgcd-run was built without the ROS backend\"}" << std::endl;
  return 2;
}

}  // namespace pgcd::runtime
