// Trace files (scenetree/trace@1): refused with one error line, or read; a
// trace written reads back to the same document.
#include <scenetree/io/json_io.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        return io::trace_from_json(io::parse_json(fuzz::as_text(data, size), "t.json"), "t.json");
      },
      [](const Trace& trace) {
        const io::json written = io::trace_to_json(trace);
        const Trace back =
            io::trace_from_json(io::parse_json(io::to_pretty_json(written), "w.json"), "w.json");
        fuzz::expect(io::trace_to_json(back) == written, "a trace written and read back differs");
      });
}
