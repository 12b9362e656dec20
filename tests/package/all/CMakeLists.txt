# A program that uses every component: reads a scene from JSON (io), lays a
# frame out as a display list (draw) and writes it as SVG (render).
cmake_minimum_required(VERSION 3.20)
project(scenetree_full_consumer LANGUAGES CXX)
find_package(scenetree REQUIRED COMPONENTS core io draw render grade)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE scenetree::render scenetree::grade)
target_compile_features(consumer PRIVATE cxx_std_20)
