# The sound solver of the verification conditions: formula DAG, outward-rounded intervals,
# branch-and-prune, and a Ceres local search for witness candidates (only in src/ceres_search.cpp: no
# Ceres header reaches a public header). Interval code needs -frounding-math.
find_package(Ceres REQUIRED)

add_library(pgcd_solver
  src/interval.cpp
  src/formula.cpp
  src/trig_inverse.cpp
  src/solver.cpp
  src/sub_dag.cpp
  src/ceres_search.cpp
  src/smt2.cpp
)
target_include_directories(pgcd_solver PUBLIC include)
target_link_libraries(pgcd_solver PRIVATE Ceres::ceres)
# Every TU doing interval arithmetic (also the users of the inline parts of the headers) must not let the
# compiler assume round-to-nearest constant folding of rounded operations: PUBLIC.
target_compile_options(pgcd_solver PUBLIC -frounding-math)
# The error-free transformations (TwoSum, fma remainders) must not be contracted into fused operations.
target_compile_options(pgcd_solver PRIVATE -ffp-contract=off)
