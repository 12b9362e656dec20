// Lays out a traversal's first frame as a display list without any font
// library (scenetree::draw), lists its labels, and, with scenetree::render,
// writes the frame as SVG.
//   draw_frame OUT.svg
#include <cstdio>

#include <scenetree/render/cairo_backend.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/structures/kdtree.hpp>

int main(int argc, char** argv) {
  using namespace scenetree;
  if (argc != 2) return 2;
  Scene scene;
  scene.objects = {{"A", Rect{{1, 1}, {3, 3}}}, {"B", Rect{{6, 1}, {8, 3}}}};
  scene.bounds = Rect{{0, 0}, {10, 4}};
  const KdTree tree = KdTree::build(scene, {.max_depth = 4, .max_objects = 1});
  const Trace trace = record_trace(tree, StructureKind::kdtree, scene, Ray{{0, 2}, {1, 0}}, {});

  // The layout alone: measured by the approximate measurer, no Cairo, no Pango.
  const render::ApproximateTextMeasurer approximate;
  const render::DisplayList frame = render::draw_step(trace, 0, render::Theme{}, approximate);
  std::printf("steps %zu, labels on step 1: %zu\n", trace.steps.size(),
              render::text_runs(frame, 0).size());

  // The same frame measured by Pango and painted by Cairo.
  const render::PangoTextMeasurer pango("DejaVu Sans");
  render::write_page(render::draw_step(trace, 0, render::Theme{}, pango), 0, render::Format::svg,
                     argv[1]);
  return 0;
}
