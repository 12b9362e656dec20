find_package(GTest REQUIRED)

# A GoogleTest binary as SCENETREE_TEST_SHARDS CTest tests, each running its
# share of the cases (GoogleTest's sharding) in one process: a process per
# case costs more than most cases (a tenth of a second each under the
# sanitizers, 600 times). A failure prints the failing case and its message.
# Run one case alone with the binary itself: bin/scenetree-tests --gtest_filter=...
set(SCENETREE_TEST_SHARDS 4 CACHE STRING "CTest tests per GoogleTest binary")
function(scenetree_gtest target)
  set_target_properties(${target} PROPERTIES SCENETREE_TEST_CODE ON)
  math(EXPR last "${SCENETREE_TEST_SHARDS} - 1")
  foreach(shard RANGE 0 ${last})
    add_test(NAME ${target}.${shard} COMMAND ${target} --gtest_brief=1)
    set_tests_properties(${target}.${shard} PROPERTIES LABELS gtest COST 10
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${SCENETREE_TEST_SHARDS};GTEST_SHARD_INDEX=${shard}")
  endforeach()
endfunction()

# The measured seconds of each command-line suite (release, 2 quiet cores;
# `bash scripts/bootstrap test` lists the slowest after every run): CTest
# starts the costliest first. A suite not listed costs 10.
function(scenetree_cli_cost name out)
  set(costs exercise=29 bad_input=23 scenegraph_sheet=16 scenegraph_render=13 structures=8
    scenegraph=8 walkthrough=8 grade=7 volumes=7 volume_trees=6 render=6 scenegraph_grade=6 trace=5
    demo=5 volume_exercises=4 build=4 lib=3 figures=60 limits=8)
  foreach(pair ${costs})
    string(REPLACE "=" ";" pair "${pair}")
    list(GET pair 0 key)
    if(key STREQUAL name)
      list(GET pair 1 value)
      set(${out} ${value} PARENT_SCOPE)
      return()
    endif()
  endforeach()
  set(${out} 10 PARENT_SCOPE)
endfunction()

# Unit and property tests of the std-only layers and of io.
file(GLOB SCENETREE_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp property/*.cpp golden/*.cpp)
add_executable(scenetree-tests ${SCENETREE_UNIT_TESTS})
target_link_libraries(scenetree-tests PRIVATE scenetree_io GTest::gtest_main scenetree_warnings)
target_include_directories(scenetree-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(scenetree-tests PRIVATE SCENETREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
scenetree_precompile(scenetree-tests <gtest/gtest.h> <nlohmann/json.hpp>)
scenetree_unity(scenetree-tests
  GROUP golden/kd1_test.cpp golden/scenegraph_golden_test.cpp golden/volume_tree_golden_test.cpp
    property/box_bvh_brute_force_test.cpp property/bsp_brute_force_test.cpp
    property/grid_brute_force_test.cpp property/point_query_brute_force_test.cpp
    property/volumes_property_test.cpp
  GROUP golden/structures_golden_test.cpp property/bvh_brute_force_test.cpp
    property/kdtree_brute_force_test.cpp property/scenegraph_property_test.cpp unit/bsp_test.cpp
    unit/bvh_test.cpp unit/geometry_test.cpp unit/json_io_test.cpp
  GROUP property/quadtree_brute_force_test.cpp unit/grid_test.cpp unit/kdtree_test.cpp
    unit/scenegraph_io_test.cpp unit/scenegraph_test.cpp unit/volumes_test.cpp
  GROUP property/volume_tree_brute_force_test.cpp unit/trace_structures_test.cpp)
scenetree_gtest(scenetree-tests)

if(SCENETREE_BUILD_RENDER)
  file(GLOB SCENETREE_RENDER_TESTS CONFIGURE_DEPENDS render/*.cpp)
  if(SCENETREE_RENDER_TESTS)
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(CAIRO_T REQUIRED IMPORTED_TARGET cairo)
    # The tests' own structure (unit/strip.cpp), drawn by render/strip_render_test.cpp.
    # The playground's session (viewer/playground/) is tested here, natively:
    # the WebAssembly page runs the same code.
    add_executable(scenetree-render-tests ${SCENETREE_RENDER_TESTS} unit/strip.cpp
      ${PROJECT_SOURCE_DIR}/viewer/playground/session.cpp)
    target_include_directories(scenetree-render-tests PRIVATE ${PROJECT_SOURCE_DIR}/viewer/playground)
    target_link_libraries(scenetree-render-tests PRIVATE scenetree_render scenetree_grade PkgConfig::CAIRO_T
      GTest::gtest_main scenetree_warnings)
    target_compile_definitions(scenetree-render-tests PRIVATE SCENETREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    scenetree_precompile(scenetree-render-tests <gtest/gtest.h> <nlohmann/json.hpp> <cairo.h>)
    scenetree_unity(scenetree-render-tests GROUP render/scenegraph_render_test.cpp render/sheet_test.cpp
      GROUP render/display_list_test.cpp render/scenegraph_sheet_test.cpp
      GROUP render/figure_only_test.cpp render/strip_render_test.cpp render/volumes_render_test.cpp)
    scenetree_gtest(scenetree-render-tests)
  endif()
  # Grading (needs the renderer for its figures): tests/grade/.
  file(GLOB SCENETREE_GRADE_TESTS CONFIGURE_DEPENDS grade/*.cpp)
  if(SCENETREE_GRADE_TESTS)
    add_executable(scenetree-grade-tests ${SCENETREE_GRADE_TESTS})
    # Cairo: the figures' pixels, read back from their PNGs.
    find_package(PkgConfig REQUIRED)
    pkg_check_modules(CAIRO_T REQUIRED IMPORTED_TARGET cairo)
    target_link_libraries(scenetree-grade-tests PRIVATE scenetree_grade PkgConfig::CAIRO_T
      GTest::gtest_main scenetree_warnings)
    target_compile_definitions(scenetree-grade-tests PRIVATE SCENETREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    scenetree_precompile(scenetree-grade-tests <gtest/gtest.h> <nlohmann/json.hpp>)
    scenetree_unity(scenetree-grade-tests
      GROUP grade/grade_test.cpp grade/scenegraph_grade_test.cpp grade/scenegraph_notation_test.cpp
      GROUP grade/structures_grade_test.cpp grade/variants_test.cpp grade/volumes_grade_test.cpp
      GROUP grade/display_list_golden_test.cpp grade/label_test.cpp)
    scenetree_gtest(scenetree-grade-tests)
  endif()
endif()

# Fuzz harnesses (tests/fuzz/CMakeLists.txt): fuzzed in the sanitizer build
# made with clang, their corpus and regressions replayed in the others.
if(SCENETREE_BUILD_RENDER)
  add_subdirectory(fuzz)
endif()

if(SCENETREE_BUILD_VIEWER)
  # Command-line tests: a shell script per subcommand group, run by CTest.
  # They run once, in the release build: what they reach beyond the command's
  # own code is the library, which its own tests cover under the sanitizers.
  # The suites in SCENETREE_SANITIZED_CLI also run under the sanitizers: the
  # hostile inputs through every reader and subcommand, the option handling
  # that only the command has, and students' submissions graded by the
  # command (docs/ci.md).
  set(SCENETREE_SANITIZED_CLI bad_input build grade lib scenegraph_grade)
  file(GLOB SCENETREE_CLI_TESTS CONFIGURE_DEPENDS cli/*.sh)
  foreach(script ${SCENETREE_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    if(SCENETREE_SANITIZE AND NOT name IN_LIST SCENETREE_SANITIZED_CLI)
      continue()
    endif()
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:scenetree> ${PROJECT_SOURCE_DIR})
    # Seconds on 2 quiet cores (release): CTest starts the costliest first, so
    # that the long suites do not end up alone at the end of the run.
    scenetree_cli_cost(${name} cost)
    set_tests_properties(cli.${name} PROPERTIES COST ${cost} LABELS cli)
  endforeach()
  # The walkthrough player in Debian's chromium, headless (tests/browser/):
  # run.sh installs chromium and playwright-core when they are missing.
  # Once, in the plain build: the page is the same under the sanitizers.
  if(NOT SCENETREE_SANITIZE)
    add_test(NAME browser.player COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh
      $<TARGET_FILE:scenetree> ${PROJECT_SOURCE_DIR})
    set_tests_properties(browser.player PROPERTIES TIMEOUT 1200 RESOURCE_LOCK browser COST 60
      LABELS browser)
  endif()
endif()

if(SCENETREE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB SCENETREE_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
    if(SCENETREE_BENCH_SOURCES)
      add_executable(scenetree-bench ${SCENETREE_BENCH_SOURCES})
      target_link_libraries(scenetree-bench PRIVATE scenetree_core benchmark::benchmark scenetree_warnings)
      target_include_directories(scenetree-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      # The peer of the 2D ray benchmark (bench/ray2d_bench.cpp): Boost.Geometry's R-tree.
      find_package(Boost 1.74 QUIET)
      if(Boost_FOUND)
        target_link_libraries(scenetree-bench PRIVATE Boost::headers)
        target_compile_definitions(scenetree-bench PRIVATE SCENETREE_BENCH_HAS_BOOST=1)
      else()
        message(STATUS "scenetree-bench: Boost (libboost-dev) not found, the Boost benchmarks are left out")
      endif()
      # A smoke run: the gates and every benchmark at N = 1000, briefly (no timing is checked).
      add_test(NAME bench.smoke COMMAND scenetree-bench "--benchmark_filter=^(Build|Query)/[a-z_]+/[a-z]+(/short|/long)?/1000$"
        --benchmark_min_time=0.001)
      set_tests_properties(bench.smoke PROPERTIES TIMEOUT 600 COST 20 LABELS bench)
      # Time and memory at the readers' limits (docs/limits.md): run by hand.
      if(SCENETREE_BUILD_RENDER)
        add_executable(scenetree-limits-bench bench/limits/limits_bench.cpp)
        target_link_libraries(scenetree-limits-bench PRIVATE scenetree_grade benchmark::benchmark
          scenetree_warnings)
      endif()
      # The scaling figure of docs/performance.md, from the benchmark's JSON.
      if(SCENETREE_BUILD_VIEWER)
        find_package(PkgConfig REQUIRED)
        pkg_check_modules(CAIRO_PLOT REQUIRED IMPORTED_TARGET cairo)
        find_package(nlohmann_json 3 REQUIRED)
        add_executable(scenetree-bench-plot bench/plot/plot_scaling.cpp)
        target_link_libraries(scenetree-bench-plot PRIVATE nlohmann_json::nlohmann_json
          PkgConfig::CAIRO_PLOT scenetree_warnings)
      endif()
    endif()
  endif()
endif()

# find_package(scenetree) from an installed copy (not in the sanitizer
# build: its libraries need the sanitizer runtime that a consumer lacks).
if(NOT SCENETREE_SANITIZE)
  add_test(NAME package.find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  # Both install from the build folder (install_manifest.txt is one file).
  set_tests_properties(package.find_package PROPERTIES COST 90 LABELS package
    RESOURCE_LOCK install)
  if(SCENETREE_BUILD_VIEWER)
    add_test(NAME package.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/deb.sh
      ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(package.deb PROPERTIES COST 20 LABELS package RESOURCE_LOCK install)
  endif()
endif()
