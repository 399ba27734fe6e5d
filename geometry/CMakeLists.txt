# Models and combinations -> frames, footprints and verification conditions. Three libraries besides
# this one: kinematics (the model at one concrete state: frontend and Eigen only), the solver (nothing
# of ours) and separation (the one CGAL translation unit). pgcd_geometry builds and discharges the VCs:
# it uses the frontend, the checker's combinations, kinematics, the solver and separation. Ceres is
# confined to the solver's witness search.

# The model evaluated at one state, and --show.
add_subdirectory(kinematics)

# The verification-condition solver, a library of its own.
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
  src/symbolic.cpp
  src/enclosure.cpp
  src/substitution.cpp
  src/broad_phase.cpp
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
target_link_libraries(pgcd_geometry PUBLIC pgcd_frontend pgcd_checker pgcd_kinematics pgcd_solver pgcd_separation Eigen3::Eigen
  PRIVATE TBB::tbb)
