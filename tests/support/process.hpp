// Test support: heliflex's own tests use the installed run fixture's process handling
// (heliflex/testing/process.hpp) under their old names.
#pragma once

#include "heliflex/testing/process.hpp"

namespace heliflex::test {
using heliflex::testing::Process;
using heliflex::testing::remove_stale_shm;
}  // namespace heliflex::test
