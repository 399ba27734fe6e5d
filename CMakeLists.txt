cmake_minimum_required(VERSION 3.25)
# CGAL warns unless the build type is known before it is found.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

project(pgcd-mc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PGCD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PGCD_WERROR "Treat warnings as errors" OFF)
option(PGCD_BUILD_BENCH "Build the benchmark suite" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(PGCD_WERROR)
  add_compile_options(-Werror)
endif()
if(PGCD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12's -Wmaybe-uninitialized misfires on std::variant and std::function moves once the sanitizers
  # instrument them (the Release build keeps the warning, with -Werror).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GTest REQUIRED)
if(PGCD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(CTest)
include(GoogleTest)

# The pipeline: frontend -> checker -> geometry -> runtime, and the command lines on top. Each library uses only
# those before it (docs/architecture.md; tests/architecture checks the includes).
add_subdirectory(frontend)
add_subdirectory(checker)
add_subdirectory(geometry)
add_subdirectory(runtime)
add_subdirectory(cli)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(PGCD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
