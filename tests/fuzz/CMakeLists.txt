# Fuzz harnesses (docs/fuzzing.md): one per reader, one for the structures
# against brute force, one for the figures. Each is a plain
# LLVMFuzzerTestOneInput:
# - in the sanitizer build made with clang, it is a libFuzzer binary (the
#   library's code carries the coverage hooks, top CMakeLists.txt), and the
#   test fuzz.NAME runs it for SCENETREE_FUZZ_SECONDS from its seed corpus
#   (corpus/NAME) and the inputs that once failed (regressions/NAME);
# - in every other build (gcc), it is linked with driver.cpp, and the test
#   fuzz.NAME runs every file of the corpus and of the regressions once.
set(SCENETREE_FUZZ_HARNESSES exercise render scene scenegraph_json scenegraph_text structures
  submission_json submission_text theme trace tree)
set(SCENETREE_FUZZ_SECONDS 8 CACHE STRING "Seconds each fuzz harness runs in the sanitizer build")
set(SCENETREE_FUZZ_SEED 1 CACHE STRING "libFuzzer's seed in CTest (0: a new one each run)")
# A fixed number of runs from a fixed seed: CI tries the same inputs on every
# machine (a time limit alone lets a faster machine find what a slower one
# did not, and fail a change that did nothing); the seconds cap a slow one.
set(SCENETREE_FUZZ_RUNS 4000 CACHE STRING "Inputs each fuzz harness tries in the sanitizer build")

if(SCENETREE_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(libfuzzer ON)
else()
  set(libfuzzer OFF)
endif()

foreach(name ${SCENETREE_FUZZ_HARNESSES})
  set(target scenetree-fuzz-${name})
  if(libfuzzer)
    add_executable(${target} ${name}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${name}.cpp driver.cpp)
  endif()
  # The renderer's layout (no Cairo) for the figures; the grader's readers
  # for the submissions; io for the rest.
  if(name STREQUAL "render" OR name STREQUAL "theme")
    target_link_libraries(${target} PRIVATE scenetree_draw scenetree_warnings)
  elseif(name MATCHES "^submission_|^scenegraph_text$")
    target_link_libraries(${target} PRIVATE scenetree_grade scenetree_warnings)
  else()
    target_link_libraries(${target} PRIVATE scenetree_io scenetree_warnings)
  endif()
  set_target_properties(${target} PROPERTIES SCENETREE_TEST_CODE ON)
  target_compile_definitions(${target} PRIVATE SCENETREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  if(libfuzzer)
    # New inputs go to the build tree (the first folder), never to the
    # sources; a failing input is written as fuzz/NAME/crash-... there.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/${name})
    file(MAKE_DIRECTORY ${work}/corpus)
    add_test(NAME fuzz.${name} COMMAND ${target} -runs=${SCENETREE_FUZZ_RUNS}
      -max_total_time=${SCENETREE_FUZZ_SECONDS} -seed=${SCENETREE_FUZZ_SEED} -timeout=20 -rss_limit_mb=2048 -max_len=8192
      -print_final_stats=1 -artifact_prefix=${work}/ ${work}/corpus ${inputs})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz COST 15 TIMEOUT 300)
  else()
    add_test(NAME fuzz.${name} COMMAND ${target} ${inputs})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz COST 2)
  endif()
endforeach()
