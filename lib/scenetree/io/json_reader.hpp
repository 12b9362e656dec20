// Checked reading of parsed JSON: a value together with its file and its JSON
// Pointer, so that every type or range check can throw an InputError that
// names exactly the offending value. The readers in json_io.cpp are built on it.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include <scenetree/core/geometry.hpp>

namespace scenetree::io {

// Members keep the order they are written in, so files start with "format".
using json = nlohmann::ordered_json;

/// Arrays (and objects) longer than this are rejected as not sane.
inline constexpr std::size_t kMaxArrayLength = 1'000'000;
/// Coordinates beyond this magnitude are rejected: products of two of them
/// stay far from overflow, so the geometry never produces inf or NaN.
inline constexpr double kMaxCoordinate = 1e15;

/// One RFC 6901 reference token: "~" becomes "~0", "/" becomes "~1"; and,
/// for the error line it is printed in, control characters as "\n", "\u0007".
std::string escape_pointer_token(std::string_view token);
/// pointer + "/" + escaped key.
std::string pointer_append(std::string_view pointer, std::string_view key);
/// pointer + "/" + index.
std::string pointer_append(std::string_view pointer, std::size_t index);

/// The shortest text that reads back as the same double: 12, 6.5, 1e+20.
std::string format_number(double value);
/// A JSON value for an error message: `string "abc"`, `number 3`, `an array`.
std::string describe(const json& value);
/// A string quoted for a message, cut (at a UTF-8 boundary) when long,
/// control characters escaped as in JSON (the message stays one line).
std::string quote(std::string_view text);

/// Members whose names start with "_" or "x-" are comments or extensions:
/// readers skip them instead of rejecting them as unknown.
bool is_extension_member(std::string_view key);

/// A JSON value and where it sits. Every accessor checks the type (and
/// range) and throws InputError(file, pointer, message) when it is wrong.
/// The file string must outlive the reader.
class Reader {
 public:
  Reader(const json& value, const std::string& file, std::string pointer)
      : value_(&value), file_(&file), pointer_(std::move(pointer)) {}

  const json& value() const { return *value_; }
  const std::string& file() const { return *file_; }
  const std::string& pointer() const { return pointer_; }

  /// Throws InputError for this value.
  [[noreturn]] void fail(const std::string& message) const;

  bool is_null() const { return value_->is_null(); }
  bool boolean() const;
  const std::string& string() const;
  /// A finite number.
  double number() const;
  /// A finite number >= min (the message says so).
  double number_at_least(double min) const;
  /// A finite number of magnitude at most kMaxCoordinate.
  double coordinate() const;
  /// An integer in [min, max] (a float with an integral value counts).
  int integer(int min, int max) const;
  /// Checks that this is an array of [min, max] elements; returns its size.
  std::size_t array(std::size_t min = 0, std::size_t max = kMaxArrayLength) const;
  /// Element `index` of an array (call array() first).
  Reader element(std::size_t index) const;
  /// A point or vector [x, y] of coordinates.
  Vec2 point() const;
  /// A rectangle [xmin, ymin, xmax, ymax] with xmin <= xmax and ymin <= ymax.
  Rect rect() const;

 private:
  const json* value_;
  const std::string* file_;
  std::string pointer_;
};

/// An object whose members are checked against the allowed names first (so
/// a typo is reported as the unknown member it is, not as a missing one).
class ObjectReader {
 public:
  ObjectReader(const Reader& object, std::initializer_list<std::string_view> allowed);

  const Reader& self() const { return object_; }
  bool has(std::string_view key) const;
  /// The member, or InputError `missing member "key"` at the object.
  Reader required(std::string_view key) const;
  std::optional<Reader> optional(std::string_view key) const;

 private:
  Reader object_;
};

}  // namespace scenetree::io
