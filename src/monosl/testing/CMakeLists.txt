# Helpers for tests, benchmarks and the commands' --truth options: synthetic
# stripe images, rendered scenes with their truth, objects composited onto
# real photographs (an image model independent of the simulator), small test sensors, truth
# scoring. Never linked into a measuring library.
add_library(monosl_testing STATIC synthetic_stripes.cc circle_truth.cc photo_composite.cc postgres_server.cc)
target_include_directories(monosl_testing PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(monosl_testing PUBLIC monosl_core monosl_sim monosl_stripe monosl_circles nlohmann_json::nlohmann_json opencv::imgcodecs)
