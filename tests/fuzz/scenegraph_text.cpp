// Scene graphs handed in in the text notation (docs/notation.md): refused
// with one error line (line and column), or read; a graph written in the
// notation reads back the same.
#include <scenetree/grade/scenegraph_notation.hpp>
#include <scenetree/grade/submission.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] { return grade::scenegraph_submission_from_text(fuzz::as_text(data, size), "g.txt"); },
      [](const grade::Submission& sub) {
        const std::string written = grade::scenegraph_submission_to_text(sub);
        const grade::Submission back = grade::scenegraph_submission_from_text(written, "w.txt");
        fuzz::expect(grade::scenegraph_submission_to_text(back) == written,
                     "a scene graph written in the notation and read back differs");
      });
}
