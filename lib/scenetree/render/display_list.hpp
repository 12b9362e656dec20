// A frame as data: the drawing operations of one or more pages, recorded in
// order, written as JSON ("scenetree/display-list@1", docs/formats.md) and
// played back onto any Drawing (the Cairo backend paints them into files; a
// browser can paint the JSON into SVG). Free of Cairo and Pango.
//
//   ApproximateTextMeasurer measurer;
//   DisplayList frame = draw_step(trace, 0, theme, measurer);   // render.hpp
//   nlohmann::ordered_json json = to_json(frame);
//   for (const DrawOp& op : frame.pages()[0].ops) ...          // text runs, boxes
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/render/drawing.hpp>

namespace scenetree::render {

inline constexpr const char* kDisplayListFormat = "scenetree/display-list@1";

/// One piece of a path: M (move), L (line), C (curve: 3 points), A (arc:
/// centre, radius, two angles), R (rectangle: x, y, w, h), Z (close), N (a
/// new sub-path).
struct PathSegment {
  char verb = 'M';
  std::array<double, 6> v{};
};

/// One recorded operation. Consecutive path operations share one `path` op.
struct DrawOp {
  enum class Kind : std::uint8_t {
    path,
    color,
    line_width,
    dash,
    line_cap,
    line_join,
    translate,
    scale,
    rotate,
    transform,
    save,
    restore,
    fill,
    fill_preserve,
    stroke,
    stroke_preserve,
    clip,
    text,
    begin_group,
    end_group,
  };
  Kind kind = Kind::path;
  std::vector<PathSegment> path;  ///< path
  std::array<double, 6> v{};      ///< the numbers of the others (colour: r, g, b, alpha)
  std::vector<double> dashes;     ///< dash
  std::string text;               ///< text: its markup; begin_group: the id
  TextStyle style;                ///< text
  Box box;                        ///< text: where it lies
};

struct DisplayPage {
  std::vector<DrawOp> ops;
};

/// Records what is drawn on it. Pages have the list's size; text is
/// measured by the measurer given (which must outlive the list's drawing).
class DisplayList final : public Drawing {
 public:
  DisplayList(double width, double height, std::string font, const TextMeasurer& measurer);

  double width() const { return width_; }
  double height() const { return height_; }
  /// The font family of every text run (the theme's).
  const std::string& font() const { return font_; }
  const std::vector<DisplayPage>& pages() const { return pages_; }

  const TextMeasurer& measurer() const override { return *measurer_; }
  void next_page() override;

  void move_to(double x, double y) override;
  void line_to(double x, double y) override;
  void curve_to(double x1, double y1, double x2, double y2, double x3, double y3) override;
  void arc(double cx, double cy, double radius, double a0, double a1) override;
  void rectangle(double x, double y, double w, double h) override;
  void close_path() override;
  void new_sub_path() override;

  void save() override;
  void restore() override;
  void set_color(Rgb color, double alpha = 1) override;
  void set_line_width(double width) override;
  void set_dash(std::span<const double> dashes, double offset = 0) override;
  void set_line_cap(LineCap cap) override;
  void set_line_join(LineJoin join) override;
  void translate(double dx, double dy) override;
  void scale(double sx, double sy) override;
  void rotate(double radians) override;
  void transform(const Matrix& m) override;

  void fill() override;
  void fill_preserve() override;
  void stroke() override;
  void stroke_preserve() override;
  void clip() override;

  void text(const std::string& markup, const TextStyle& style, const Box& box) override;
  void begin_group(const std::string& id) override;
  void end_group() override;

 private:
  void segment(char verb, std::array<double, 6> v);
  DrawOp& op(DrawOp::Kind kind);

  double width_;
  double height_;
  std::string font_;
  const TextMeasurer* measurer_;
  std::vector<DisplayPage> pages_;
};

/// Plays page `page` of `list` onto `target`, operation by operation.
void replay(const DisplayList& list, std::size_t page, Drawing& target);

/// {"format": "scenetree/display-list@1", "width", "height", "font",
/// "pages": [[op, ...], ...]}: every op an object with "op" and its values,
/// numbers at full precision (docs/formats.md, "Display lists").
nlohmann::ordered_json to_json(const DisplayList& list);
/// The same as compact JSON text, written directly (to_json(list).dump()
/// byte for byte, without the JSON value in between: the playground sends a
/// frame of 12,000 operations this way). With `significant_digits` > 0,
/// every number is rounded to that many digits first (the playground's
/// page, which paints to a thousandth of a pixel, gets 7: a third of the
/// text to write and to read); 0 keeps full precision, as files do.
std::string to_json_text(const DisplayList& list, int significant_digits = 0);

/// A text run of a page, with the groups it lies in ("scene/labels").
struct TextRun {
  std::string markup;
  TextStyle style;
  Box box;  ///< in page coordinates when no transform was active, else as recorded
  std::string group;
  bool transformed = false;  ///< drawn under a translate, scale, rotate or transform
};
/// Every text run of one page, in drawing order.
std::vector<TextRun> text_runs(const DisplayList& list, std::size_t page);

}  // namespace scenetree::render
