// The supervisor of a distributed run (docs/DESIGN.md §3): discovers the services, publishes
// the run config, coordinates the trim and the derivatives (§4), grants time to the lockstep,
// collects checkpoints and restarts dead services (§7), detects faults, and writes report.json.
// heliflex-supervisor is its command line; a test or an embedding program may call it directly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "heliflex/dds/service_base.hpp"
#include "heliflex/run_checkpoint.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex::dds {

struct SupervisorRun {
  Scenario scenario;                  // checked (check_scenario), with the run's options applied
  std::string out_dir;                // "" : out/<run-id>
  int monitors_required = 0;          // observers the run waits for
  std::string run_id;                 // "" : made from the time, the pid and a random number
  bool allow_mixed_builds = false;    // services of another build are warned about, not refused
  std::int64_t checkpoint_every = 0;  // steps between checkpoints, 0: none
  // A checkpoint to resume from (--resume), or a saved trim to fly from (trim.from).
  std::optional<ResumedRun> resume;
};

// Runs one distributed run to its end on the DDS domain of `cli`; returns its exit code
// (heliflex/errors.hpp exit_code). The report is written before it returns.
int run_supervisor(const CommonCli& cli, SupervisorRun run);

}  // namespace heliflex::dds
