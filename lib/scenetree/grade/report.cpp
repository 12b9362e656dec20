#include <scenetree/grade/report.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <stdlib.h>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/cairo_backend.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/volumes.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade {
namespace {

using io::json;

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw EnvironmentError("cannot write " + path.string());
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string csv_field(std::string text) {
  if (!text.empty() && (text[0] == '=' || text[0] == '+' || text[0] == '-' || text[0] == '@'))
    text = "'" + text;
  bool quote = false;
  for (const char c : text) quote |= c == ',' || c == '"' || c == '\n' || c == '\r';
  if (!quote) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

const std::string& pick(const Caption& c, const std::string& lang) {
  return lang == "cs" ? c.cs : c.en;
}

std::string output_of(const GradeResult& r, const std::string& lang) {
  return feedback_text(r, lang);
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else if (c == '\n')
      out += "<br>\n";
    else
      out += c;
  }
  return out;
}

// One line of a CSV field: the feedback's lines joined by " | ".
std::string one_line(const GradeResult& r, const std::string& lang) {
  std::string feedback;
  for (const Caption& c : r.feedback) feedback += (feedback.empty() ? "" : " | ") + pick(c, lang);
  for (char& c : feedback)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return feedback;
}

// A test's output, the first mistake's explanation added to its own test.
std::string test_output(const GradeResult& r, std::size_t i, const std::string& lang) {
  std::string out = pick(r.tests[i].output, lang);
  if (r.first_mistake && mistake_test(r) == i)
    if (const std::optional<Caption> line = mistake_line(r)) {
      const std::string& why = pick(*line, lang);
      if (out.find(why) == std::string::npos) out += (out.empty() ? "" : "\n") + why;
    }
  return out;
}

}  // namespace

void assign_file_names(std::vector<GradeResult>& results) {
  std::set<std::string> taken;
  for (GradeResult& r : results) {
    const std::string base = safe_file_name(r.student);
    std::string name = base;
    for (int k = 2; taken.count(name) > 0; ++k) name = base + "-" + std::to_string(k);
    taken.insert(name);
    r.file_name = name;
  }
}

void render_figure(const Figure& f, const render::Theme& theme, const std::string& path) {
  const render::PangoTextMeasurer measurer(theme.font);
  // A fixed date: the same submission gives the same files, byte for byte.
  render::write_page(draw_figure(f, theme, measurer), 0, render::format_for_path(path), path,
                     "2000-01-01T00:00:00Z");
}

std::vector<std::string> write_student_files(const GradeResult& r, const std::string& dir,
                                             const render::Theme& theme) {
  const std::string name = r.file_name.empty() ? safe_file_name(r.student) : r.file_name;
  const std::filesystem::path folder = std::filesystem::path(dir) / name;
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error)
    throw EnvironmentError("cannot create directory " + folder.string() + ": " + error.message());
  io::write_json_file(grade_to_json(r, theme.language), (folder / "grade.json").string());
  write_text(folder / "feedback.txt", feedback_text(r, theme.language));
  std::vector<std::string> pngs;
  for (const Figure& f : r.figures) {
    const std::string file = safe_file_name(f.name);
    for (const char* ext : {".png", ".pdf"}) {
      const std::string path = (folder / (file + ext)).string();
      render_figure(figure_for_student(f, r), theme, path);
      if (std::string(ext) == ".png") pngs.push_back(path);
    }
  }
  return pngs;
}

render::Theme report_theme(const render::Theme& theme, int max_width) {
  render::Theme small = theme;
  const double scale = std::min(1.0, max_width / (render::kPngScale * theme.width));
  small.width *= scale;
  small.height *= scale;
  small.font_size *= scale;
  return small;
}

std::vector<FigurePng> figure_pngs(const GradeResult& r, const render::Theme& theme,
                                   int max_width) {
  std::vector<FigurePng> out;
  if (r.figures.empty()) return out;
  const render::Theme small = report_theme(theme, max_width);
  std::string pattern =
      (std::filesystem::temp_directory_path() / "scenetree-figures-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw EnvironmentError("cannot create a temporary folder in " +
                           std::filesystem::temp_directory_path().string());
  const std::filesystem::path folder = pattern;
  try {
    for (const Figure& f : r.figures) {
      const std::filesystem::path path = folder / (safe_file_name(f.name) + ".png");
      render_figure(figure_for_student(f, r), small, path.string());
      out.push_back({f.name, read_bytes(path.string())});
    }
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
    throw;
  }
  std::error_code ignored;
  std::filesystem::remove_all(folder, ignored);
  return out;
}

std::optional<std::size_t> mistake_test(const GradeResult& r) {
  if (!r.first_mistake && r.read) return std::nullopt;
  const auto lost = [](const TestResult& t) { return t.score < t.max_score || t.score < 0; };
  if (r.first_mistake) {
    const std::string prefix = r.first_mistake->part + ":";
    for (std::size_t i = 0; i < r.tests.size(); ++i)
      if (lost(r.tests[i]) && r.tests[i].name.rfind(prefix, 0) == 0) return i;
  }
  for (std::size_t i = 0; i < r.tests.size(); ++i)
    if (lost(r.tests[i])) return i;
  return std::nullopt;
}

std::optional<Caption> mistake_line(const GradeResult& r) {
  if (!r.first_mistake) {
    if (!r.read && !r.feedback.empty()) return r.feedback.back();
    return std::nullopt;
  }
  const Mistake& m = *r.first_mistake;
  if (!m.why.en.empty())
    for (const Caption& c : r.feedback)
      if (c.en.find(m.why.en) != std::string::npos) return c;
  return m.why;
}

std::string test_status(const TestResult& t) {
  return t.score >= t.max_score && t.score >= 0 ? "passed" : "failed";
}

bool is_gradescope_visibility(const std::string& v) {
  return v == "visible" || v == "after_due_date" || v == "after_published" || v == "hidden";
}

json gradescope_json(const GradeResult& r, const std::string& lang, const std::string& visibility,
                     const std::vector<FigurePng>& images) {
  json j = json::object();
  j["score"] = io::number_to_json(r.score);
  j["max_score"] = io::number_to_json(r.max_score);
  j["output"] = output_of(r, lang);
  j["output_format"] = "text";
  j["visibility"] = visibility;
  j["stdout_visibility"] = "hidden";
  const std::optional<std::size_t> mistake = mistake_test(r);
  json tests = json::array();
  for (std::size_t i = 0; i < r.tests.size(); ++i) {
    const TestResult& t = r.tests[i];
    json test = {{"name", t.name},
                 {"score", io::number_to_json(t.score)},
                 {"max_score", io::number_to_json(t.max_score)},
                 {"status", test_status(t)},
                 {"output", test_output(r, i, lang)},
                 {"output_format", "text"},
                 {"visibility", visibility}};
    if (mistake == i && !images.empty()) {
      // Gradescope shows a test's HTML output as it is: the figure inline.
      std::string html = "<p>" + html_escape(test["output"].get<std::string>()) + "</p>\n";
      for (const FigurePng& image : images)
        html += "<p><img alt=\"" + html_escape(image.label) + "\" src=\"data:image/png;base64," +
                base64(image.png) + "\" style=\"max-width: 100%\"></p>\n";
      test["output"] = html;
      test["output_format"] = "html";
    }
    tests.push_back(std::move(test));
  }
  j["tests"] = std::move(tests);
  return j;
}

json prairielearn_json(const GradeResult& r, const std::string& lang,
                       const std::vector<FigurePng>& images) {
  const bool cs = lang == "cs";
  json j = json::object();
  j["gradable"] = r.read;
  // The fraction at full precision: PrairieLearn multiplies it back by the
  // points, which gives the score again (a rounded fraction would not).
  j["score"] = io::number_to_json(r.max_score > 0 ? r.score / r.max_score : 0);
  std::string message = r.exercise + ": " + captions::full_number(r.score, cs) + " / " +
                        captions::full_number(r.max_score, cs) + (cs ? " b." : " points.");
  if (const std::optional<Caption> line = mistake_line(r))
    message += "\n" + pick(*line, lang);
  else if (!r.feedback.empty())
    message += "\n" + pick(r.feedback.front(), lang);
  j["message"] = message;
  j["output"] = output_of(r, lang);
  json tests = json::array();
  for (std::size_t i = 0; i < r.tests.size(); ++i) {
    const TestResult& t = r.tests[i];
    const std::string out = test_output(r, i, lang);
    tests.push_back({{"name", t.name},
                     {"points", io::number_to_json(t.score)},
                     {"max_points", io::number_to_json(t.max_score)},
                     {"message", out},
                     {"output", out}});
  }
  j["tests"] = std::move(tests);
  json list = json::array();
  for (const FigurePng& image : images)
    list.push_back({{"label", image.label}, {"url", "data:image/png;base64," + base64(image.png)}});
  j["images"] = std::move(list);
  return j;
}

std::string csv_report(const std::vector<GradeResult>& results, const std::string& lang) {
  std::string out = "student,file,submission,score,max_score,percent,read,first_mistake,feedback\n";
  for (const GradeResult& r : results) {
    const double percent = r.max_score > 0 ? 100 * r.score / r.max_score : 0;
    std::string mistake;
    if (r.first_mistake)
      mistake = r.first_mistake->part + " " + std::to_string(r.first_mistake->step) + " " +
                r.first_mistake->where;
    const std::string feedback = one_line(r, lang);
    out += csv_field(r.student) + "," + csv_field(r.file_name) + "," +
           csv_field(r.submission_file) + "," + io::format_number(r.score) + "," +
           io::format_number(r.max_score) + "," + io::format_number(std::round(percent * 10) / 10) +
           "," + (r.read ? "yes" : "no") + "," + csv_field(mistake) + "," + csv_field(feedback) +
           "\n";
  }
  return out;
}

std::string moodle_csv(const std::vector<GradeResult>& results, const std::string& lang,
                       const std::string& id_column) {
  const std::string exercise = results.empty() ? std::string("grade") : results.front().exercise;
  std::string out = csv_field(id_column) + "," + csv_field(exercise) + "," +
                    csv_field(exercise + (lang == "cs" ? " zpětná vazba" : " feedback")) + "\n";
  for (const GradeResult& r : results)
    out += csv_field(r.student) + "," + io::format_number(r.score) + "," +
           csv_field(one_line(r, lang)) + "\n";
  return out;
}

std::string base64(const std::string& bytes) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += table[v >> 6 & 63];
    out += table[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v =
        static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += table[v >> 6 & 63];
    out += '=';
  }
  return out;
}

}  // namespace scenetree::grade
