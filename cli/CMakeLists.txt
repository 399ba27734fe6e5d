# pgcd_cli: option parsing, the commands, and the text / JSON reports. No checking logic lives here.
add_library(pgcd_cli
  src/options.cpp
  src/inputs.cpp
  src/text_report.cpp
  src/json_report.cpp
  src/collisions_report.cpp
  src/run.cpp
)
target_include_directories(pgcd_cli PUBLIC include PRIVATE src)
target_link_libraries(pgcd_cli
  PUBLIC pgcd_frontend pgcd_checker pgcd_geometry
  PRIVATE Boost::program_options nlohmann_json::nlohmann_json)
target_compile_definitions(pgcd_cli PRIVATE PGCD_VERSION="${PROJECT_VERSION}")

add_executable(pgcd-mc main.cpp)
target_link_libraries(pgcd-mc PRIVATE pgcd_cli)

# pgcd-run: the embedded simulator's command line (runtime/ does the work).
add_library(pgcd_run_cli src/run_simulator.cpp)
target_include_directories(pgcd_run_cli PUBLIC include PRIVATE src)
target_link_libraries(pgcd_run_cli PUBLIC pgcd_cli pgcd_runtime PRIVATE Boost::program_options nlohmann_json::nlohmann_json)

add_executable(pgcd-run run_main.cpp)
target_link_libraries(pgcd-run PRIVATE pgcd_run_cli)
