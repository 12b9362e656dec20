// Small stand-ins for the parts of C++20 that not every standard library in
// use has: libc++ 14 (emscripten 3.1.6, the playground's WebAssembly build)
// lacks std::bit_cast and the floating-point std::to_chars and
// std::from_chars. Where the library has them, these are the library's own.
#pragma once

#include <charconv>
#include <cstring>
#include <string>
#include <type_traits>

#include <version>
#ifdef __cpp_lib_bit_cast
#include <bit>
#endif

namespace scenetree {

/// std::bit_cast: the bits of `from` read as a To of the same size.
template <class To, class From>
To bit_cast(const From& from) {
  static_assert(sizeof(To) == sizeof(From) && std::is_trivially_copyable_v<To> &&
                std::is_trivially_copyable_v<From>);
#ifdef __cpp_lib_bit_cast
  return std::bit_cast<To>(from);
#else
  To to;
  std::memcpy(&to, &from, sizeof to);
  return to;
#endif
}

/// The shortest text that reads back as `value`, as std::to_chars(first,
/// last, value) writes it (fixed or scientific, whichever is shorter, fixed
/// on a tie). `value` must be finite.
std::string shortest_number(double value);

/// std::from_chars(first, last, value) for a double in its general format:
/// an optional '-', digits with an optional point and exponent, or inf /
/// nan; no leading '+' or space. `value` is left alone on an error.
std::from_chars_result from_chars(const char* first, const char* last, double& value);

namespace detail {
// The stand-ins themselves, built everywhere, so that the native tests
// check them against the standard library's functions.
std::string shortest_number_portable(double value);
std::from_chars_result from_chars_portable(const char* first, const char* last, double& value);
}  // namespace detail

}  // namespace scenetree
