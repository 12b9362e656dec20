# A program and a shared library outside the project that use the installed
# library's std-only component: find_package(scenetree COMPONENTS core) must
# look up neither nlohmann_json nor Cairo nor Pango (run.sh checks the cache).
cmake_minimum_required(VERSION 3.20)
project(scenetree_core_consumer LANGUAGES CXX)
find_package(scenetree REQUIRED COMPONENTS core)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE scenetree::core)
target_compile_features(consumer PRIVATE cxx_std_20)
# A shared library may link the static core: it is position-independent.
add_library(nearest SHARED shared.cpp)
target_link_libraries(nearest PRIVATE scenetree::core)
target_compile_features(nearest PRIVATE cxx_std_20)
add_executable(uses_shared uses_shared.cpp)
target_link_libraries(uses_shared PRIVATE nearest)
