// Exercise files (scenetree/exercise@1), their scene and tree files looked
// up beside the shipped exercises: refused with one error line, or read and
// written again.
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        return io::exercise_from_json(io::parse_json(fuzz::as_text(data, size), "e.json"), "e.json",
                                      SCENETREE_SOURCE_DIR "/exercises");
      },
      [](const io::Exercise& ex) {
        const io::json written = io::exercise_to_json(ex);
        fuzz::expect(written.is_object(), "an exercise written is not an object");
        (void)io::structure_of(ex);
      });
}
