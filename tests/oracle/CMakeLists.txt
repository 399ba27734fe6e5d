# The semantic oracle (oracle.h): an independent judge of `pgcd-mc --collisions`.
#   pgcd_oracle    - the oracle and the random model generator. It links pgcd_kinematics (the numeric
#                    evaluator and point membership: frontend and Eigen only), not pgcd_geometry, so that
#                    it shares no code with the VC generation, the symbolic model, the solver or the
#                    discharge.
#   pgcd-oracle    - the driver: pgcd-mc's verdict against random executions (bench/oracle/run.sh).
#   oracle_tests   - unit tests of the oracle itself (it finds what it must, and nothing on safe models).
#   oracle_short   - ctest, label `oracle`: every model in models/ and 20 random models; fails on any
#                    disagreement that tests/oracle/known_bugs.txt does not list.
add_library(pgcd_oracle STATIC
  oracle.cpp
  model_generator.cpp
)
target_include_directories(pgcd_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgcd_oracle PUBLIC pgcd_kinematics)

add_executable(pgcd-oracle oracle_main.cpp)
target_link_libraries(pgcd-oracle PRIVATE pgcd_oracle nlohmann_json::nlohmann_json)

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
