// Which build a program is (deploy/README.md "Provenance"): `git describe --always --dirty` of the
// source tree at build time ("unknown" outside a git checkout).
#pragma once

namespace heliflex {

const char* build_id();
// "heliflex <build id>", for every program's --version.
const char* version_line();

}  // namespace heliflex
