# The sound solver of the verification conditions (issue 6): formula DAG, outward-rounded intervals,
# branch-and-prune. No dependency beyond the standard library; interval code needs -frounding-math.
add_library(pgcd_solver
  src/interval.cpp
  src/formula.cpp
  src/solver.cpp
  src/smt2.cpp
)
target_include_directories(pgcd_solver PUBLIC include)
# Every TU doing interval arithmetic (also the users of the inline parts of the headers) must not let the
# compiler assume round-to-nearest constant folding of rounded operations: PUBLIC.
target_compile_options(pgcd_solver PUBLIC -frounding-math)
# The error-free transformations (TwoSum, fma remainders) must not be contracted into fused operations.
target_compile_options(pgcd_solver PRIVATE -ffp-contract=off)
