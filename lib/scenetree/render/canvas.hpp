// Internal to the renderer: a Cairo surface writing to one file (SVG, PNG or
// PDF) and the few drawing helpers the panels share, text through Pango.
// All coordinates are in points, y down (the world's y-up flip happens in
// the scene panel).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <cairo.h>
#include <pango/pangocairo.h>

#include <scenetree/render/render.hpp>
#include <scenetree/render/text.hpp>

namespace scenetree::render::detail {

/// How a piece of text looks. `wrap_width` > 0 wraps at words; `align` is
/// 0 left, 1 centre, 2 right inside the wrap width.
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

/// One output file: owns the FILE, the surface, the cairo_t and a Pango
/// context. Drawing is in points; PNG pages are scaled by kPngScale.
class Canvas {
 public:
  /// Opens `path` for writing; throws EnvironmentError when it cannot.
  /// `font` is the family of all text (the theme's).
  Canvas(Format format, std::string path, double width, double height, std::string font);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  double width() const { return width_; }
  double height() const { return height_; }

  /// PDF: ends the page, so that the next drawing goes on a new one.
  void next_page();
  /// PDF: the document's creation date (ISO 8601, "2000-01-01T00:00:00Z")
  /// instead of the time of writing, so that the same input gives the same
  /// bytes. Nothing for other formats.
  void set_pdf_creation_date(const char* iso_date);
  /// Writes everything out and closes the file; throws EnvironmentError
  /// ("cannot write PATH: reason") when anything went wrong.
  void finish();

  // Drawing helpers.
  void set_color(Rgb c, double alpha = 1) const;
  void fill_box(const Box& box, Rgb c, double alpha = 1) const;
  void stroke_box(const Box& box, Rgb c, double line_width) const;
  void rounded_box_path(const Box& box, double radius) const;

  /// The size of a text (Pango markup; plain text when the markup is broken).
  Box measure(const std::string& markup, const TextStyle& style) const;
  /// Draws the text so that the point (ax, ay) of its box (0..1 each: 0 left
  /// or top, 1 right or bottom) lands at (x, y); returns the box it covers.
  Box draw_text(const std::string& markup, const TextStyle& style, double x, double y,
                double ax = 0, double ay = 0) const;

 private:
  PangoLayout* make_layout(const std::string& markup, const TextStyle& style) const;
  void fail(const std::string& reason);
  static cairo_status_t write_chunk(void* closure, const unsigned char* data, unsigned int length);

  Format format_;
  std::string path_;
  double width_;
  double height_;
  std::string font_;
  std::FILE* file_ = nullptr;
  int write_errno_ = 0;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  PangoContext* pango_ = nullptr;
  bool finished_ = false;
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
