# AST -> control-flow automata -> state space -> verdicts and motion-primitive combinations.
add_library(pgcd_checker
  src/check_result.cpp
  src/value.cpp
  src/exact_time.cpp
  src/cfa.cpp
  src/data_analysis.cpp
  src/model.cpp
  src/state.cpp
  src/state_store.cpp
  src/state_tree.cpp
  src/parent_index.cpp
  src/transitions.cpp
  src/combinations.cpp
  src/por.cpp
  src/local_chains.cpp
  src/state_origins.cpp
  src/explorer.cpp
  src/properties.cpp
  src/trace.cpp
  src/check.cpp
  src/check_options.cpp
  src/semantics.cpp
  src/promela_emitter.cpp
  src/motion_paths.cpp
  src/system.cpp
)
target_include_directories(pgcd_checker PUBLIC include PRIVATE src)
target_link_libraries(pgcd_checker PUBLIC pgcd_frontend PRIVATE TBB::tbb Threads::Threads)
