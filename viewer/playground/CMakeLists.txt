# The playground's WebAssembly build: the std-only layers (core, io, draw),
# the grader without its report writers and the session, compiled by emscripten into one JavaScript file with the
# wasm inside (-sSINGLE_FILE), for the page that `scenetree playground`
# writes. A project of its own, configured with emcmake:
#   emcmake cmake -S viewer/playground -B build-wasm && cmake --build build-wasm
# The main build does this itself when emscripten is installed
# (SCENETREE_BUILD_PLAYGROUND, viewer/CMakeLists.txt).
cmake_minimum_required(VERSION 3.20)
project(scenetree_playground LANGUAGES CXX)

if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "configure this folder with emcmake (emscripten's cmake wrapper)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

get_filename_component(SCENETREE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(lib ${SCENETREE_ROOT}/lib)

# nlohmann_json is header-only; emscripten's sysroot does not look into
# /usr/include (its C library would clash), so the one folder is linked in.
set(SCENETREE_NLOHMANN_INCLUDE /usr/include CACHE PATH "The folder holding nlohmann/json.hpp")
if(NOT EXISTS ${SCENETREE_NLOHMANN_INCLUDE}/nlohmann/json.hpp)
  message(FATAL_ERROR "nlohmann/json.hpp not found in ${SCENETREE_NLOHMANN_INCLUDE} (apt-get install nlohmann-json3-dev)")
endif()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include)
file(CREATE_LINK ${SCENETREE_NLOHMANN_INCLUDE}/nlohmann ${CMAKE_CURRENT_BINARY_DIR}/include/nlohmann SYMBOLIC)

file(GLOB core_sources CONFIGURE_DEPENDS ${lib}/scenetree/core/*.cpp ${lib}/scenetree/structures/*.cpp
  ${lib}/scenetree/scenegraph/*.cpp ${lib}/scenetree/trace/*.cpp ${lib}/scenetree/io/*.cpp
  ${lib}/scenetree/render/*.cpp ${lib}/scenetree/grade/*.cpp)
# Cairo and Pango stay out: the page paints the display lists itself. The
# grader's report writers paint its figures into files; the page draws them.
list(REMOVE_ITEM core_sources ${lib}/scenetree/render/cairo_backend.cpp ${lib}/scenetree/render/files.cpp
  ${lib}/scenetree/grade/report.cpp)

add_executable(playground ${core_sources} session.cpp wasm_api.cpp)
target_include_directories(playground PRIVATE ${lib} ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(playground SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_compile_options(playground PRIVATE -Wall -Wextra -Wpedantic -fexceptions)
# One file: the wasm as base64 inside the JavaScript, a factory function
# (MODULARIZE) that the page calls, memory that grows for large scenes.
target_link_options(playground PRIVATE -fexceptions -sSINGLE_FILE=1 -sMODULARIZE=1
  -sEXPORT_NAME=createScenetreeCore -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,node
  -sEXPORTED_FUNCTIONS=_scenetree_request -sEXPORTED_RUNTIME_METHODS=ccall
  -sDISABLE_EXCEPTION_CATCHING=0)
set_target_properties(playground PROPERTIES OUTPUT_NAME scenetree-core SUFFIX .js
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The library's unity groups (lib/unity_groups.cmake), as the native build
# compiles them: each group one translation unit, nlohmann_json's templates
# instantiated once a group. This build is the release build's longest step.
include(${SCENETREE_ROOT}/cmake/ScenetreeBuild.cmake)
include(${lib}/unity_groups.cmake)
scenetree_unity(playground BASE ${lib} ${SCENETREE_UNITY_CORE} ${SCENETREE_UNITY_IO}
  ${SCENETREE_UNITY_DRAW} ${SCENETREE_UNITY_GRADE})
