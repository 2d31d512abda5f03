#include "heliflex/build_id.hpp"

#include <cstdlib>
#include <string>

#include "heliflex_build_id.hpp"

namespace heliflex {

// HELIFLEX_TEST_BUILD_ID: a test hook, the process claims that build (the supervisor's refusal
// of mixed builds is tested with it).
const char* build_id() {
  static const std::string id = [] {
    const char* t = std::getenv("HELIFLEX_TEST_BUILD_ID");
    return std::string(t && *t ? t : HELIFLEX_BUILD_ID);
  }();
  return id.c_str();
}
const char* version_line() {
  static const std::string line = std::string("heliflex ") + build_id();
  return line.c_str();
}

}  // namespace heliflex
