# Tests of the verification-condition solver: outward rounding, MPFR-checked enclosures of the
# elementary functions, and branch-and-prune verdicts cross-checked by sampling.
find_library(PGCD_MPFR_LIBRARY mpfr REQUIRED)
find_library(PGCD_GMP_LIBRARY gmp REQUIRED)
find_path(PGCD_MPFR_INCLUDE mpfr.h REQUIRED)

add_executable(solver_tests
  interval_test.cpp
  enclosure_mpfr_test.cpp
  formula_test.cpp
  corpus.cpp
  solver_test.cpp
  sampling_test.cpp
  contract_test.cpp
  sub_dag_test.cpp
)
target_include_directories(solver_tests PRIVATE ${PGCD_MPFR_INCLUDE} ${PROJECT_SOURCE_DIR}/geometry/solver/src)
target_link_libraries(solver_tests PRIVATE pgcd_solver ${PGCD_MPFR_LIBRARY} ${PGCD_GMP_LIBRARY}
  GTest::gtest_main)
# >= 10^6 MPFR-checked samples in Release; the sanitizer build checks a tenth of them.
if(PGCD_SANITIZE)
  target_compile_definitions(solver_tests PRIVATE PGCD_SOLVER_SAMPLE_DIVISOR=10)
else()
  target_compile_definitions(solver_tests PRIVATE PGCD_SOLVER_SAMPLE_DIVISOR=1)
endif()
gtest_discover_tests(solver_tests DISCOVERY_TIMEOUT 60)

# Agreement with Z3 on random polynomial formulas (Debian's libz3-dev, installed by scripts/install-deps.sh).
find_library(PGCD_Z3_LIBRARY z3 REQUIRED)
find_path(PGCD_Z3_INCLUDE z3++.h REQUIRED)
target_sources(solver_tests PRIVATE z3_agreement_test.cpp)
target_include_directories(solver_tests SYSTEM PRIVATE ${PGCD_Z3_INCLUDE})
target_link_libraries(solver_tests PRIVATE ${PGCD_Z3_LIBRARY})
