# Models and combinations -> frames, footprints and verification conditions (issues 6 and 7).
# Eigen evaluates frames at one state; symbolic.cpp builds solver terms; CGAL is confined to the one
# translation unit of pgcd_separation, Ceres to the solver's witness search.

# The verification-condition solver (issue 6), a library of its own.
add_subdirectory(solver)

# The only CGAL translation unit: exact separation of convex point sets (separation.h).
find_package(CGAL REQUIRED)
add_library(pgcd_separation src/separation.cpp)
target_include_directories(pgcd_separation PUBLIC include)
target_link_libraries(pgcd_separation PRIVATE CGAL::CGAL)
# GCC 12's middle-end reports a false "used uninitialized" inside CGAL's Access_coordinates_begin_3 at -O2
# with the sanitizers (system-header suppression does not reach optimiser warnings).
target_compile_options(pgcd_separation PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)

add_library(pgcd_geometry
  src/evaluator.cpp
  src/shape_membership.cpp
  src/model_state.cpp
  src/show.cpp
  src/symbolic.cpp
  src/enclosure.cpp
  src/substitution.cpp
  src/program_condition.cpp
  src/vc_generation.cpp
  src/vc_discharge.cpp
  src/verdict_audit.cpp
  src/witness_recheck.cpp
  src/collisions.cpp
  src/svg.cpp
  src/world_pictures.cpp
)
target_include_directories(pgcd_geometry PUBLIC include PRIVATE src)
target_link_libraries(pgcd_geometry PUBLIC pgcd_frontend pgcd_checker pgcd_solver pgcd_separation Eigen3::Eigen
  PRIVATE TBB::tbb)
