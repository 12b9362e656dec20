#include <scenetree/core/portability.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace scenetree {

namespace detail {

std::string shortest_number_portable(double value) {
  // The fewest significant digits that read back, from printf's %e; then
  // the digits written out in fixed or scientific form as to_chars would.
  char buffer[64];
  int precision = 0;
  for (; precision < 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*e", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  const std::string text = buffer;
  const bool negative = text.front() == '-';
  const std::size_t e = text.find('e');
  std::string digits;
  for (std::size_t i = negative ? 1 : 0; i < e; ++i)
    if (text[i] != '.') digits += text[i];
  const int exponent = std::atoi(text.c_str() + e + 1);
  const std::string sign = negative ? "-" : "";

  // Scientific: d[.ddd]e±XX, at least two exponent digits.
  std::string scientific = sign;
  scientific += digits.front();
  if (digits.size() > 1) {
    scientific += '.';
    scientific += digits.substr(1);
  }
  char exponent_text[16];
  std::snprintf(exponent_text, sizeof exponent_text, "e%c%02d", exponent < 0 ? '-' : '+',
                exponent < 0 ? -exponent : exponent);
  scientific += exponent_text;

  // Fixed: the digits around the decimal point. Past the shortest digits an
  // integer is written exactly (its other digits as printf gives them):
  // of the texts of that length that read back, the one nearest the value.
  const int count = static_cast<int>(digits.size());
  std::string fixed = sign;
  if (exponent < 0) {
    fixed += "0.";
    fixed.append(static_cast<std::size_t>(-exponent - 1), '0');
    fixed += digits;
  } else if (exponent + 1 >= count) {
    char whole[400];
    std::snprintf(whole, sizeof whole, "%.0f", std::fabs(value));
    if (std::strlen(whole) == static_cast<std::size_t>(exponent + 1)) {
      fixed += whole;
    } else {
      fixed += digits;
      fixed.append(static_cast<std::size_t>(exponent + 1 - count), '0');
    }
  } else {
    fixed += digits.substr(0, static_cast<std::size_t>(exponent + 1));
    fixed += '.';
    fixed += digits.substr(static_cast<std::size_t>(exponent + 1));
  }
  return fixed.size() <= scientific.size() ? fixed : scientific;
}

std::from_chars_result from_chars_portable(const char* first, const char* last, double& value) {
  // The longest prefix the general format allows, then strtod on a copy
  // (strtod would also take a '+', spaces and hexadecimal).
  const char* p = first;
  if (p != last && *p == '-') ++p;
  const auto word = [&](const char* w) {
    const char* q = p;
    for (; *w && q != last; ++w, ++q)
      if (std::tolower(static_cast<unsigned char>(*q)) != *w)
        return static_cast<const char*>(nullptr);
    return *w ? static_cast<const char*>(nullptr) : q;
  };
  const char* end = nullptr;
  if (const char* q = word("infinity")) {
    end = q;
  } else if (const char* q2 = word("inf")) {
    end = q2;
  } else if (const char* q3 = word("nan")) {
    end = q3;
  } else {
    const char* q = p;
    bool digits = false;
    while (q != last && std::isdigit(static_cast<unsigned char>(*q))) ++q, digits = true;
    if (q != last && *q == '.') {
      ++q;
      while (q != last && std::isdigit(static_cast<unsigned char>(*q))) ++q, digits = true;
    }
    if (!digits) return {first, std::errc::invalid_argument};
    if (q != last && (*q == 'e' || *q == 'E')) {
      const char* e = q + 1;
      if (e != last && (*e == '+' || *e == '-')) ++e;
      if (e != last && std::isdigit(static_cast<unsigned char>(*e))) {
        while (e != last && std::isdigit(static_cast<unsigned char>(*e))) ++e;
        q = e;
      }
    }
    end = q;
  }
  const std::string text(first, end);
  errno = 0;
  const double parsed = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE && std::isinf(parsed)) return {end, std::errc::result_out_of_range};
  value = parsed;
  return {end, std::errc{}};
}

}  // namespace detail

std::string shortest_number(double value) {
#if defined(__cpp_lib_to_chars)
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
#else
  return detail::shortest_number_portable(value);
#endif
}

std::from_chars_result from_chars(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars)
  return std::from_chars(first, last, value);
#else
  return detail::from_chars_portable(first, last, value);
#endif
}

}  // namespace scenetree
