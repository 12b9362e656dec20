// A grading result's figures as display lists: drawn without Cairo, so that
// the files (report.cpp) and the playground's page paint the same figure.
#include <scenetree/grade/grade.hpp>

#include <scenetree/core/point_query.hpp>

#include <scenetree/render/render.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/volumes.hpp>

namespace scenetree::grade {

render::DisplayList draw_figure(const Figure& f, const render::Theme& theme,
                                const render::TextMeasurer& measurer) {
  if (f.volumes) return render::draw_volume_pages({*f.volumes}, theme, measurer);
  if (f.graph && f.evaluation)
    return render::draw_scenegraph_figure(*f.graph, *f.evaluation, render::GraphView::overview,
                                          theme, measurer, f.mistake);
  if (f.trace) return render::draw_step(*f.trace, f.step, theme, measurer, f.mistake);
  if (f.tree && f.point)
    return render::draw_point_query_figure(f.scene, *f.tree, *f.point,
                                           locate_point(*f.tree, f.scene, *f.point), theme,
                                           measurer, f.mistake);
  if (f.tree) return render::draw_tree_figure(f.scene, *f.tree, theme, measurer, f.mistake);
  return render::draw_scene_figure(f.scene, theme, measurer);
}

Figure figure_for_student(const Figure& f, const GradeResult& r) {
  Figure out = f;
  out.mistake.exercise = r.exercise;
  out.mistake.student = r.student;
  if (!f.trace && f.tree) out.mistake.show_rays = false;
  if (out.volumes) {
    const std::string head = r.exercise + (r.student.empty() ? "" : " \xC2\xB7 " + r.student);
    Caption& title = out.volumes->title;
    for (std::string* text : {&title.en, &title.cs})
      *text = text->empty() ? head : head + " \xC2\xB7 " + *text;
  }
  return out;
}

}  // namespace scenetree::grade
