#include <scenetree/render/canvas.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <numbers>

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <scenetree/core/error.hpp>

namespace scenetree::render::detail {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_alnum(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

void append_escaped(std::string& out, char c) {
  switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
  }
}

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

}  // namespace

Rgb parse_color(const std::string& hex) {
  if (hex.size() != 7 || hex[0] != '#') return {};
  double channel[3];
  for (int i = 0; i < 3; ++i) {
    const int hi = hex_digit(hex[1 + 2 * i]);
    const int lo = hex_digit(hex[2 + 2 * i]);
    if (hi < 0 || lo < 0) return {};
    channel[i] = (hi * 16 + lo) / 255.0;
  }
  return {channel[0], channel[1], channel[2]};
}

Rgb mix(Rgb a, Rgb b, double f) {
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

std::string valid_utf8(const std::string& text) {
  if (g_utf8_validate(text.data(), static_cast<gssize>(text.size()), nullptr)) return text;
  gchar* fixed = g_utf8_make_valid(text.data(), static_cast<gssize>(text.size()));
  std::string out(fixed);
  g_free(fixed);
  return out;
}

std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : valid_utf8(text)) append_escaped(out, c);
  return out;
}

std::string caption_markup(const std::string& text) {
  // The captions write the lecture's points as P_N, P_F, P_2: a capital P
  // standing alone, an underscore, then letters or digits.
  const std::string plain = valid_utf8(text);
  std::string out;
  std::size_t i = 0;
  while (i < plain.size()) {
    const bool starts_word = i == 0 || !(is_alnum(plain[i - 1]) || plain[i - 1] == '_');
    if (starts_word && plain[i] == 'P' && i + 2 < plain.size() && plain[i + 1] == '_' &&
        is_alnum(plain[i + 2])) {
      std::size_t end = i + 2;
      while (end < plain.size() && is_alnum(plain[end])) ++end;
      out += "P<sub>" + escape_markup(plain.substr(i + 2, end - i - 2)) + "</sub>";
      i = end;
      continue;
    }
    // "t = 4.20" never breaks across lines.
    if (plain.compare(i, 4, "t = ") == 0 && (i == 0 || !is_alnum(plain[i - 1]))) {
      out += "t\u00A0=\u00A0";
      i += 4;
      continue;
    }
    append_escaped(out, plain[i]);
    ++i;
  }
  return out;
}

std::string format_number(double value, bool czech) {
  if (!std::isfinite(value)) return value > 0 ? "\xE2\x88\x9E" : "-\xE2\x88\x9E";
  return captions::number(value, czech);
}

// ---------------------------------------------------------------------------
// Canvas

Canvas::Canvas(Format format, std::string path, double width, double height, std::string font)
    : format_(format),
      path_(std::move(path)),
      width_(width),
      height_(height),
      font_(std::move(font)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) {
    throw EnvironmentError("cannot write " + path_ + ": " + std::strerror(errno));
  }
  switch (format_) {
    case Format::svg:
      surface_ = cairo_svg_surface_create_for_stream(&Canvas::write_chunk, this, width_, height_);
      // Points, so that an SVG and a PDF of the same frame have the same size.
      cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PT);
      break;
    case Format::pdf:
      surface_ = cairo_pdf_surface_create_for_stream(&Canvas::write_chunk, this, width_, height_);
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "scenetree");
      break;
    case Format::png:
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32,
                                            static_cast<int>(std::lround(width_ * kPngScale)),
                                            static_cast<int>(std::lround(height_ * kPngScale)));
      break;
  }
  cr_ = cairo_create(surface_);
  if (format_ == Format::png) cairo_scale(cr_, kPngScale, kPngScale);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);

  pango_ = pango_cairo_create_context(cr_);
  // No hinting, so that text is laid out alike in SVG, PDF and PNG.
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(pango_, options);
  cairo_font_options_destroy(options);
}

Canvas::~Canvas() {
  if (pango_) g_object_unref(pango_);
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);  // SVG, PDF: may still write
  if (file_) {
    std::fclose(file_);
    // Not finished: an exception is on its way; leave no half-written file.
    if (!finished_) std::remove(path_.c_str());
  }
}

cairo_status_t Canvas::write_chunk(void* closure, const unsigned char* data, unsigned int length) {
  auto* self = static_cast<Canvas*>(closure);
  if (!self->file_) return CAIRO_STATUS_WRITE_ERROR;
  if (std::fwrite(data, 1, length, self->file_) != length) {
    self->write_errno_ = errno;
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

void Canvas::fail(const std::string& reason) {
  throw EnvironmentError("cannot write " + path_ + ": " + reason);
}

void Canvas::set_pdf_creation_date(const char* iso_date) {
  if (format_ == Format::pdf)
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, iso_date);
}

void Canvas::next_page() {
  // Each page starts from a clean state: no clip or transform left over.
  cairo_show_page(cr_);
}

void Canvas::finish() {
  if (finished_) return;
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) fail(cairo_status_to_string(cairo_status(cr_)));
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format_ == Format::png) {
    cairo_surface_flush(surface_);
    status = cairo_surface_write_to_png_stream(surface_, &Canvas::write_chunk, this);
  } else {
    cairo_surface_finish(surface_);
    status = cairo_surface_status(surface_);
  }
  if (status != CAIRO_STATUS_SUCCESS) {
    fail(write_errno_ ? std::strerror(write_errno_) : cairo_status_to_string(status));
  }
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

void Canvas::set_color(Rgb c, double alpha) const {
  if (alpha >= 1)
    cairo_set_source_rgb(cr_, c.r, c.g, c.b);
  else
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
}

void Canvas::fill_box(const Box& box, Rgb c, double alpha) const {
  cairo_rectangle(cr_, box.x, box.y, box.w, box.h);
  set_color(c, alpha);
  cairo_fill(cr_);
}

void Canvas::stroke_box(const Box& box, Rgb c, double line_width) const {
  cairo_rectangle(cr_, box.x, box.y, box.w, box.h);
  set_color(c);
  cairo_set_line_width(cr_, line_width);
  cairo_stroke(cr_);
}

void Canvas::rounded_box_path(const Box& box, double radius) const {
  const double r = std::max(0.0, std::min({radius, box.w / 2, box.h / 2}));
  const double pi = std::numbers::pi;
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, box.right() - r, box.y + r, r, -pi / 2, 0);
  cairo_arc(cr_, box.right() - r, box.bottom() - r, r, 0, pi / 2);
  cairo_arc(cr_, box.x + r, box.bottom() - r, r, pi / 2, pi);
  cairo_arc(cr_, box.x + r, box.y + r, r, pi, 3 * pi / 2);
  cairo_close_path(cr_);
}

PangoLayout* Canvas::make_layout(const std::string& markup, const TextStyle& style) const {
  PangoLayout* layout = pango_layout_new(pango_);
  PangoFontDescription* font = pango_font_description_new();
  pango_font_description_set_family(font, font_.c_str());
  // Absolute size: one point of text is one unit of the page.
  pango_font_description_set_absolute_size(font, std::max(1.0, style.size) * PANGO_SCALE);
  pango_font_description_set_weight(font, style.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_font_description_set_style(font, style.italic ? PANGO_STYLE_ITALIC : PANGO_STYLE_NORMAL);
  pango_layout_set_font_description(layout, font);
  pango_font_description_free(font);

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

Box Canvas::measure(const std::string& markup, const TextStyle& style) const {
  PangoLayout* layout = make_layout(markup, style);
  pango_cairo_update_layout(cr_, layout);
  PangoRectangle logical;
  pango_layout_get_extents(layout, nullptr, &logical);
  g_object_unref(layout);
  const double w = style.wrap_width > 0 ? style.wrap_width : logical.width / double(PANGO_SCALE);
  return {0, 0, w, logical.height / double(PANGO_SCALE)};
}

Box Canvas::draw_text(const std::string& markup, const TextStyle& style, double x, double y,
                      double ax, double ay) const {
  PangoLayout* layout = make_layout(markup, style);
  pango_cairo_update_layout(cr_, layout);
  PangoRectangle logical;
  pango_layout_get_extents(layout, nullptr, &logical);
  const double w = style.wrap_width > 0 ? style.wrap_width : logical.width / double(PANGO_SCALE);
  const double h = logical.height / double(PANGO_SCALE);
  const double left = x - ax * w;
  const double top = y - ay * h;
  // Unwrapped text may start right of the layout origin (logical.x).
  const double origin_x = style.wrap_width > 0 ? left : left - logical.x / double(PANGO_SCALE);

  cairo_save(cr_);
  cairo_move_to(cr_, origin_x, top);
  if (style.halo) {
    pango_cairo_layout_path(cr_, layout);
    cairo_set_source_rgba(cr_, 1, 1, 1, 0.9 * style.alpha);
    cairo_set_line_width(cr_, std::max(2.0, style.size * 0.28));
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr_);
    cairo_move_to(cr_, origin_x, top);
  }
  set_color(style.color, style.alpha);
  pango_cairo_show_layout(cr_, layout);
  cairo_restore(cr_);
  g_object_unref(layout);
  return {left, top, w, h};
}

double frame_margin(const Theme& theme) {
  return std::clamp(std::min(theme.width, theme.height) * 0.025, 6.0, 24.0);
}

TextStyle frame_header_style(const Theme& theme) {
  TextStyle style;
  style.size = theme.font_size * 1.1;
  style.color = parse_color(theme.text);
  return style;
}

CaptionFit fit_captions(const Canvas& canvas, const std::vector<std::string>& markups,
                        double start_size, double width, double frame_height, double share,
                        double max_share) {
  TextStyle style;
  style.wrap_width = width;
  double size = start_size;
  double height = 0;
  for (; size >= 9; size -= 1) {
    style.size = size;
    height = canvas.measure("X", style).h;
    for (const std::string& markup : markups)
      height = std::max(height, canvas.measure(markup, style).h);
    if (height <= frame_height * share) break;
  }
  return {std::max(9.0, size), std::min(height, frame_height * max_share)};
}

}  // namespace scenetree::render::detail
