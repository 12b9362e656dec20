// Students' submissions in the text notation (docs/notation.md), as
// `scenetree grade` reads them: refused with one error line (line and
// column), or read; a submission written in the notation reads back the same.
#include <scenetree/grade/submission.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run([&] { return grade::submission_from_text(fuzz::as_text(data, size), "s.txt"); },
                   [](const grade::Submission& sub) {
                     const std::string written = grade::submission_to_text(sub);
                     const grade::Submission back = grade::submission_from_text(written, "w.txt");
                     fuzz::expect(grade::submission_to_text(back) == written,
                                  "a submission written in the notation and read back differs");
                   });
}
