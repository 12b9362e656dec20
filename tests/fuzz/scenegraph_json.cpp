// Scene graphs (scenetree/scenegraph@1): refused with one error line, or
// read and evaluated, traced (with small limits, so that one input stays
// quick: the limits themselves are tested in tests/cli/limits.sh); a graph
// written reads back to the same document.
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

namespace {

const EvaluationOptions kSmall{.semantics = std::nullopt,
                               .max_drawables = 2000,
                               .max_visits = 20000,
                               .max_depth = 300,
                               .max_trace_steps = 5000,
                               .max_trace_entries = 100000};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        std::vector<std::string> pointers;
        SceneGraph graph = io::scenegraph_from_json(
            io::parse_json(fuzz::as_text(data, size), "g.json"), "g.json", "", &pointers);
        try {
          EvaluationTrace trace;
          const Evaluation evaluation = evaluate(graph, trace, kSmall);
          (void)io::evaluation_to_json(graph, evaluation);
          (void)io::evaluation_trace_to_json(graph, evaluation, trace);
        } catch (const SceneGraphError& error) {
          throw io::to_input_error(error, "g.json", pointers);
        }
        return graph;
      },
      [](const SceneGraph& graph) {
        const io::json written = io::scenegraph_to_json(graph);
        const SceneGraph back = io::scenegraph_from_json(
            io::parse_json(io::to_pretty_json(written), "w.json"), "w.json");
        fuzz::expect(io::scenegraph_to_json(back) == written,
                     "a scene graph written and read back differs");
      });
}
