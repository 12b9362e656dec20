# The library examples of docs/library.md, built against an installed scenetree:
#   cmake -S docs/examples/library -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.20)
project(scenetree_examples LANGUAGES CXX)
find_package(scenetree 0.1 REQUIRED)

# Each example with the one component it uses (which brings those it builds on).
foreach(example cast_ray:core record_trace:core count_tracer:core volumes:core read_scene:io
    draw_frame:render grade_reference:grade)
  string(REPLACE ":" ";" pair ${example})
  list(GET pair 0 name)
  list(GET pair 1 component)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE scenetree::${component})
endforeach()
