cmake_minimum_required(VERSION 3.20)
# One version, in the file VERSION: the command's --version, the package
# configuration and the CHANGELOG's latest release say the same.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION SCENETREE_VERSION LIMIT_COUNT 1)
project(scenetree VERSION ${SCENETREE_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SCENETREE_TOP_LEVEL ON)
else()
  set(SCENETREE_TOP_LEVEL OFF)
endif()

option(SCENETREE_BUILD_TESTS "Build the tests" ${SCENETREE_TOP_LEVEL})
option(SCENETREE_BUILD_BENCH "Build the benchmarks" ${SCENETREE_TOP_LEVEL})
option(SCENETREE_BUILD_RENDER "Build the renderer and the grader (need Cairo and Pango)" ON)
option(SCENETREE_BUILD_VIEWER "Build the scenetree command (needs the renderer and CLI11)"
  ${SCENETREE_TOP_LEVEL})
option(SCENETREE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SCENETREE_BUILD_VIEWER AND NOT SCENETREE_BUILD_RENDER)
  message(FATAL_ERROR "SCENETREE_BUILD_VIEWER needs SCENETREE_BUILD_RENDER")
endif()

# Release unless told otherwise; as a subproject, the parent's choice stands.
if(SCENETREE_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_library(scenetree_warnings INTERFACE)
target_compile_options(scenetree_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(SCENETREE_SANITIZE)
  # -O1 -g1 after the build type's flags: quick to compile (a third less
  # than -O1 -g), and every frame of a report still names its file and line.
  # Test sources (a target with SCENETREE_TEST_CODE set) at -O0: they compile
  # in less than half the time, and the library they check stays at -O1.
  target_compile_options(scenetree_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined $<IF:$<BOOL:$<TARGET_PROPERTY:SCENETREE_TEST_CODE>>,-O0,-O1> -g1)
  target_link_options(scenetree_warnings INTERFACE -fsanitize=address,undefined)
  # With clang, the code that is not a test carries libFuzzer's coverage
  # hooks, so that the fuzz harnesses built in this tree (tests/fuzz) see the
  # branches an input reaches; the sanitizers' runtime answers the hooks in
  # every other program.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(scenetree_warnings INTERFACE
      $<$<NOT:$<BOOL:$<TARGET_PROPERTY:SCENETREE_TEST_CODE>>>:-fsanitize=fuzzer-no-link>)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ScenetreeBuild)

include(GNUInstallDirs)
add_subdirectory(lib)
if(SCENETREE_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()

if(SCENETREE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install and export, so that find_package(scenetree) works.
include(CMakePackageConfigHelpers)
# Public headers only: the renderer's and the grader's internal ones stay.
install(DIRECTORY lib/scenetree DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp"
  PATTERN "canvas.hpp" EXCLUDE PATTERN "text.hpp" EXCLUDE PATTERN "panels.hpp" EXCLUDE
  PATTERN "sheet_page.hpp" EXCLUDE PATTERN "grade_internal.hpp" EXCLUDE)
# One export set per component, so that find_package(scenetree COMPONENTS core)
# loads core alone and looks up none of the others' dependencies.
foreach(component ${SCENETREE_COMPONENTS})
  install(EXPORT scenetree-${component}-targets NAMESPACE scenetree::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenetree)
endforeach()
configure_package_config_file(cmake/scenetreeConfig.cmake.in ${PROJECT_BINARY_DIR}/scenetreeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenetree)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/scenetreeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/scenetreeConfig.cmake ${PROJECT_BINARY_DIR}/scenetreeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scenetree)

# pkg-config: scenetree-COMPONENT.pc for each component (each requires the
# one it builds on and its own libraries), and scenetree.pc for all of them.
set(_pc_description_core "scenetree core: geometry, the structures, traces, scene graphs (std only)")
set(_pc_description_io "scenetree io: the JSON files")
set(_pc_description_draw "scenetree draw: figures as display lists")
set(_pc_description_render "scenetree render: SVG, PDF and PNG with Cairo and Pango")
set(_pc_description_grade "scenetree grade: grading the lecture's exercises")
set(_pc_requires_core "")
set(_pc_requires_io "scenetree-core nlohmann_json")
set(_pc_requires_draw "scenetree-io")
set(_pc_requires_render "scenetree-draw cairo pangocairo")
set(_pc_requires_grade "scenetree-render")
# Relocatable: the prefix is found from where the .pc file lies (an install
# to any --prefix, or the Debian package's /usr).
file(RELATIVE_PATH PC_PREFIX_FROM_PCDIR "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" PC_PREFIX_FROM_PCDIR "${PC_PREFIX_FROM_PCDIR}")
foreach(component ${SCENETREE_COMPONENTS})
  set(PC_NAME scenetree-${component})
  set(PC_DESCRIPTION ${_pc_description_${component}})
  set(PC_REQUIRES ${_pc_requires_${component}})
  set(PC_LIBS "-L\${libdir} -lscenetree-${component}")
  configure_file(cmake/scenetree.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/scenetree-${component}.pc @ONLY)
  set(_pc_last ${component})
endforeach()
set(PC_NAME scenetree)
set(PC_DESCRIPTION "scenetree: scene representation in 2D, every component")
set(PC_REQUIRES scenetree-${_pc_last})
set(PC_LIBS "")
configure_file(cmake/scenetree.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/scenetree.pc @ONLY)
install(DIRECTORY ${PROJECT_BINARY_DIR}/pkgconfig/ DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# A Debian package of the command, the libraries, headers, CMake and
# pkg-config files, the manual page, the completion and the docs:
# `cpack -G DEB` in the build folder (docs/library.md).
set(CPACK_PACKAGE_NAME scenetree)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "scenetree")
set(CPACK_PACKAGE_CONTACT "scenetree maintainers <scenetree@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Scene representation in 2D, step by step: structures, traversals, figures, grading")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "nlohmann-json3-dev, libcairo2-dev, libpango1.0-dev")
set(CPACK_GENERATOR DEB)
include(CPack)
