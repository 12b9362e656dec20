// Themes from JSON, and the output format from a file name.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/render/render.hpp>

namespace scenetree::render {

namespace {

using json = nlohmann::ordered_json;

// RFC 6901: "~" and "/" inside a key are escaped.
bool is_hex_color(const std::string& text) {
  if (text.size() != 7 || text[0] != '#') return false;
  return std::all_of(text.begin() + 1, text.end(),
                     [](unsigned char c) { return std::isxdigit(c) != 0; });
}

// Reads one key's value into the theme, or throws with its pointer.
class ThemeReader {
 public:
  ThemeReader(const std::string& file, std::string pointer)
      : file_(file), where_(std::move(pointer)) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(file_, where_, message);
  }

  std::string string(const json& value) const {
    if (!value.is_string()) fail("expected a string");
    return value.get<std::string>();
  }

  std::string color(const json& value) const {
    if (!value.is_string() || !is_hex_color(value.get<std::string>())) {
      fail("expected a colour \"#rrggbb\"");
    }
    return value.get<std::string>();
  }

  double number(const json& value, double max) const {
    if (!value.is_number()) fail("expected a number");
    const double x = value.get<double>();
    if (!std::isfinite(x) || x <= 0 || x > max) {
      fail("must be a number greater than 0 and at most " + std::to_string(static_cast<int>(max)));
    }
    return x;
  }

  bool boolean(const json& value) const {
    if (!value.is_boolean()) fail("expected true or false");
    return value.get<bool>();
  }

 private:
  const std::string& file_;
  std::string where_;
};

}  // namespace

Theme theme_from_json(const json& value, const std::string& file, const std::string& pointer,
                      const Theme& base) {
  if (!value.is_object()) throw InputError(file, pointer, "a theme must be a JSON object");
  Theme theme = base;
  for (const auto& [key, item] : value.items()) {
    // The readers' pointer: "~" and "/" escaped, control characters too (a
    // key with a line break must not break the error line).
    const ThemeReader read(file, io::pointer_append(pointer, key));
    if (key == "format") {
      if (!item.is_string() || item.get<std::string>() != "scenetree/theme@1") {
        read.fail("expected \"scenetree/theme@1\"");
      }
    } else if (key == "language") {
      theme.language = read.string(item);
      if (theme.language != "en" && theme.language != "cs") read.fail("expected \"en\" or \"cs\"");
    } else if (key == "width") {
      theme.width = read.number(item, 4000);  // a PNG is twice as wide
    } else if (key == "height") {
      theme.height = read.number(item, 4000);
    } else if (key == "font") {
      theme.font = read.string(item);
      if (theme.font.empty()) read.fail("the font name must not be empty");
    } else if (key == "font_size") {
      theme.font_size = read.number(item, 200);
    } else if (key == "show_grid_labels") {
      theme.show_grid_labels = read.boolean(item);
    } else if (key == "figure_only") {
      theme.figure_only = read.boolean(item);
    } else if (key == "background") {
      theme.background = read.color(item);
    } else if (key == "text") {
      theme.text = read.color(item);
    } else if (key == "cell_line") {
      theme.cell_line = read.color(item);
    } else if (key == "cell_current") {
      theme.cell_current = read.color(item);
    } else if (key == "cell_done") {
      theme.cell_done = read.color(item);
    } else if (key == "object_fill") {
      theme.object_fill = read.color(item);
    } else if (key == "object_line") {
      theme.object_line = read.color(item);
    } else if (key == "ray") {
      theme.ray = read.color(item);
    } else if (key == "hit") {
      theme.hit = read.color(item);
    } else if (key == "miss") {
      theme.miss = read.color(item);
    } else if (key == "stack_marker") {
      theme.stack_marker = read.color(item);
    } else if (key == "split_point") {
      theme.split_point = read.color(item);
    } else if (key == "mistake") {
      theme.mistake = read.color(item);
    } else if (key == "right") {
      theme.right = read.color(item);
    } else if (key.empty() || !(key[0] == '_' || key.rfind("x-", 0) == 0)) {
      read.fail("unknown theme key");  // "_..." and "x-..." are comments, as in every file
    }
  }
  return theme;
}

Theme load_theme(const std::string& path) {
  const json document = io::read_json_file(path);
  return theme_from_json(document, path);
}

std::string step_file_stem(int number, int count) {
  std::string digits = std::to_string(number);
  const std::size_t width = std::max<std::size_t>(2, std::to_string(count).size());
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return "step-" + digits;
}

Format format_for_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
    ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  }
  if (ext == "svg") return Format::svg;
  if (ext == "png") return Format::png;
  if (ext == "pdf") return Format::pdf;
  throw InputError(path, "",
                   ext.empty() ? "no file extension: use .svg, .png or .pdf"
                               : "unknown output format \"." + ext + "\": use .svg, .png or .pdf");
}

}  // namespace scenetree::render
