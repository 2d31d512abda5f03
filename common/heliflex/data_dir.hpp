// Where heliflex's data are (aircraft/, airfoils/, profiles/, scenarios/, sticks/, idl/): the
// environment's HELIFLEX_DATA_DIR, else `share/heliflex` beside the tree this library (or, in a
// static build, the program) lives in: `<prefix>/lib/../share/heliflex` once installed,
// `build/lib/../share/heliflex` in a build tree (links into deploy/ made by CMake). Nothing of
// the source tree's path is compiled in.
#pragma once

#include <filesystem>
#include <string>

namespace heliflex {

std::filesystem::path data_root();
// The tree heliflex's libraries are in: `<prefix>` of `<prefix>/lib/libheliflex_core.so` (the
// program's `<prefix>/bin/..` in a static build), `build/` in a build tree.
std::filesystem::path install_prefix();
// data_root() / sub, e.g. data_path("aircraft").
std::filesystem::path data_path(const std::string& sub);

}  // namespace heliflex
