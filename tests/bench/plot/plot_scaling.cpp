// Draws how a ray's cost grows with N from scenetree-bench's JSON output
// (--benchmark_format=json or --benchmark_out): one panel per distribution
// and ray kind, CPU time per ray against N on a logarithmic axis, one line per
// structure. On such an axis c * log N is a straight line, so a structure
// whose cost grows like log N (the lecture's claim for hierarchies) shows a
// straight line and one that grows like a power of N bends upwards.
//
//   scenetree-bench-plot results.json docs/figures/ray2d-scaling.png
//
// With repetitions, the median aggregate is taken.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

struct Series {
  std::map<long, double> us_per_ray;  // N -> microseconds
};

const char* const kDistributions[] = {"uniform", "clustered", "thin", "large"};
const char* const kKinds[] = {"short", "long"};
struct Style {
  const char* structure;
  double r, g, b;
  bool dashed;
};
const Style kStyles[] = {
    {"bvh", 0.84, 0.15, 0.16, false},      {"kdtree", 0.12, 0.47, 0.71, false},
    {"quadtree", 0.17, 0.63, 0.17, false}, {"grid", 0.58, 0.40, 0.74, false},
    {"boost_path", 0.2, 0.2, 0.2, true},   {"boost_intersects", 0.55, 0.55, 0.55, true},
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == '/') {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return parts;
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double align = 0) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scenetree-bench-plot RESULTS.json OUT.png\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Google Benchmark writes NaN (the spread of a counter that is always 0),
  // which JSON does not have: read it as null.
  for (std::size_t at = content.find(": NaN"); at != std::string::npos;
       at = content.find(": NaN", at))
    content.replace(at, 5, ": null");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(content);
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "%s: not JSON: %s\n", argv[1], e.what());
    return 2;
  }
  if (!doc.contains("benchmarks") || !doc["benchmarks"].is_array()) {
    std::fprintf(stderr, "%s: /benchmarks: missing, not Google Benchmark's output\n", argv[1]);
    return 2;
  }
  // (distribution, kind, structure) -> series
  std::map<std::string, Series> data;
  for (const auto& b : doc["benchmarks"]) {
    const std::string run_name = b.value("run_name", b.value("name", ""));
    const std::vector<std::string> parts = split(run_name);
    if (parts.size() != 5 || parts[0] != "Query") continue;
    const bool aggregate = b.value("run_type", "") == "aggregate";
    if (aggregate && b.value("aggregate_name", "") != "median") continue;
    const double items = b.value("items_per_second", 0.0);
    if (items <= 0) continue;
    const std::string key = parts[2] + "/" + parts[3] + "/" + parts[1];
    Series& series = data[key];
    const long n = std::stol(parts[4]);
    // A median aggregate wins over single runs of the same benchmark.
    if (aggregate || !series.us_per_ray.count(n)) series.us_per_ray[n] = 1e6 / items;
  }

  constexpr int kPanelW = 330;
  constexpr int kPanelH = 250;
  constexpr int kMarginL = 60;
  constexpr int kMarginT = 60;
  constexpr int kGap = 45;
  constexpr int kLegendH = 40;
  const int width = kMarginL + 4 * (kPanelW + kGap);
  const int height = kMarginT + 2 * (kPanelH + kGap + 20) + kLegendH;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, kMarginL, 28,
       "CPU time per ray (microseconds) against N boxes; N on a log axis, so c log N is a straight "
       "line",
       15);

  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 4; ++col) {
      const double x0 = kMarginL + col * (kPanelW + kGap);
      const double y0 = kMarginT + row * (kPanelH + kGap + 20);
      // The panel's scale: the largest time of the structures drawn, but for
      // boost_intersects, whose long rays take up to 100 times as long (its
      // line is cut at the top, the tables give its figures).
      double top = 0;
      for (const Style& s : kStyles) {
        if (std::string(s.structure) == "boost_intersects") continue;
        const auto it =
            data.find(std::string(kDistributions[col]) + "/" + kKinds[row] + "/" + s.structure);
        if (it == data.end()) continue;
        for (const auto& [n, us] : it->second.us_per_ray) top = std::max(top, us);
      }
      if (top <= 0) top = 1;
      // A round top: 1, 2 or 5 times a power of ten.
      const double p = std::pow(10, std::floor(std::log10(top)));
      double nice = p;
      for (const double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= top) {
          nice = m * p;
          break;
        }
      top = nice;
      const auto px = [&](double n) { return x0 + (std::log10(n) - 3) / 3 * kPanelW; };
      const auto py = [&](double us) { return y0 + kPanelH - us / top * kPanelH; };

      cairo_set_line_width(cr, 1);
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
      for (int k = 0; k <= 4; ++k) {
        cairo_move_to(cr, x0, py(top * k / 4));
        cairo_line_to(cr, x0 + kPanelW, py(top * k / 4));
      }
      for (int e = 3; e <= 6; ++e) {
        cairo_move_to(cr, px(std::pow(10, e)), y0);
        cairo_line_to(cr, px(std::pow(10, e)), y0 + kPanelH);
      }
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_rectangle(cr, x0, y0, kPanelW, kPanelH);
      cairo_stroke(cr);
      std::string title = kDistributions[col];
      title += ", ";
      title += kKinds[row];
      title += " rays";
      text(cr, x0 + kPanelW / 2.0, y0 - 8, title, 13, 0.5);
      for (int e = 3; e <= 6; ++e) {
        std::string label = "1e";
        label += std::to_string(e);
        text(cr, px(std::pow(10, e)), y0 + kPanelH + 15, label, 11, 0.5);
      }
      for (int k = 0; k <= 4; ++k) {
        char label[32];
        std::snprintf(label, sizeof label, "%g", top * k / 4);
        text(cr, x0 - 5, py(top * k / 4) + 4, label, 11, 1);
      }
      for (const Style& s : kStyles) {
        const auto it =
            data.find(std::string(kDistributions[col]) + "/" + kKinds[row] + "/" + s.structure);
        if (it == data.end()) continue;
        cairo_set_source_rgb(cr, s.r, s.g, s.b);
        cairo_set_line_width(cr, 2);
        const double dash[] = {6, 4};
        cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
        bool first = true;
        for (const auto& [n, us] : it->second.us_per_ray) {
          // Off the panel (a peer far slower than the rest): clipped at the top.
          const double y = std::max(py(us), y0);
          if (first)
            cairo_move_to(cr, px(static_cast<double>(n)), y);
          else
            cairo_line_to(cr, px(static_cast<double>(n)), y);
          first = false;
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, dash, 0, 0);
        for (const auto& [n, us] : it->second.us_per_ray) {
          cairo_arc(cr, px(static_cast<double>(n)), std::max(py(us), y0), 3, 0, 2 * M_PI);
          cairo_fill(cr);
        }
      }
    }
  }
  // The legend.
  double lx = kMarginL;
  const double ly = height - kLegendH / 2.0;
  for (const Style& s : kStyles) {
    cairo_set_source_rgb(cr, s.r, s.g, s.b);
    cairo_set_line_width(cr, 2);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    cairo_move_to(cr, lx, ly);
    cairo_line_to(cr, lx + 30, ly);
    cairo_stroke(cr);
    cairo_set_dash(cr, dash, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, lx + 36, ly + 5, s.structure, 13);
    lx += 190;
  }
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, argv[2]);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    std::fprintf(stderr, "%s: cannot write: %s\n", argv[2], cairo_status_to_string(status));
    return 1;
  }
  return 0;
}
