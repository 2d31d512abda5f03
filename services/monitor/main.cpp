// heliflex-monitor: an observer. Any number may join or leave a run at any time, each under its
// own name (--name); it prints a live status line and records every topic to CSV in the run
// folder. It never slows the lockstep: it writes nothing the lockstep waits for, and the
// lockstep's writers keep a bounded history that a slow or stopped monitor cannot fill up
// (idl/README.md "Topics and QoS").
// The command line; the logic is heliflex/monitor.hpp.
#include <spdlog/spdlog.h>

#include <string>

#include "heliflex/build_id.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/monitor.hpp"
#include "heliflex/record_cli.hpp"

using namespace heliflex;
using namespace heliflex::dds;

int main(int argc, char** argv) {
  CLI::App app{"heliflex monitor: records every topic of a run and prints its status"};
  app.set_version_flag("--version", version_line());
  CommonCli cli;
  // A monitor attaches over UDP (loopback in the built-in profile), never shared memory, even
  // when the services use --transport shm: a stopped shared-memory reader holds the writers'
  // buffers and port locks and would stall the lockstep, a stopped UDP reader only loses
  // datagrams in its own socket buffer. HELIFLEX_TRANSPORT (the services' setting) does not
  // apply; an explicit --transport shm does.
  cli.dds.transport = "udp";
  cli.add(app);
  std::string out_dir;
  double wait_s = 60;
  std::string name = default_monitor_name();
  add_observer_name_option(app, name);
  app.add_option("--out", out_dir,
                 "run folder (default out/<run-id>; when another monitor records there, "
                 "out/<run-id>/<name>)");
  bool best_effort = false;
  app.add_flag("--best-effort", best_effort,
               "BEST_EFFORT readers for the lockstep data: costs the writers nothing, may lose "
               "samples under load (default RELIABLE: complete recording)");
  RecordCli recording;
  recording.add(app);
  app.add_option("--wait-s", wait_s, "how long to wait for a run to appear (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  return program_main(app, argc, argv, "monitor", cli.log_level, [&]() -> int {
    validate(cli.dds);
    cli.place();
    require_run_name(name, "--name");
    const RecordRates rates = recording.rates();
    const RecordFormat record_format = recording.record_format();
    return run_monitor(cli, {name, out_dir, wait_s, best_effort, rates, record_format});
  });
}
