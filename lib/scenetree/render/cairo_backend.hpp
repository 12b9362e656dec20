// The Cairo/Pango backend: text measured by Pango, display lists painted
// into SVG, PDF and PNG files. The only part of the renderer that uses
// Cairo and Pango; this header includes neither.
#pragma once

#include <memory>
#include <string>

#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>

namespace scenetree::render {

/// Text measured by Pango in the given font family, without hinting, as the
/// files lay it out.
class PangoTextMeasurer final : public TextMeasurer {
 public:
  explicit PangoTextMeasurer(std::string font);
  ~PangoTextMeasurer() override;
  PangoTextMeasurer(const PangoTextMeasurer&) = delete;
  PangoTextMeasurer& operator=(const PangoTextMeasurer&) = delete;

  Box measure(const std::string& markup, const TextStyle& style) const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Writes every page of `list` into the PDF `path`. `creation_date` (ISO
/// 8601) replaces the time of writing, so that the same input gives the same
/// bytes; empty: the time of writing. Throws EnvironmentError ("cannot write
/// PATH: reason") and leaves no half-written file.
void write_pdf(const DisplayList& list, const std::string& path,
               const std::string& creation_date = "");
/// Writes page `page` of `list` into `path` as SVG, PNG (kPngScale pixels a
/// point) or a one-page PDF.
void write_page(const DisplayList& list, std::size_t page, Format format, const std::string& path,
                const std::string& creation_date = "");

}  // namespace scenetree::render
