# Models and combinations -> frames, footprints and (issues 6 and 7) verification conditions.
# Eigen evaluates frames; CGAL and Ceres will be confined to a few .cpp files here.
add_library(pgcd_geometry
  src/evaluator.cpp
  src/shape_membership.cpp
  src/model_state.cpp
  src/show.cpp
)
target_include_directories(pgcd_geometry PUBLIC include PRIVATE src)
target_link_libraries(pgcd_geometry PUBLIC pgcd_frontend pgcd_checker Eigen3::Eigen)

# The verification-condition solver (issue 6), a library of its own.
add_subdirectory(solver)
