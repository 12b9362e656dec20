#include <scenetree/grade/report.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/scenegraph.hpp>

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
      if (f.volumes)
        render::render_volume_check(*f.volumes, theme, path);
      else if (f.graph && f.evaluation)
        render::render_scenegraph(*f.graph, *f.evaluation, render::GraphView::overview, theme,
                                  path);
      else if (f.trace)
        render::render_step(*f.trace, f.step, theme, path);
      else if (f.tree && f.point)
        render::render_point_query(f.scene, *f.tree, *f.point,
                                   locate_point(*f.tree, f.scene, *f.point), theme, path);
      else if (f.tree)
        render::render_tree(f.scene, *f.tree, theme, path);
      if (std::string(ext) == ".png") pngs.push_back(path);
    }
  }
  return pngs;
}

json gradescope_json(const GradeResult& r, const std::string& lang) {
  json j = json::object();
  j["score"] = io::number_to_json(r.score);
  j["max_score"] = io::number_to_json(r.max_score);
  j["output"] = output_of(r, lang);
  j["visibility"] = "visible";
  json tests = json::array();
  for (const TestResult& t : r.tests)
    tests.push_back({{"name", t.name},
                     {"score", io::number_to_json(t.score)},
                     {"max_score", io::number_to_json(t.max_score)},
                     {"output", pick(t.output, lang)},
                     {"visibility", "visible"}});
  j["tests"] = std::move(tests);
  return j;
}

json prairielearn_json(const GradeResult& r, const std::string& lang,
                       const std::vector<std::string>& png_files) {
  json j = json::object();
  j["gradable"] = r.read;
  // The fraction at full precision: PrairieLearn multiplies it back by the
  // points, which gives the score again (a rounded fraction would not).
  j["score"] = io::number_to_json(r.max_score > 0 ? r.score / r.max_score : 0);
  j["message"] = r.feedback.empty() ? std::string() : pick(r.feedback.front(), lang);
  j["output"] = output_of(r, lang);
  json tests = json::array();
  for (const TestResult& t : r.tests)
    tests.push_back({{"name", t.name},
                     {"points", io::number_to_json(t.score)},
                     {"max_points", io::number_to_json(t.max_score)},
                     {"message", pick(t.output, lang)},
                     {"output", pick(t.output, lang)}});
  j["tests"] = std::move(tests);
  json images = json::array();
  for (const std::string& png : png_files)
    images.push_back({{"label", std::filesystem::path(png).stem().string()},
                      {"url", "data:image/png;base64," + base64(read_bytes(png))}});
  j["images"] = std::move(images);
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
    std::string feedback;
    for (const Caption& c : r.feedback) feedback += (feedback.empty() ? "" : " | ") + pick(c, lang);
    out += csv_field(r.student) + "," + csv_field(r.file_name) + "," +
           csv_field(r.submission_file) + "," + io::format_number(r.score) + "," +
           io::format_number(r.max_score) + "," + io::format_number(std::round(percent * 10) / 10) +
           "," + (r.read ? "yes" : "no") + "," + csv_field(mistake) + "," + csv_field(feedback) +
           "\n";
  }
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
