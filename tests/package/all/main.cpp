// Reads a scene, traces a ray through a kD-tree, lays the first frame out as
// a display list and writes it as SVG: prints the frame's text runs and pages.
#include <cstdio>

#include <scenetree/io/json_io.hpp>
#include <scenetree/render/cairo_backend.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/structures/registry.hpp>

int main(int argc, char** argv) {
  using namespace scenetree;
  if (argc < 2) return 2;
  const io::json document = io::parse_json(
      R"({"format": "scenetree/scene@1", "bounds": [0, 0, 10, 4],
          "objects": [{"id": "A", "rect": [2, 1, 3, 3]}, {"id": "B", "rect": [6, 1, 7, 3]}],
          "rays": [{"origin": [0, 2], "direction": [1, 0]}]})",
      "scene.json");
  const Scene scene = io::scene_from_json(document, "scene.json");
  const Structure kd = build_structure(StructureKind::kdtree, scene, {});
  const Trace trace = kd.trace(scene, scene.rays.at(0), {});
  const render::ApproximateTextMeasurer measurer;
  const render::DisplayList frames = render::draw_trace(trace, render::Theme{}, measurer);
  render::write_page(frames, 0, render::Format::svg, argv[1]);
  std::printf("frames %zu, result %s\n", frames.pages().size(),
              scene.objects.at(static_cast<std::size_t>(trace.result.object)).id.c_str());
  return trace.result.object == 0 ? 0 : 1;
}
