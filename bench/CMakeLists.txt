# Google Benchmark micro-benchmarks (*_benchmark.cpp, one executable); end-to-end comparisons against
# SPIN are scripts and tools in this folder too.
file(GLOB PGCD_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp")
add_executable(pgcd_bench ${PGCD_BENCH_SOURCES})
target_link_libraries(pgcd_bench PRIVATE pgcd_checker pgcd_geometry benchmark::benchmark_main)
target_compile_definitions(pgcd_bench PRIVATE PGCD_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")

# The differential fuzz driver (a plain executable, not a Google Benchmark): the oracle of
# tests/differential on many seeds. Needs the test tree (BUILD_TESTING), which builds the oracle.
if(TARGET pgcd_differential)
  add_executable(differential_fuzz differential_fuzz.cpp)
  target_link_libraries(differential_fuzz PRIVATE pgcd_differential)
endif()

# Where the explorer's states come from (issue 16): the explorer's StateOrigins counters on programs.
# It reads the checker's private headers on purpose (a measuring tool, not a user of the API).
add_executable(explorer_states explorer_states.cpp)
target_include_directories(explorer_states PRIVATE ${PROJECT_SOURCE_DIR}/checker/src)
target_link_libraries(explorer_states PRIVATE pgcd_checker pgcd_frontend)

# The SPIN comparison's reading of pan's output (spin_comparison/pan_result.py, used by run.sh).
if(BUILD_TESTING)
  find_program(PGCD_PYTHON3 python3)
  if(PGCD_PYTHON3)
    add_test(NAME spin_comparison_pan_result
             COMMAND ${PGCD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/spin_comparison/test_pan_result.py)
  endif()
endif()
