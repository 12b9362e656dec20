// The figures of a fuzzed trace with a fuzzed theme, drawn into memory (a
// display list, measured without fonts) as one document
// {"trace": TRACE, "theme": THEME}: refused with one error line, or drawn,
// every step a page, and the display list written.
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

namespace {

struct Read {
  Trace trace;
  render::Theme theme;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        const io::json doc = io::parse_json(fuzz::as_text(data, size), "r.json");
        if (!doc.is_object() || !doc.contains("trace"))
          throw InputError("r.json", "", "expected an object with \"trace\"");
        Read r{io::trace_from_json(doc.at("trace"), "r.json", "/trace"), {}};
        if (doc.contains("theme"))
          r.theme = render::theme_from_json(doc.at("theme"), "r.json", "/theme");
        return r;
      },
      [](const Read& r) {
        const render::ApproximateTextMeasurer measurer;
        const render::DisplayList list = render::draw_trace(r.trace, r.theme, measurer);
        const io::json written = render::to_json(list);
        fuzz::expect(written.is_object(), "a display list written is not an object");
      });
}
