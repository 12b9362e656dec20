// Internal to the renderer: what the views draw on, a Drawing (a display
// list as a rule) with the page's size and the few drawing helpers the panels
// share. All coordinates are in points, y down (the world's y-up flip happens
// in the scene panel). Free of Cairo and Pango.
#pragma once

#include <string>
#include <vector>

#include <scenetree/render/drawing.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/render/text.hpp>

namespace scenetree::render::detail {

/// A page to draw on: the Drawing and its size.
class Canvas {
 public:
  Canvas(Drawing& drawing, double width, double height)
      : pen_(&drawing), width_(width), height_(height) {}

  /// The drawing operations (paths, strokes, text, groups).
  Drawing& pen() const { return *pen_; }
  double width() const { return width_; }
  double height() const { return height_; }

  /// Ends the page, so that the next drawing goes on a new one.
  void next_page() const { pen_->next_page(); }

  // Drawing helpers.
  void set_color(Rgb c, double alpha = 1) const { pen_->set_color(c, alpha); }
  void fill_box(const Box& box, Rgb c, double alpha = 1) const;
  void stroke_box(const Box& box, Rgb c, double line_width) const;
  /// A thin light rule between panels or under a heading (`grey`: its level).
  void rule(double x0, double y0, double x1, double y1, double grey = 0.85) const;
  void rounded_box_path(const Box& box, double radius) const;

  /// The size of a text (Pango markup; plain text when the markup is broken).
  Box measure(const std::string& markup, const TextStyle& style) const;
  /// Draws the text so that the point (ax, ay) of its box (0..1 each: 0 left
  /// or top, 1 right or bottom) lands at (x, y); returns the box it covers.
  Box draw_text(const std::string& markup, const TextStyle& style, double x, double y,
                double ax = 0, double ay = 0) const;

 private:
  Drawing* pen_;
  double width_;
  double height_;
};

/// Begins a group on construction, ends it on destruction.
class Group {
 public:
  Group(const Canvas& canvas, const std::string& id) : pen_(canvas.pen()) { pen_.begin_group(id); }
  ~Group() { pen_.end_group(); }
  Group(const Group&) = delete;
  Group& operator=(const Group&) = delete;

 private:
  Drawing& pen_;
};

// --- what the step frames share (the spatial walkthrough, the scene graph's) ----

/// The margin around a frame's panels.
double frame_margin(const Theme& theme);
/// The header line of a frame ("Step 3 of 9 ...").
TextStyle frame_header_style(const Theme& theme);

/// The caption band of a frame: the largest type size from `start_size` down
/// to 9 at which the tallest of `markups`, wrapped at `width`, takes at most
/// `share` of the frame's height; the height is then capped at `max_share`.
struct CaptionFit {
  double size = 9;
  double height = 0;
};
CaptionFit fit_captions(const Canvas& canvas, const std::vector<std::string>& markups,
                        double start_size, double width, double frame_height, double share,
                        double max_share);

}  // namespace scenetree::render::detail
