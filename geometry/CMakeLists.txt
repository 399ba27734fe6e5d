# Combinations -> verification conditions -> proved / refuted / unknown (issues 6 and 7).
# Until the solver lands this target carries only its public contract; nothing in the tool calls it,
# so no verdict depends on it. CGAL and Ceres will be confined to a few .cpp files here.
add_library(pgcd_geometry INTERFACE)
target_include_directories(pgcd_geometry INTERFACE include)
target_link_libraries(pgcd_geometry INTERFACE pgcd_checker)
