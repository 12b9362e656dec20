// Scene files (scenetree/scene@1): refused with one error line, or read; a
// scene read and written reads back to the same document.
#include <scenetree/io/json_io.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        return io::scene_from_json(io::parse_json(fuzz::as_text(data, size), "s.json"), "s.json");
      },
      [](const Scene& scene) {
        const io::json written = io::scene_to_json(scene);
        const Scene back =
            io::scene_from_json(io::parse_json(io::to_pretty_json(written), "w.json"), "w.json");
        fuzz::expect(io::scene_to_json(back) == written, "a scene written and read back differs");
      });
}
