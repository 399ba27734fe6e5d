# pgcd-run's library: the programs executed concretely (SEMANTICS §3 through the checker's semantics seam),
# motions given a concrete behaviour, and a monitor that judges every sample. It uses the frontend, the
# checker and the geometry (the numeric evaluator, exact separation), never the VC code. Ceres is confined
# to src/nearest_post.cpp.
find_package(Ceres REQUIRED)

add_library(pgcd_runtime
  src/program_data.cpp
  src/monitor.cpp
  src/simulator.cpp
  src/motion_behaviour.cpp
  src/concrete_shapes.cpp
  src/nearest_post.cpp
  src/html_report.cpp
)
target_include_directories(pgcd_runtime PUBLIC include PRIVATE src)
target_link_libraries(pgcd_runtime PUBLIC pgcd_frontend pgcd_checker pgcd_kinematics pgcd_separation Eigen3::Eigen
  PRIVATE Ceres::ceres)
