// heliflex-monitor's observer (deploy/README.md "Observers"): joins a run on the DDS domain at
// any time, records every topic into the run folder (CSV or HDF5, heliflex/recorder.hpp), prints
// a status line, and never slows the lockstep. heliflex-monitor is its command line; a test or
// an embedding program may call it directly.
#pragma once

#include <string>

#include "heliflex/dds/service_base.hpp"
#include "heliflex/recorder.hpp"

namespace heliflex::dds {

struct MonitorOptions {
  std::string name;          // this observer's name (valid_run_name)
  std::string out_dir;       // "" : out/<run-id> (out/<run-id>/<name> when another monitor has it)
  double wait_s = 60;        // how long to wait for a run to appear (s)
  bool best_effort = false;  // BEST_EFFORT data readers (may lose samples under load)
  RecordRates rates;         // --record TOPIC=every:N
  RecordFormat format = RecordFormat::kCsv;
};

// monitor-<host>-<pid>, the host cut and cleaned to the allowed characters.
std::string default_monitor_name();

// Records one run to its end; returns the exit code (heliflex/errors.hpp exit_code).
int run_monitor(const CommonCli& cli, const MonitorOptions& options);

}  // namespace heliflex::dds
