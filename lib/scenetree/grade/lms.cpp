#include <scenetree/grade/lms.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/json_io.hpp>

namespace scenetree::grade {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxFiles = 200;
constexpr std::uintmax_t kMaxBytes = 1 << 20;

// Valid UTF-8 without NUL: a file a student wrote, not a picture or a PDF.
bool is_text(const std::string& bytes) {
  for (std::size_t i = 0; i < bytes.size();) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c == 0) return false;
    std::size_t len = c < 0x80         ? 1
                      : (c >> 5) == 6  ? 2
                      : (c >> 4) == 14 ? 3
                      : (c >> 3) == 30 ? 4
                                       : 0;
    if (len == 0 || i + len > bytes.size()) return false;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(bytes[i + k]) & 0xC0) != 0x80) return false;
    i += len;
  }
  return true;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool hidden(const fs::path& relative) {
  for (const fs::path& part : relative) {
    const std::string name = part.string();
    if (name.empty()) continue;
    if (name[0] == '.' || name == "__MACOSX") return true;
  }
  return false;
}

std::string quoted(const std::string& s, bool cs) {
  return cs ? "„" + s + "“" : "\"" + s + "\"";
}

std::string listing(const std::vector<std::string>& names, std::size_t max = 5) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > max) out += ", ...";
  return out;
}

}  // namespace

std::vector<Candidate> find_submissions(const std::string& dir, const std::string& exercise_id) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw EnvironmentError("not a folder: " + dir);
  std::vector<Candidate> out;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, error);
  if (error) throw EnvironmentError("cannot read the folder " + dir + ": " + error.message());
  std::size_t seen = 0;
  for (const fs::recursive_directory_iterator end; it != end && seen < kMaxFiles;
       it.increment(error)) {
    if (error) break;
    const fs::path relative = fs::relative(it->path(), dir, error);
    if (hidden(relative)) {
      if (it->is_directory(error)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(error) || it->is_symlink(error)) continue;
    ++seen;
    const std::uintmax_t size = it->file_size(error);
    if (error || size > kMaxBytes) continue;
    const std::string bytes = read_all(it->path());
    if (!is_text(bytes)) continue;
    Candidate c;
    c.path = it->path().string();
    c.relative = relative.generic_string();
    c.mtime = static_cast<long long>(it->last_write_time(error).time_since_epoch().count());
    try {
      const Submission sub = parse_submission(bytes, c.path);
      c.parses = true;
      c.same_exercise = sub.exercise.empty() || sub.exercise == exercise_id;
    } catch (const InputError&) {
      c.parses = false;
    }
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
    const int ra = a.parses ? (a.same_exercise ? 0 : 1) : 2;
    const int rb = b.parses ? (b.same_exercise ? 0 : 1) : 2;
    if (ra != rb) return ra < rb;
    if (a.mtime != b.mtime) return a.mtime > b.mtime;
    return a.relative < b.relative;
  });
  return out;
}

GradeResult grade_directory(const GradingExercise& ex, const std::string& dir) {
  const std::vector<Candidate> found = find_submissions(dir, ex.exercise.id);
  if (found.empty()) {
    std::vector<std::string> names;
    std::error_code error;
    for (fs::recursive_directory_iterator it(dir, error), end; !error && it != end;
         it.increment(error))
      if (it->is_regular_file(error))
        names.push_back(fs::relative(it->path(), dir).generic_string());
    std::sort(names.begin(), names.end());
    GradeResult r;
    r.exercise = ex.exercise.id;
    r.student = fs::path(dir).filename().string();
    if (r.student.empty()) r.student = "student";
    // No file graded: nothing to name.
    r.read = false;
    r.max_score = std::round(ex.max_score() * 100) / 100;
    const Caption why =
        names.empty()
            ? Caption{"No submission was found: the submission holds no file.",
                      "Odevzdání nebylo nalezeno: odevzdání neobsahuje žádný soubor."}
            : Caption{
                  "No submission was found: no file of the submission holds text in the "
                  "notation or JSON (files: " +
                      listing(names) + ").",
                  "Odevzdání nebylo nalezeno: žádný soubor odevzdání neobsahuje text v zápisu "
                  "ani JSON (soubory: " +
                      listing(names) + ")."};
    r.feedback.push_back(FeedbackLine::open(why));  // reveals no answer: at every level
    r.tests.push_back({"submission", 0, r.max_score, why});
    return r;
  }
  const Candidate& chosen = found.front();
  GradeResult r = grade_file(ex, chosen.path);
  r.submission_file = chosen.relative;
  // The student reads the file's name as they uploaded it, not the folder
  // the LMS put it in.
  const std::string prefix = (fs::path(dir) / "").string();
  const auto shorten = [&](std::string& text) {
    for (std::size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at))
      text.erase(at, prefix.size());
  };
  for (FeedbackLine& line : r.feedback) {
    shorten(line.en);
    shorten(line.cs);
    if (line.hint) {
      shorten(line.hint->en);
      shorten(line.hint->cs);
    }
  }
  for (TestResult& t : r.tests) {
    shorten(t.output.en);
    shorten(t.output.cs);
  }
  // The others of its kind: files that read as submissions, or (when none
  // does) text files. A text beside a submission is no candidate.
  std::vector<std::string> others;
  for (std::size_t i = 1; i < found.size(); ++i)
    if (found[i].parses == chosen.parses) others.push_back(found[i].relative);
  if (!others.empty()) {
    const std::string n = std::to_string(others.size() + 1);
    const std::string what_en =
        chosen.parses ? "the newest of the " + n + " files that hold a submission"
                      : "the newest of the " + n + " text files (none reads as a submission)";
    // "ze souborů": no number after the preposition (ze 2, z 5).
    const std::string what_cs =
        chosen.parses ? "nejnovější ze souborů s odevzdáním (celkem " + n + "; další: "
                      : "nejnovější z textových souborů, žádný nelze přečíst jako odevzdání "
                        "(celkem " +
                            n + "; další: ";
    const Caption graded{"Graded " + quoted(chosen.relative, false) + ", " + what_en +
                             " (also: " + listing(others) + ").",
                         "Hodnocen soubor " + quoted(chosen.relative, true) + ", " + what_cs +
                             listing(others) + ")."};
    r.feedback.insert(r.feedback.begin(), FeedbackLine::open(graded));  // reveals no answer
  }
  return r;
}

}  // namespace scenetree::grade
