// Theme files (scenetree/theme@1): refused with one error line, or read.
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/render.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        return render::theme_from_json(io::parse_json(fuzz::as_text(data, size), "t.json"),
                                       "t.json");
      },
      [](const render::Theme& theme) {
        fuzz::expect(theme.width > 0 && theme.height > 0, "a theme read with an empty page");
      });
}
