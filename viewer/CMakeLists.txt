find_package(CLI11 REQUIRED)

# The shipped exercises are compiled in, so that `scenetree demo` works from
# any folder; editing one re-runs the configure step.
file(GLOB_RECURSE SCENETREE_EXERCISE_FILES RELATIVE ${PROJECT_SOURCE_DIR}/exercises
  ${PROJECT_SOURCE_DIR}/exercises/*.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SCENETREE_EXERCISE_FILES})
set(SCENETREE_BUILTIN_TABLE "")
foreach(relative ${SCENETREE_EXERCISE_FILES})
  file(READ ${PROJECT_SOURCE_DIR}/exercises/${relative} content)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/exercises/${relative})
  string(APPEND SCENETREE_BUILTIN_TABLE "    {\"${relative}\", R\"scenetree_json(${content})scenetree_json\"},\n")
endforeach()
configure_file(cli/builtin_files.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_files.cpp @ONLY)

# The walkthrough player (viewer/web/) is compiled in too: index.html is one
# self-contained page made from these files.
foreach(asset html css js)
  set(asset_file ${CMAKE_CURRENT_SOURCE_DIR}/web/player.${asset})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${asset_file})
  file(READ ${asset_file} content)
  if(content MATCHES "\\)scenetree_web\"")
    message(FATAL_ERROR "${asset_file} must not contain )scenetree_web\"")
  endif()
  string(TOUPPER ${asset} upper)
  set(SCENETREE_WEB_${upper} "${content}")
endforeach()
configure_file(web/web_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp @ONLY)

# The playground (viewer/playground/): the library compiled to WebAssembly
# by emscripten in a build of its own (an external project, so that its
# compiler stays apart from this one), embedded with the page's sources.
# Without emscripten the command is built all the same, and `scenetree
# playground` says how to get the page.
find_program(SCENETREE_EMCMAKE emcmake)
option(SCENETREE_BUILD_PLAYGROUND "Build the playground's WebAssembly core (needs emscripten)" ON)
set(playground_core "")
if(SCENETREE_BUILD_PLAYGROUND AND SCENETREE_EMCMAKE)
  include(ExternalProject)
  find_package(nlohmann_json 3 REQUIRED)
  get_target_property(nlohmann_include nlohmann_json::nlohmann_json INTERFACE_INCLUDE_DIRECTORIES)
  list(GET nlohmann_include 0 nlohmann_include)
  # emscripten's optimiser runs on node and needs acorn, which Debian keeps
  # in /usr/share/nodejs (node's own search path when node is Debian's).
  set(emscripten_env ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
  set(playground_dir ${CMAKE_CURRENT_BINARY_DIR}/playground-wasm)
  ExternalProject_Add(scenetree_playground_wasm
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/playground
    BINARY_DIR ${playground_dir}
    CONFIGURE_COMMAND ${emscripten_env} ${SCENETREE_EMCMAKE} ${CMAKE_COMMAND} -S <SOURCE_DIR>
      -B <BINARY_DIR> -G ${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=Release
      -DSCENETREE_NLOHMANN_INCLUDE=${nlohmann_include}
    BUILD_COMMAND ${emscripten_env} ${CMAKE_COMMAND} --build <BINARY_DIR> --parallel 2
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${playground_dir}/scenetree-core.js)
  set(playground_core ${playground_dir}/scenetree-core.js)
  message(STATUS "scenetree: the playground's WebAssembly core is built with ${SCENETREE_EMCMAKE}")
else()
  message(STATUS "scenetree: no emscripten (emcmake), so no playground page (apt-get install emscripten)")
endif()
set(playground_sources ${CMAKE_CURRENT_SOURCE_DIR}/playground/playground.html
  ${CMAKE_CURRENT_SOURCE_DIR}/playground/playground.css ${CMAKE_CURRENT_SOURCE_DIR}/playground/playground.js)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp
    -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/playground/playground.html
    -DCSS=${CMAKE_CURRENT_SOURCE_DIR}/playground/playground.css
    -DJS=${CMAKE_CURRENT_SOURCE_DIR}/playground/playground.js "-DCORE=${playground_core}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/playground/embed.cmake
  DEPENDS ${playground_sources} ${playground_core} ${CMAKE_CURRENT_SOURCE_DIR}/playground/embed.cmake
  COMMENT "Embedding the playground page" VERBATIM)

file(GLOB SCENETREE_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(scenetree ${SCENETREE_CLI_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/builtin_files.cpp)
target_sources(scenetree PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp)
if(TARGET scenetree_playground_wasm)
  add_dependencies(scenetree scenetree_playground_wasm)
endif()
target_include_directories(scenetree PRIVATE cli)
target_compile_definitions(scenetree PRIVATE SCENETREE_VERSION="${PROJECT_VERSION}")
target_link_libraries(scenetree PRIVATE scenetree_grade scenetree_render CLI11::CLI11 scenetree_warnings)
scenetree_precompile(scenetree <nlohmann/json.hpp> <CLI/CLI.hpp>)
scenetree_unity(scenetree
  GROUP ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp cli/builtin_exercises.cpp cli/cmd_build.cpp
    cli/cmd_demo.cpp cli/cmd_exercise.cpp cli/cmd_grade.cpp cli/cmd_locate.cpp cli/cmd_render.cpp
  GROUP cli/cmd_scenegraph.cpp cli/cmd_trace.cpp cli/cmd_volumes.cpp cli/cmd_walkthrough.cpp
    cli/cmd_manual.cpp cli/common.cpp cli/main.cpp cli/player.cpp)
# The embedded exercises are a string table: nothing for the headers to speed up.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/builtin_files.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/playground_assets.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
install(TARGETS scenetree RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/exercises DESTINATION ${CMAKE_INSTALL_DATADIR}/scenetree)

# The manual page and the bash completion, made by the command from its own
# option tree (so they list every subcommand and option it has).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/scenetree.1
  COMMAND scenetree manual > ${CMAKE_CURRENT_BINARY_DIR}/scenetree.1
  DEPENDS scenetree VERBATIM)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/scenetree.bash-completion
  COMMAND scenetree completion bash > ${CMAKE_CURRENT_BINARY_DIR}/scenetree.bash-completion
  DEPENDS scenetree VERBATIM)
add_custom_target(scenetree-manual ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/scenetree.1
  ${CMAKE_CURRENT_BINARY_DIR}/scenetree.bash-completion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scenetree.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scenetree.bash-completion
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME scenetree)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
  ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}
  FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.svg" PATTERN "examples" EXCLUDE)
