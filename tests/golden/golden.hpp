// Golden traces: the whole trace file, captions included. After a deliberate
// change, regenerate with SCENETREE_UPDATE_GOLDEN=1 and review the diff.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <scenetree/io/json_io.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::testing {

inline void check_golden(const Trace& trace, const std::string& name) {
  const std::string path = std::string(SCENETREE_SOURCE_DIR) + "/tests/golden/data/" + name;
  const io::json actual = io::trace_to_json(trace);
  if (std::getenv("SCENETREE_UPDATE_GOLDEN")) {
    io::write_json_file(actual, path);
    GTEST_SKIP() << "rewrote " << path;
  }
  const io::json expected = io::read_json_file(path);
  EXPECT_EQ(actual, expected) << "the trace differs from " << path << ":\n"
                              << io::json::diff(expected, actual).dump(2);
}

}  // namespace scenetree::testing
