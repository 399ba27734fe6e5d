// The pgcd-run command line: runs a model's programs in the embedded simulator (pgcd/runtime/simulation.h)
// and prints the event log, or one JSON result with --json. Exit codes as pgcd-mc's (run.h): 0 the run
// ended (every process terminated, or --until reached) with no violation, 1 a violation or a run-time
// deadlock, 2 usage or input error, 3 a limit, or a monitor check that has no exact answer.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace pgcd::cli {

// `node_program`: the pgcd-run executable that --backend ros starts once per process (the main passes
// its own path). Empty, as when the command runs inside another program (a test), --backend ros is a
// usage error: starting that other program as a ROS node would run it again.
int run_simulator(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                  const std::string& node_program = "");
int run_simulator(int argc, char** argv);

}  // namespace pgcd::cli
