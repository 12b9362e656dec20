// The WebAssembly entry point of the playground: one session, one call that
// takes a JSON request and answers JSON (session.hpp). The page calls it
// through emscripten's ccall; the answer lives until the next call.
#include <string>

#include "session.hpp"

namespace {

scenetree::playground::Session& session() {
  static scenetree::playground::Session instance;
  return instance;
}

}  // namespace

extern "C" const char* scenetree_request(const char* request) {
  static std::string answer;
  answer = session().handle(std::string(request ? request : ""));
  return answer.c_str();
}
