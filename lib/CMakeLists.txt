# One library per group of layers, so that a programmer can use the
# algorithms with the standard library alone (scenetree::core).
find_package(nlohmann_json 3 REQUIRED)
include(unity_groups.cmake)

file(GLOB SCENETREE_CORE_SOURCES CONFIGURE_DEPENDS
  scenetree/core/*.cpp scenetree/structures/*.cpp scenetree/scenegraph/*.cpp scenetree/trace/*.cpp)
add_library(scenetree_core ${SCENETREE_CORE_SOURCES})
add_library(scenetree::core ALIAS scenetree_core)
set_target_properties(scenetree_core PROPERTIES EXPORT_NAME core OUTPUT_NAME scenetree-core)
target_include_directories(scenetree_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(scenetree_core PRIVATE $<BUILD_INTERFACE:scenetree_warnings>)
target_compile_features(scenetree_core PUBLIC cxx_std_20)
scenetree_unity(scenetree_core ${SCENETREE_UNITY_CORE})

file(GLOB SCENETREE_IO_SOURCES CONFIGURE_DEPENDS scenetree/io/*.cpp)
add_library(scenetree_io ${SCENETREE_IO_SOURCES})
add_library(scenetree::io ALIAS scenetree_io)
set_target_properties(scenetree_io PROPERTIES EXPORT_NAME io OUTPUT_NAME scenetree-io)
target_link_libraries(scenetree_io PUBLIC scenetree_core nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:scenetree_warnings>)
scenetree_precompile(scenetree_io <nlohmann/json.hpp>)
scenetree_unity(scenetree_io ${SCENETREE_UNITY_IO})

# The figures' layout: every view draws onto the drawing interface
# (render/drawing.hpp) and records a display list; text is measured by a
# pluggable measurer. No Cairo or Pango, so that it builds for any target.
set(SCENETREE_RENDER_BACKEND scenetree/render/cairo_backend.cpp scenetree/render/files.cpp)
file(GLOB SCENETREE_DRAW_SOURCES CONFIGURE_DEPENDS scenetree/render/*.cpp)
list(TRANSFORM SCENETREE_RENDER_BACKEND PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM SCENETREE_DRAW_SOURCES ${SCENETREE_RENDER_BACKEND})
add_library(scenetree_draw ${SCENETREE_DRAW_SOURCES})
add_library(scenetree::draw ALIAS scenetree_draw)
set_target_properties(scenetree_draw PROPERTIES EXPORT_NAME draw OUTPUT_NAME scenetree-draw)
target_link_libraries(scenetree_draw PUBLIC scenetree_io PRIVATE $<BUILD_INTERFACE:scenetree_warnings>)
scenetree_precompile(scenetree_draw <nlohmann/json.hpp>)
scenetree_unity(scenetree_draw ${SCENETREE_UNITY_DRAW})

set(SCENETREE_EXPORTED scenetree_core scenetree_io scenetree_draw)

if(SCENETREE_BUILD_RENDER)
  # The Cairo/Pango backend: display lists painted into SVG, PDF and PNG.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo pangocairo)
  add_library(scenetree_render ${SCENETREE_RENDER_BACKEND})
  add_library(scenetree::render ALIAS scenetree_render)
  set_target_properties(scenetree_render PROPERTIES EXPORT_NAME render OUTPUT_NAME scenetree-render)
  target_link_libraries(scenetree_render PUBLIC scenetree_draw PRIVATE PkgConfig::CAIRO
    $<BUILD_INTERFACE:scenetree_warnings>)
  scenetree_precompile(scenetree_render <nlohmann/json.hpp> <cairo.h> <pango/pangocairo.h>)
  scenetree_unity(scenetree_render ${SCENETREE_UNITY_RENDER})
  list(APPEND SCENETREE_EXPORTED scenetree_render)

  # Grading: reference solutions, submissions, comparison, feedback, reports
  # (its figures are drawn by the renderer).
  file(GLOB SCENETREE_GRADE_SOURCES CONFIGURE_DEPENDS scenetree/grade/*.cpp)
  add_library(scenetree_grade ${SCENETREE_GRADE_SOURCES})
  add_library(scenetree::grade ALIAS scenetree_grade)
  set_target_properties(scenetree_grade PROPERTIES EXPORT_NAME grade OUTPUT_NAME scenetree-grade)
  target_link_libraries(scenetree_grade PUBLIC scenetree_render PRIVATE $<BUILD_INTERFACE:scenetree_warnings>)
  scenetree_precompile(scenetree_grade <nlohmann/json.hpp>)
  scenetree_unity(scenetree_grade ${SCENETREE_UNITY_GRADE})
  list(APPEND SCENETREE_EXPORTED scenetree_grade)
endif()

# Every library position-independent, so that a shared library may link it.
set(SCENETREE_COMPONENTS)
foreach(target ${SCENETREE_EXPORTED})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  get_target_property(component ${target} EXPORT_NAME)
  list(APPEND SCENETREE_COMPONENTS ${component})
  install(TARGETS ${target} EXPORT scenetree-${component}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()
set(SCENETREE_COMPONENTS ${SCENETREE_COMPONENTS} PARENT_SCOPE)
