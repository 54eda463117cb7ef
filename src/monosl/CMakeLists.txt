add_subdirectory(core)
add_subdirectory(triangulate)
add_subdirectory(sim)
