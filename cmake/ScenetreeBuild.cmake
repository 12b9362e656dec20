# Build-time helpers shared by the library, the command and the tests.
#
# Precompiled headers: nlohmann_json, GoogleTest, CLI11 and Cairo/Pango make
# up most of what every translation unit of theirs parses, so each target
# that uses them compiles them once (docs/ci.md has the measured gain).
option(SCENETREE_PCH "Precompile the third-party headers (nlohmann_json, GoogleTest, CLI11, Cairo, Pango)" ON)

# The standard headers nearly every source of the project includes.
set(SCENETREE_PCH_STD <algorithm> <cmath> <cstdint> <functional> <map> <memory> <optional>
  <string> <string_view> <utility> <variant> <vector>)

# scenetree_precompile(TARGET HEADER...): TARGET's sources see HEADER... first.
function(scenetree_precompile target)
  if(SCENETREE_PCH)
    target_precompile_headers(${target} PRIVATE ${SCENETREE_PCH_STD} ${ARGN})
  endif()
endfunction()

# Unity builds: the sources of a target compiled a group at a time as one
# translation unit, so that the templates they share (nlohmann_json, CLI11,
# GoogleTest) are instantiated and optimised once per group instead of once
# per file: a third of the compile time (docs/ci.md). The groups are listed
# by hand, of files whose file-local names do not clash; a file in no group
# is compiled alone, so a new file never breaks the build.
# -DSCENETREE_UNITY=OFF compiles every file alone (quicker to rebuild after
# editing one file).
option(SCENETREE_UNITY "Compile each target's sources in unity groups" ON)

# scenetree_unity(TARGET [BASE DIR] GROUP file... [GROUP file...]): paths
# relative to DIR, or else to the calling CMakeLists.txt.
function(scenetree_unity target)
  if(NOT SCENETREE_UNITY)
    return()
  endif()
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set(index 0)
  set(base "")
  set(next_is_base FALSE)
  foreach(arg ${ARGN})
    if(next_is_base)
      set(base "${arg}/")
      set(next_is_base FALSE)
    elseif(arg STREQUAL "BASE")
      set(next_is_base TRUE)
    elseif(arg STREQUAL "GROUP")
      math(EXPR index "${index} + 1")
    else()
      set_source_files_properties(${base}${arg} PROPERTIES UNITY_GROUP "${target}_${index}")
    endif()
  endforeach()
endfunction()
