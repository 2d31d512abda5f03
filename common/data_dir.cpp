#include "heliflex/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>

namespace heliflex {

std::filesystem::path install_prefix() {
  Dl_info info{};
  // The object this function is in: libheliflex_core.so, or the program in a static build.
  if (dladdr(reinterpret_cast<void*>(&install_prefix), &info) != 0 && info.dli_fname) {
    std::error_code ec;
    const auto self = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec) return self.parent_path().parent_path();
  }
  return "/usr/local";
}

std::filesystem::path data_root() {
  if (const char* d = std::getenv("HELIFLEX_DATA_DIR"); d && *d) return d;
  return install_prefix() / "share" / "heliflex";
}

std::filesystem::path data_path(const std::string& sub) {
  return data_root() / sub;
}

}  // namespace heliflex
