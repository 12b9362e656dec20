// The drawing interface every view draws onto: paths, fills, strokes,
// dashes, clips, transforms, text runs with a style, and groups with ids.
// Two implementations: a DisplayList records a frame as data (display_list.hpp,
// free of Cairo and Pango), and the Cairo/Pango backend paints into SVG, PDF
// and PNG files (cairo_backend.hpp). Text is measured by a TextMeasurer, so
// that the layout code needs no font library of its own.
//
// Coordinates are in points, y down. The operations and their meaning follow
// Cairo's (a current path that fill and stroke consume, a state stack of
// colour, line width, dash, cap, join, clip and transform).
#pragma once

#include <span>
#include <string>

namespace scenetree::render {

struct Rgb {
  double r = 0;
  double g = 0;
  double b = 0;
};

/// An axis-aligned box on the page, y down.
struct Box {
  double x = 0;
  double y = 0;
  double w = 0;
  double h = 0;

  double right() const { return x + w; }
  double bottom() const { return y + h; }
  double cx() const { return x + w / 2; }
  double cy() const { return y + h / 2; }
};

/// How a piece of text looks. The text itself is Pango-style markup (<b>,
/// <i>, <sub>, <span>, entities). `wrap_width` > 0 wraps at words; `align`
/// is 0 left, 1 centre, 2 right inside the wrap width.
struct TextStyle {
  double size = 13;
  bool bold = false;
  bool italic = false;
  Rgb color;
  double alpha = 1;
  double wrap_width = -1;
  int align = 0;
  bool halo = false;  ///< a white outline behind the glyphs, for labels over drawings
};

enum class LineCap { butt, round, square };
enum class LineJoin { miter, round, bevel };

/// An affine map x' = xx x + xy y + x0, y' = yx x + yy y + y0 (Cairo's order).
struct Matrix {
  double xx = 1;
  double yx = 0;
  double xy = 0;
  double yy = 1;
  double x0 = 0;
  double y0 = 0;
};

/// Measures text: the size of the box a text run takes (its logical
/// extents; with a wrap width, that width). The box's origin is (0, 0).
class TextMeasurer {
 public:
  virtual ~TextMeasurer() = default;
  virtual Box measure(const std::string& markup, const TextStyle& style) const = 0;
};

/// A measurer without a font library: every character is as wide as the
/// average glyph of DejaVu Sans (bold a little wider), lines are wrapped at
/// spaces. Close to the real sizes, and the same on every machine: for
/// golden display lists and for targets without Pango.
class ApproximateTextMeasurer final : public TextMeasurer {
 public:
  Box measure(const std::string& markup, const TextStyle& style) const override;
};

/// The surface the views draw on.
class Drawing {
 public:
  virtual ~Drawing() = default;

  virtual const TextMeasurer& measurer() const = 0;
  /// Ends the page; what follows goes on the next one (a PDF's next page, a
  /// display list's next page). The state carries over, as in Cairo: the
  /// views leave it as they found it (save and restore in pairs).
  virtual void next_page() = 0;

  // The current path.
  virtual void move_to(double x, double y) = 0;
  virtual void line_to(double x, double y) = 0;
  virtual void curve_to(double x1, double y1, double x2, double y2, double x3, double y3) = 0;
  /// A circular arc around (cx, cy) from angle a0 to a1 (radians, increasing),
  /// joined to the current point by a line.
  virtual void arc(double cx, double cy, double radius, double a0, double a1) = 0;
  virtual void rectangle(double x, double y, double w, double h) = 0;
  virtual void close_path() = 0;
  /// Starts a new piece of the path without a line from the current point.
  virtual void new_sub_path() = 0;

  // The state.
  virtual void save() = 0;
  virtual void restore() = 0;
  virtual void set_color(Rgb color, double alpha = 1) = 0;
  virtual void set_line_width(double width) = 0;
  /// On and off lengths; an empty span ends dashing.
  virtual void set_dash(std::span<const double> dashes, double offset = 0) = 0;
  virtual void set_line_cap(LineCap cap) = 0;
  virtual void set_line_join(LineJoin join) = 0;
  virtual void translate(double dx, double dy) = 0;
  virtual void scale(double sx, double sy) = 0;
  virtual void rotate(double radians) = 0;
  virtual void transform(const Matrix& m) = 0;

  // Painting: each consumes the current path unless it is "preserve".
  virtual void fill() = 0;
  virtual void fill_preserve() = 0;
  virtual void stroke() = 0;
  virtual void stroke_preserve() = 0;
  /// Narrows the clip to the current path (intersected), then clears it.
  virtual void clip() = 0;

  /// A text run whose box (as the measurer gives it) has its top-left
  /// corner at (x, y) in the current transform; `box` is that box, kept by
  /// the display list so that labels can be checked for size and overlap.
  virtual void text(const std::string& markup, const TextStyle& style, const Box& box) = 0;

  /// Groups name parts of a frame ("scene", "tree", "stack", "caption"):
  /// they nest, and change nothing in the picture.
  virtual void begin_group(const std::string& id) = 0;
  virtual void end_group() = 0;
};

}  // namespace scenetree::render
