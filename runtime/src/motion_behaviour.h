// The concrete behaviour of a motion, shared by the embedded simulator and the ROS nodes: the arguments
// of a motion call evaluated from the program's data (points read in the parameter's frame when written
// out, in the root frame when held), its duration, and where its modified variables go: each along its
// trajectory where the motion has one, the rest linearly to the post-state nearest to the start.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "monitor.h"
#include "pgcd/frontend/ast.h"
#include "pgcd/frontend/diagnostics.h"
#include "pgcd/frontend/model_check.h"
#include "pgcd/geometry/model_state.h"
#include "program_data.h"

namespace pgcd::runtime {

// The world pose of process `process`'s root frame in `state` (identity when it cannot be evaluated).
Eigen::Isometry3d root_frame(const frontend::ModelInfo& info, const geometry::StateValues& state, const std::string& process);

// Starts motion `motion` of `process` at `t_start` from `state`, called with `args` (the statement's
// arguments, evaluated with `data` and `store`). A waiting motion gets no duration here (its caller sets
// it). Nullopt, with the reason in `error`, when the call cannot be run (a wrong argument, no positive
// duration, no post-state to go to). Throws DataError as ProgramData does.
std::optional<ActiveMotion> begin_motion(const frontend::ModelInfo& info, const std::string& process,
                                         const std::string& motion, const std::vector<const frontend::Expr*>& args,
                                         bool waiting, const ProgramData& data, const Store& store,
                                         const geometry::StateValues& state, double t_start, double eps,
                                         std::string* error);

// Moves `m`'s modified variables in `state` to where they stand at normalised time s in [0, 1]. False
// when a trajectory cannot be evaluated; its diagnostic then goes to `diags` and the reason to `error`.
bool follow(const frontend::ModelInfo& info, const ActiveMotion& m, double s, geometry::StateValues& state,
            frontend::Diagnostics& diags, std::string* error);

}  // namespace pgcd::runtime
