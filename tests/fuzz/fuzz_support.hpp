// What every fuzz harness shares: an input that a reader refuses must be
// refused with an InputError whose message is one non-empty line; anything
// else thrown, and any check that fails after a successful read, aborts
// (libFuzzer keeps the input, the regression driver fails the test).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <typeinfo>
#include <utility>

#include <scenetree/core/error.hpp>

namespace scenetree::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void expect(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

/// The contract's error line: one line, naming something, saying something.
inline void check_message(const InputError& error) {
  const std::string line = error.message();
  expect(error.what()[0] != '\0', "an InputError without a message: \"" + line + "\"");
  expect(line.find_first_of("\n\r") == std::string::npos,
         "an error message of more than one line: \"" + line + "\"");
}

/// Runs `read` (an InputError is the expected way to refuse the input), then
/// `check` on what it read, where nothing may be thrown at all.
template <class Read, class Check>
int run(Read&& read, Check&& check) {
  using Value = decltype(read());
  std::optional<Value> value;
  try {
    value.emplace(read());
  } catch (const InputError& error) {
    check_message(error);
    return 0;
  } catch (const std::exception& error) {
    fail(std::string("the reader threw ") + typeid(error).name() +
         " instead of an InputError: " + error.what());
  } catch (...) {
    fail("the reader threw something that is not an exception");
  }
  try {
    check(*value);
  } catch (const std::exception& error) {
    fail(std::string("after a successful read: ") + typeid(error).name() + ": " + error.what());
  }
  return 0;
}

/// An InputError here is accepted (and its message checked); anything else
/// thrown aborts. For steps after the read that may refuse a valid input
/// (a build whose options make no tree).
template <class Body>
bool refused(Body&& body) {
  try {
    body();
  } catch (const InputError& error) {
    check_message(error);
    return true;
  }
  return false;
}

}  // namespace scenetree::fuzz
