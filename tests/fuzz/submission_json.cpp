// Students' submissions as JSON (scenetree/submission@1: traversal steps,
// trees, point queries, bounding volumes and hierarchies): refused with one
// error line, or read; a submission written as JSON reads back the same, and
// the text notation writes it without throwing.
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/json_io.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        return grade::submission_from_json(io::parse_json(fuzz::as_text(data, size), "s.json"),
                                           "s.json");
      },
      [](const grade::Submission& sub) {
        const io::json written = grade::submission_to_json(sub);
        const grade::Submission back = grade::submission_from_json(
            io::parse_json(io::to_pretty_json(written), "w.json"), "w.json");
        fuzz::expect(grade::submission_to_json(back) == written,
                     "a submission written and read back differs");
        (void)grade::submission_to_text(sub);
      });
}
