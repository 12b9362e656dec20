# The library examples of docs/library.md, built against an installed scenetree:
#   cmake -S docs/examples/library -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.20)
project(scenetree_examples LANGUAGES CXX)
find_package(scenetree 0.1 REQUIRED)

add_executable(cast_ray cast_ray.cpp)
target_link_libraries(cast_ray PRIVATE scenetree::core)

add_executable(record_trace record_trace.cpp)
target_link_libraries(record_trace PRIVATE scenetree::core)

add_executable(count_tracer count_tracer.cpp)
target_link_libraries(count_tracer PRIVATE scenetree::core)

add_executable(read_scene read_scene.cpp)
target_link_libraries(read_scene PRIVATE scenetree::io)

add_executable(volumes volumes.cpp)
target_link_libraries(volumes PRIVATE scenetree::core)

add_executable(draw_frame draw_frame.cpp)
target_link_libraries(draw_frame PRIVATE scenetree::render)

add_executable(grade_reference grade_reference.cpp)
target_link_libraries(grade_reference PRIVATE scenetree::grade)
