# pgcd_kinematics: the model evaluated at one concrete state (frames, points, footprints as placed
# shapes, exact point membership, certified membership in hulls) and --show. It uses the frontend and
# Eigen only: no checker, no solver, no CGAL, so what evaluates a model numerically (the witness
# re-check, the semantic oracle, a runtime) does not pull the verification in.
add_library(pgcd_kinematics
  src/evaluator.cpp
  src/shape_membership.cpp
  src/hull_membership.cpp
  src/ball_polytope.cpp
  src/model_state.cpp
  src/show.cpp
  src/outline.cpp
)
target_include_directories(pgcd_kinematics PUBLIC include)
target_link_libraries(pgcd_kinematics PUBLIC pgcd_frontend Eigen3::Eigen)
