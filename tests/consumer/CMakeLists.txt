# A program outside monosl's tree that uses the installed library the way a
# user's project would: find_package, two components, their targets. `make
# test` builds it against a staged install (tests/CMakeLists.txt) and runs it.
cmake_minimum_required(VERSION 3.22)
project(monosl_consumer LANGUAGES CXX)

find_package(monosl 0.2 REQUIRED COMPONENTS gapflush surface sim)

# The README's program.
add_executable(gauge gauge.cc)
target_link_libraries(gauge PRIVATE monosl::gapflush monosl::surface)

# A joint and a plane rendered by the virtual sensor and measured against their truth.
add_executable(measure_joint measure_joint.cc)
target_link_libraries(measure_joint PRIVATE monosl::gapflush monosl::surface monosl::sim)

# Every installed header in one program: none may need a header that was not installed.
get_target_property(include_dirs monosl::core INTERFACE_INCLUDE_DIRECTORIES)
list(GET include_dirs 0 include_dir)
file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/monosl/*.h)
list(TRANSFORM headers REPLACE "(.+)" "#include \"\\1\"\n")
string(JOIN "" text ${headers} "int main() { return 0; }\n")
file(CONFIGURE OUTPUT every_header.cc CONTENT "${text}")
add_executable(every_header ${CMAKE_CURRENT_BINARY_DIR}/every_header.cc)
target_link_libraries(every_header PRIVATE monosl::io monosl::calib monosl::acquire monosl::sinks monosl::track)
