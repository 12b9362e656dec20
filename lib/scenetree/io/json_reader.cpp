#include <scenetree/io/json_reader.hpp>

#include <charconv>
#include <cmath>
#include <limits>

#include <scenetree/core/error.hpp>
#include <scenetree/core/portability.hpp>

namespace scenetree::io {

std::string escape_pointer_token(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  // Not RFC 6901, but a pointer is only ever printed in an error line.
  return escape_controls(out);
}

std::string pointer_append(std::string_view pointer, std::string_view key) {
  std::string out(pointer);
  out += '/';
  out += escape_pointer_token(key);
  return out;
}

std::string pointer_append(std::string_view pointer, std::size_t index) {
  std::string out(pointer);
  out += '/';
  out += std::to_string(index);
  return out;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return shortest_number(value);
}

std::string quote(std::string_view text) {
  constexpr std::size_t kLimit = 40;
  std::string out = "\"";
  if (text.size() <= kLimit) {
    out += escape_controls(text);
  } else {
    // Never cut inside a UTF-8 sequence: back up to its lead byte.
    std::size_t cut = kLimit;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    out += escape_controls(text.substr(0, cut));
    out += "...";
  }
  return out + "\"";
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return "string " + quote(value.get_ref<const std::string&>());
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "number " + value.dump();
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return "a value of another kind";
  }
}

bool is_extension_member(std::string_view key) {
  return key.starts_with('_') || key.starts_with("x-");
}

// ---------------------------------------------------------------------------

void Reader::fail(const std::string& message) const {
  throw InputError(*file_, pointer_, message);
}

bool Reader::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + describe(*value_));
  return value_->get<bool>();
}

const std::string& Reader::string() const {
  if (!value_->is_string()) fail("expected a string, got " + describe(*value_));
  return value_->get_ref<const std::string&>();
}

double Reader::number() const {
  if (!value_->is_number()) fail("expected a number, got " + describe(*value_));
  const double v = value_->get<double>();
  // The parser rejects 1e999, but a document built in code may hold inf/NaN.
  if (!std::isfinite(v)) fail("must be a finite number, got " + format_number(v));
  return v;
}

double Reader::number_at_least(double min) const {
  const double v = number();
  if (!(v >= min))
    fail("must be a finite number >= " + format_number(min) + ", got " + format_number(v));
  return v;
}

double Reader::coordinate() const {
  const double v = number();
  if (std::fabs(v) > kMaxCoordinate) {
    fail("must be a number between -1e15 and 1e15, got " + format_number(v));
  }
  return v;
}

int Reader::integer(int min, int max) const {
  if (!value_->is_number()) fail("expected an integer, got " + describe(*value_));
  if (value_->is_number_unsigned()) {
    const auto v = value_->get<json::number_unsigned_t>();
    if (max < 0 || (min > 0 && v < static_cast<json::number_unsigned_t>(min)) ||
        v > static_cast<json::number_unsigned_t>(max)) {
      fail("must be an integer from " + std::to_string(min) + " to " + std::to_string(max) +
           ", got " + value_->dump());
    }
    return static_cast<int>(v);
  }
  if (value_->is_number_integer()) {
    const auto v = value_->get<json::number_integer_t>();
    if (v < min || v > max) {
      fail("must be an integer from " + std::to_string(min) + " to " + std::to_string(max) +
           ", got " + value_->dump());
    }
    return static_cast<int>(v);
  }
  const double v = value_->get<double>();
  if (!std::isfinite(v) || v != std::trunc(v))
    fail("expected an integer, got " + describe(*value_));
  if (v < min || v > max) {
    fail("must be an integer from " + std::to_string(min) + " to " + std::to_string(max) +
         ", got " + format_number(v));
  }
  return static_cast<int>(v);
}

std::size_t Reader::array(std::size_t min, std::size_t max) const {
  if (!value_->is_array()) fail("expected an array, got " + describe(*value_));
  const std::size_t n = value_->size();
  if (n > kMaxArrayLength) {
    fail("array too long: " + std::to_string(n) + " elements, at most " +
         std::to_string(kMaxArrayLength) + " are allowed");
  }
  if (n < min || n > max) {
    std::string want = min == max ? std::to_string(min)
                       : max >= kMaxArrayLength
                           ? "at least " + std::to_string(min)
                           : std::to_string(min) + " to " + std::to_string(max);
    const std::size_t last = min == max || max >= kMaxArrayLength ? min : max;
    fail("expected an array of " + want + (last == 1 ? " element" : " elements") + ", got " +
         std::to_string(n));
  }
  return n;
}

Reader Reader::element(std::size_t index) const {
  return Reader((*value_)[index], *file_, pointer_append(pointer_, index));
}

Vec2 Reader::point() const {
  if (!value_->is_array() || value_->size() != 2) {
    fail("expected a point [x, y], got " +
         (value_->is_array() ? "an array of " + std::to_string(value_->size()) +
                                   (value_->size() == 1 ? " element" : " elements")
                             : describe(*value_)));
  }
  return {element(0).coordinate(), element(1).coordinate()};
}

Rect Reader::rect() const {
  if (!value_->is_array() || value_->size() != 4) {
    fail("expected a rectangle [xmin, ymin, xmax, ymax], got " +
         (value_->is_array() ? "an array of " + std::to_string(value_->size()) +
                                   (value_->size() == 1 ? " element" : " elements")
                             : describe(*value_)));
  }
  Rect r{{element(0).coordinate(), element(1).coordinate()},
         {element(2).coordinate(), element(3).coordinate()}};
  if (r.min.x > r.max.x) {
    fail("xmin (" + format_number(r.min.x) + ") must not exceed xmax (" + format_number(r.max.x) +
         ")");
  }
  if (r.min.y > r.max.y) {
    fail("ymin (" + format_number(r.min.y) + ") must not exceed ymax (" + format_number(r.max.y) +
         ")");
  }
  return r;
}

// ---------------------------------------------------------------------------

ObjectReader::ObjectReader(const Reader& object, std::initializer_list<std::string_view> allowed)
    : object_(object) {
  const json& v = object.value();
  if (!v.is_object()) object.fail("expected an object, got " + describe(v));
  if (v.size() > kMaxArrayLength) object.fail("object has too many members");
  for (const auto& [key, member] : v.items()) {
    if (is_extension_member(key)) continue;
    bool known = false;
    for (std::string_view a : allowed) known |= a == key;
    if (known) continue;
    std::string names;
    for (std::string_view a : allowed) {
      if (!names.empty()) names += ", ";
      names += a;
    }
    throw InputError(object.file(), pointer_append(object.pointer(), key),
                     "unknown member " + quote(key) + " (allowed here: " + names + ")");
  }
}

bool ObjectReader::has(std::string_view key) const {
  return object_.value().contains(std::string(key));
}

Reader ObjectReader::required(std::string_view key) const {
  const json& v = object_.value();
  auto it = v.find(std::string(key));
  if (it == v.end()) object_.fail("missing member " + quote(key));
  return Reader(*it, object_.file(), pointer_append(object_.pointer(), key));
}

std::optional<Reader> ObjectReader::optional(std::string_view key) const {
  const json& v = object_.value();
  auto it = v.find(std::string(key));
  if (it == v.end()) return std::nullopt;
  return Reader(*it, object_.file(), pointer_append(object_.pointer(), key));
}

}  // namespace scenetree::io
