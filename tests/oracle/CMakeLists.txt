# The semantic oracle (oracle.h): an independent judge of `pgcd-mc --collisions`.
#   pgcd_oracle    - the oracle and the random model generator. It links pgcd_kinematics (the numeric
#                    evaluator and point membership: frontend and Eigen only), not pgcd_geometry, so that
#                    it shares no code with the VC generation, the symbolic model, the solver or the
#                    discharge.
#   pgcd-oracle    - the driver: pgcd-mc's verdict against random executions (bench/oracle/run.sh).
#   oracle_tests   - unit tests of the oracle itself (it finds what it must, and nothing on safe models).
#   oracle_short   - ctest, label `oracle`: every model in models/ and 20 random models; fails on any
#                    disagreement that tests/oracle/known_bugs.txt does not list.
#   pgcd_run_oracle - the runtime property (issue 14, run_oracle.h): pgcd-run's JSON classified against a
#                    proved model (eligible runs, disagreements). JSON only: no model code at all.
#   run_oracle_tests - unit tests of that classifier on fabricated runs (label oracle).
#   oracle_run_short - ctest, label `oracle`: the property end to end on a few models of the provable
#                    profile and models/ (pgcd-mc proves them, pgcd-run runs them, 3 seeds each).
#   oracle_run_control - ctest, label `oracle`: --run-refuted on a head-on collision (run_fixtures/head-on.pgcdm):
#                    pgcd-mc refutes it and all 3 runs must show the collision (pgcd-run's JSON as the
#                    classifier reads it).
#   oracle_run_detects, oracle_run_ineligible - ctests of the wiring with a stand-in pgcd-mc (/bin/true: "proved")
#                    and a stand-in pgcd-run (fake_pgcd_run.sh printing a fixture of run_fixtures/): a fabricated
#                    eligible run with a collision must be a RUN DISAGREEMENT (exit 1), one that leaves its
#                    inv first must not.
add_library(pgcd_oracle STATIC
  oracle.cpp
  model_generator.cpp
)
target_include_directories(pgcd_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgcd_oracle PUBLIC pgcd_kinematics)

add_library(pgcd_run_oracle STATIC run_oracle.cpp)
target_include_directories(pgcd_run_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgcd_run_oracle PUBLIC nlohmann_json::nlohmann_json)

add_executable(pgcd-oracle oracle_main.cpp)
target_link_libraries(pgcd-oracle PRIVATE pgcd_oracle pgcd_run_oracle nlohmann_json::nlohmann_json)

add_executable(run_oracle_tests run_oracle_test.cpp)
target_link_libraries(run_oracle_tests PRIVATE pgcd_run_oracle GTest::gtest_main)
gtest_discover_tests(run_oracle_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS oracle)

add_executable(oracle_tests oracle_test.cpp)
target_compile_definitions(oracle_tests PRIVATE PGCD_SOURCE_ROOT="${PGCD_SOURCE_ROOT}")
target_link_libraries(oracle_tests PRIVATE pgcd_oracle GTest::gtest_main)
gtest_discover_tests(oracle_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS oracle)

file(GLOB PGCD_ORACLE_MODELS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/*/*.pgcdm)
list(FILTER PGCD_ORACLE_MODELS EXCLUDE REGEX "/models/robots/")
file(GLOB PGCD_ORACLE_FOUND CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/found/*.pgcdm)
if(TARGET pgcd-mc)
  add_test(NAME oracle_short
           COMMAND pgcd-oracle --cli $<TARGET_FILE:pgcd-mc> --random 20 --first-seed 1 --executions 3 --rounds 8
                   --timeout 8 --known ${CMAKE_CURRENT_SOURCE_DIR}/known_bugs.txt
                   ${PGCD_ORACLE_MODELS} ${PGCD_ORACLE_FOUND})
  set_tests_properties(oracle_short PROPERTIES LABELS oracle TIMEOUT 300)
endif()

# The runtime property (issue 14). A stand-in pgcd-mc that proves everything (/bin/true) and a stand-in
# pgcd-run that prints a fabricated run: the wiring from pgcd-run's JSON to a RUN DISAGREEMENT can fail.
set(PGCD_FAKE_RUN ${CMAKE_CURRENT_SOURCE_DIR}/fake_pgcd_run.sh)
set(PGCD_RUN_FIXTURES ${CMAKE_CURRENT_SOURCE_DIR}/run_fixtures)
add_test(NAME oracle_run_detects
         COMMAND pgcd-oracle --cli /bin/true --run ${PGCD_FAKE_RUN} --executions 0 --run-seeds 2
                 ${PROJECT_SOURCE_DIR}/models/durations/model.pgcdm)
set_tests_properties(oracle_run_detects PROPERTIES LABELS oracle TIMEOUT 60 WILL_FAIL TRUE
                     ENVIRONMENT PGCD_FAKE_RUN_JSON=${PGCD_RUN_FIXTURES}/eligible-collision.json)
add_test(NAME oracle_run_detects_message
         COMMAND pgcd-oracle --cli /bin/true --run ${PGCD_FAKE_RUN} --executions 0 --run-seeds 2
                 ${PROJECT_SOURCE_DIR}/models/durations/model.pgcdm)
set_tests_properties(oracle_run_detects_message PROPERTIES LABELS oracle TIMEOUT 60
                     ENVIRONMENT PGCD_FAKE_RUN_JSON=${PGCD_RUN_FIXTURES}/eligible-collision.json
                     PASS_REGULAR_EXPRESSION "RUN DISAGREEMENT: pgcd-mc proves .*model.pgcdm.*run_disagreements=2 ")
add_test(NAME oracle_run_ineligible
         COMMAND pgcd-oracle --cli /bin/true --run ${PGCD_FAKE_RUN} --executions 0 --run-seeds 2
                 ${PROJECT_SOURCE_DIR}/models/durations/model.pgcdm)
set_tests_properties(oracle_run_ineligible PROPERTIES LABELS oracle TIMEOUT 60
                     ENVIRONMENT PGCD_FAKE_RUN_JSON=${PGCD_RUN_FIXTURES}/ineligible-inv-then-collision.json
                     PASS_REGULAR_EXPRESSION "runs=2 .*run_eligible=0 .*run_disagreements=0 .*run_ineligible=2 run_ineligible_inv=2 ")
if(TARGET pgcd-mc AND TARGET pgcd-run)
  add_test(NAME oracle_run_short
           COMMAND pgcd-oracle --cli $<TARGET_FILE:pgcd-mc> --cli-jobs 1 --run $<TARGET_FILE:pgcd-run> --run-seeds 3
                   --profile provable --random 3 --first-seed 17 --executions 0 --timeout 8 --run-timeout 20 --run-dt 0.02
                   --known ${CMAKE_CURRENT_SOURCE_DIR}/known_bugs.txt
                   ${PROJECT_SOURCE_DIR}/models/durations/model.pgcdm)
  set_tests_properties(oracle_run_short PROPERTIES LABELS oracle TIMEOUT 60)
  # The control with the real tools: a head-on collision that pgcd-mc refutes and pgcd-run must show in
  # every (eligible) run; it fails if pgcd-run's JSON stops saying so in the shape the classifier reads.
  add_test(NAME oracle_run_control
           COMMAND pgcd-oracle --cli $<TARGET_FILE:pgcd-mc> --cli-jobs 1 --run $<TARGET_FILE:pgcd-run> --run-refuted
                   --executions 0 --timeout 20 ${PGCD_RUN_FIXTURES}/head-on.pgcdm)
  set_tests_properties(oracle_run_control PROPERTIES LABELS oracle TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "refuted=1 .*control_runs=3 control_ineligible=0 control_violating_runs=3 control_violating_models=1 ")
endif()
