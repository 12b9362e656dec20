#include <scenetree/render/cairo_backend.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <pango/pangocairo.h>

#include <scenetree/core/error.hpp>

namespace scenetree::render {

namespace {

// Pango 1.50 sizes <sub> wrongly when the page is scaled (the PNG's 2x):
// an explicit smaller span with a rise looks the same everywhere.
std::string expand_subscripts(const std::string& markup, double size) {
  const std::string open = "<span size=\"70%\" rise=\"" +
                           std::to_string(-static_cast<long>(size * 0.2 * PANGO_SCALE)) + "\">";
  std::string out;
  out.reserve(markup.size());
  for (std::size_t i = 0; i < markup.size();) {
    if (markup.compare(i, 5, "<sub>") == 0) {
      out += open;
      i += 5;
    } else if (markup.compare(i, 6, "</sub>") == 0) {
      out += "</span>";
      i += 6;
    } else {
      out += markup[i++];
    }
  }
  return out;
}

// Pango wants valid UTF-8; invalid bytes become U+FFFD.
std::string valid_utf8(const std::string& text) {
  if (g_utf8_validate(text.data(), static_cast<gssize>(text.size()), nullptr)) return text;
  gchar* fixed = g_utf8_make_valid(text.data(), static_cast<gssize>(text.size()));
  std::string out(fixed);
  g_free(fixed);
  return out;
}

// No hinting, so that text is laid out alike in SVG, PDF and PNG.
void set_unhinted(PangoContext* context) {
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(context, options);
  cairo_font_options_destroy(options);
}

PangoLayout* make_layout(PangoContext* context, const std::string& font, const std::string& markup,
                         const TextStyle& style) {
  PangoLayout* layout = pango_layout_new(context);
  PangoFontDescription* description = pango_font_description_new();
  pango_font_description_set_family(description, font.c_str());
  // Absolute size: one point of text is one unit of the page.
  pango_font_description_set_absolute_size(description, std::max(1.0, style.size) * PANGO_SCALE);
  pango_font_description_set_weight(description,
                                    style.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_font_description_set_style(description,
                                   style.italic ? PANGO_STYLE_ITALIC : PANGO_STYLE_NORMAL);
  pango_layout_set_font_description(layout, description);
  pango_font_description_free(description);

  if (style.wrap_width > 0) {
    pango_layout_set_width(layout, static_cast<int>(style.wrap_width * PANGO_SCALE));
    pango_layout_set_wrap(layout, PANGO_WRAP_WORD_CHAR);
  }
  pango_layout_set_alignment(layout, style.align == 1   ? PANGO_ALIGN_CENTER
                                     : style.align == 2 ? PANGO_ALIGN_RIGHT
                                                        : PANGO_ALIGN_LEFT);
  // Check the markup first: pango_layout_set_markup would print a warning.
  const std::string plain = valid_utf8(markup);
  const std::string text = expand_subscripts(plain, style.size);
  if (pango_parse_markup(text.c_str(), -1, 0, nullptr, nullptr, nullptr, nullptr)) {
    pango_layout_set_markup(layout, text.c_str(), -1);
  } else {
    pango_layout_set_text(layout, plain.c_str(), -1);
  }
  return layout;
}

Box logical_box(PangoLayout* layout, const TextStyle& style, double* left_bearing = nullptr) {
  PangoRectangle logical;
  pango_layout_get_extents(layout, nullptr, &logical);
  if (left_bearing) *left_bearing = logical.x / double(PANGO_SCALE);
  const double w = style.wrap_width > 0 ? style.wrap_width : logical.width / double(PANGO_SCALE);
  return {0, 0, w, logical.height / double(PANGO_SCALE)};
}

// Paints onto a Cairo context; text through Pango.
class CairoDrawing final : public Drawing {
 public:
  CairoDrawing(cairo_t* cr, std::string font, const TextMeasurer& measurer)
      : cr_(cr),
        font_(std::move(font)),
        measurer_(measurer),
        pango_(pango_cairo_create_context(cr)) {
    set_unhinted(pango_);
  }
  ~CairoDrawing() override { g_object_unref(pango_); }
  CairoDrawing(const CairoDrawing&) = delete;
  CairoDrawing& operator=(const CairoDrawing&) = delete;

  const TextMeasurer& measurer() const override { return measurer_; }
  void next_page() override { cairo_show_page(cr_); }

  void move_to(double x, double y) override { cairo_move_to(cr_, x, y); }
  void line_to(double x, double y) override { cairo_line_to(cr_, x, y); }
  void curve_to(double x1, double y1, double x2, double y2, double x3, double y3) override {
    cairo_curve_to(cr_, x1, y1, x2, y2, x3, y3);
  }
  void arc(double cx, double cy, double radius, double a0, double a1) override {
    cairo_arc(cr_, cx, cy, radius, a0, a1);
  }
  void rectangle(double x, double y, double w, double h) override {
    cairo_rectangle(cr_, x, y, w, h);
  }
  void close_path() override { cairo_close_path(cr_); }
  void new_sub_path() override { cairo_new_sub_path(cr_); }

  void save() override { cairo_save(cr_); }
  void restore() override { cairo_restore(cr_); }
  void set_color(Rgb c, double alpha) override {
    if (alpha >= 1)
      cairo_set_source_rgb(cr_, c.r, c.g, c.b);
    else
      cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
  }
  void set_line_width(double width) override { cairo_set_line_width(cr_, width); }
  void set_dash(std::span<const double> dashes, double offset) override {
    cairo_set_dash(cr_, dashes.empty() ? nullptr : dashes.data(), static_cast<int>(dashes.size()),
                   offset);
  }
  void set_line_cap(LineCap cap) override {
    cairo_set_line_cap(cr_, cap == LineCap::butt    ? CAIRO_LINE_CAP_BUTT
                            : cap == LineCap::round ? CAIRO_LINE_CAP_ROUND
                                                    : CAIRO_LINE_CAP_SQUARE);
  }
  void set_line_join(LineJoin join) override {
    cairo_set_line_join(cr_, join == LineJoin::miter   ? CAIRO_LINE_JOIN_MITER
                             : join == LineJoin::round ? CAIRO_LINE_JOIN_ROUND
                                                       : CAIRO_LINE_JOIN_BEVEL);
  }
  void translate(double dx, double dy) override { cairo_translate(cr_, dx, dy); }
  void scale(double sx, double sy) override { cairo_scale(cr_, sx, sy); }
  void rotate(double radians) override { cairo_rotate(cr_, radians); }
  void transform(const Matrix& m) override {
    cairo_matrix_t cm;
    cairo_matrix_init(&cm, m.xx, m.yx, m.xy, m.yy, m.x0, m.y0);
    cairo_transform(cr_, &cm);
  }

  void fill() override { cairo_fill(cr_); }
  void fill_preserve() override { cairo_fill_preserve(cr_); }
  void stroke() override { cairo_stroke(cr_); }
  void stroke_preserve() override { cairo_stroke_preserve(cr_); }
  void clip() override { cairo_clip(cr_); }

  void text(const std::string& markup, const TextStyle& style, const Box& box) override {
    PangoLayout* layout = make_layout(pango_, font_, markup, style);
    pango_cairo_update_layout(cr_, layout);
    double left_bearing = 0;
    logical_box(layout, style, &left_bearing);
    // Unwrapped text may start right of the layout origin (logical.x).
    const double origin_x = style.wrap_width > 0 ? box.x : box.x - left_bearing;
    cairo_save(cr_);
    cairo_move_to(cr_, origin_x, box.y);
    if (style.halo) {
      pango_cairo_layout_path(cr_, layout);
      cairo_set_source_rgba(cr_, 1, 1, 1, 0.9 * style.alpha);
      cairo_set_line_width(cr_, std::max(2.0, style.size * 0.28));
      cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
      cairo_stroke(cr_);
      cairo_move_to(cr_, origin_x, box.y);
    }
    set_color(style.color, style.alpha);
    pango_cairo_show_layout(cr_, layout);
    cairo_restore(cr_);
    g_object_unref(layout);
  }

  // Groups change nothing in a file.
  void begin_group(const std::string&) override {}
  void end_group() override {}

 private:
  cairo_t* cr_;
  std::string font_;
  const TextMeasurer& measurer_;
  PangoContext* pango_;
};

// One output file: the FILE, the surface and the context; removes the file
// unless finish() succeeded.
class CairoFile {
 public:
  CairoFile(Format format, std::string path, double width, double height)
      : format_(format), path_(std::move(path)) {
    file_ = std::fopen(path_.c_str(), "wb");
    if (!file_) throw EnvironmentError("cannot write " + path_ + ": " + std::strerror(errno));
    switch (format_) {
      case Format::svg:
        surface_ =
            cairo_svg_surface_create_for_stream(&CairoFile::write_chunk, this, width, height);
        // Points, so that an SVG and a PDF of the same frame have the same size.
        cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PT);
        break;
      case Format::pdf:
        surface_ =
            cairo_pdf_surface_create_for_stream(&CairoFile::write_chunk, this, width, height);
        cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "scenetree");
        break;
      case Format::png:
        surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32,
                                              static_cast<int>(std::lround(width * kPngScale)),
                                              static_cast<int>(std::lround(height * kPngScale)));
        break;
    }
    cr_ = cairo_create(surface_);
    if (format_ == Format::png) cairo_scale(cr_, kPngScale, kPngScale);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  }
  ~CairoFile() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);  // SVG, PDF: may still write
    if (file_) {
      std::fclose(file_);
      // Not finished: an exception is on its way; leave no half-written file.
      if (!finished_) std::remove(path_.c_str());
    }
  }
  CairoFile(const CairoFile&) = delete;
  CairoFile& operator=(const CairoFile&) = delete;

  cairo_t* cr() const { return cr_; }

  void set_creation_date(const std::string& iso_date) {
    if (format_ == Format::pdf && !iso_date.empty())
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, iso_date.c_str());
  }

  void finish() {
    if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) fail(cairo_status_to_string(cairo_status(cr_)));
    cairo_status_t status = CAIRO_STATUS_SUCCESS;
    if (format_ == Format::png) {
      cairo_surface_flush(surface_);
      status = cairo_surface_write_to_png_stream(surface_, &CairoFile::write_chunk, this);
    } else {
      cairo_surface_finish(surface_);
      status = cairo_surface_status(surface_);
    }
    if (status != CAIRO_STATUS_SUCCESS)
      fail(write_errno_ ? std::strerror(write_errno_) : cairo_status_to_string(status));
    std::FILE* file = file_;
    file_ = nullptr;
    const bool flushed = std::fflush(file) == 0;
    const int flush_errno = errno;
    if (std::fclose(file) != 0 || !flushed) {
      std::remove(path_.c_str());
      finished_ = true;  // nothing left for the destructor to clean up
      fail(std::strerror(flushed ? errno : flush_errno));
    }
    finished_ = true;
  }

 private:
  [[noreturn]] void fail(const std::string& reason) {
    throw EnvironmentError("cannot write " + path_ + ": " + reason);
  }
  static cairo_status_t write_chunk(void* closure, const unsigned char* data, unsigned int length) {
    auto* self = static_cast<CairoFile*>(closure);
    if (!self->file_) return CAIRO_STATUS_WRITE_ERROR;
    if (std::fwrite(data, 1, length, self->file_) != length) {
      self->write_errno_ = errno;
      return CAIRO_STATUS_WRITE_ERROR;
    }
    return CAIRO_STATUS_SUCCESS;
  }

  Format format_;
  std::string path_;
  std::FILE* file_ = nullptr;
  int write_errno_ = 0;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  bool finished_ = false;
};

}  // namespace

struct PangoTextMeasurer::State {
  std::string font;
  PangoContext* context = nullptr;
};

PangoTextMeasurer::PangoTextMeasurer(std::string font) : state_(std::make_unique<State>()) {
  state_->font = std::move(font);
  state_->context = pango_font_map_create_context(pango_cairo_font_map_get_default());
  set_unhinted(state_->context);
}

PangoTextMeasurer::~PangoTextMeasurer() {
  g_object_unref(state_->context);
}

Box PangoTextMeasurer::measure(const std::string& markup, const TextStyle& style) const {
  PangoLayout* layout = make_layout(state_->context, state_->font, markup, style);
  const Box box = logical_box(layout, style);
  g_object_unref(layout);
  return box;
}

void write_pdf(const DisplayList& list, const std::string& path, const std::string& creation_date) {
  CairoFile file(Format::pdf, path, list.width(), list.height());
  file.set_creation_date(creation_date);
  CairoDrawing drawing(file.cr(), list.font(), list.measurer());
  for (std::size_t i = 0; i < list.pages().size(); ++i) {
    if (i > 0) drawing.next_page();
    replay(list, i, drawing);
  }
  file.finish();
}

void write_page(const DisplayList& list, std::size_t page, Format format, const std::string& path,
                const std::string& creation_date) {
  CairoFile file(format, path, list.width(), list.height());
  file.set_creation_date(creation_date);
  CairoDrawing drawing(file.cr(), list.font(), list.measurer());
  replay(list, page, drawing);
  file.finish();
}

}  // namespace scenetree::render
