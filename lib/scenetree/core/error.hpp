// The library's typed errors. The library never prints or exits: the
// scenetree command turns these into one line on stderr and an exit code.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace scenetree {

/// `text` with its control characters written as JSON writes them ("\n",
/// "\r", "\t", "\u0007"): a name from a file, quoted in an error line,
/// must not break the line in two. The error line's one rule.
inline std::string escape_controls(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\u00";
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    } else {
      out += c;
    }
  }
  return out;
}

/// Something in an input is wrong. `where` is the JSON Pointer of the
/// offending value ("/objects/2/radius") or "line L, column C" for broken
/// syntax; `file` may be empty when the input did not come from a file.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, const std::string& what)
      : std::runtime_error(what), file_(std::move(file)), where_(std::move(where)) {}

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  void set_file(std::string file) { file_ = std::move(file); }
  /// "FILE: WHERE: what", the contract's error line without the prefix.
  std::string message() const {
    std::string out;
    if (!file_.empty()) out += file_ + ": ";
    if (!where_.empty()) out += where_ + ": ";
    return out + what();
  }

 private:
  std::string file_;
  std::string where_;
};

/// A file that cannot be read or written, and other failures of the
/// environment (exit code 1).
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace scenetree
