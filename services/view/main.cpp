// heliflex-view: a live view of a run in the browser (deploy/README.md "Live view"). An observer
// like heliflex-monitor: it joins and leaves at any time, reads best effort, writes nothing into
// the run but its own status; it serves a page on --http (loopback by default) and pushes the
// run's state to it at --rate frames a second. --replay RUN_FOLDER plays a recorded run instead.
// The command line; the logic is heliflex/view.hpp.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <string>

#include "heliflex/build_id.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/view.hpp"

using namespace heliflex;
using namespace heliflex::dds;

int main(int argc, char** argv) {
  CLI::App app{"heliflex view: the run's state live in the browser, or a recorded run replayed"};
  app.set_version_flag("--version", version_line());
  CommonCli cli;
  cli.dds.transport = "udp";  // as a monitor: never shared memory (a stopped reader holds it)
  cli.add(app);
  ViewOptions o;
  o.name = default_view_name();
  std::string http = "127.0.0.1:8080";
  app.add_option("--http", http,
                 "ADDR:PORT to serve the page on (loopback unless told otherwise, e.g. "
                 "0.0.0.0:8080 for every interface)")
      ->capture_default_str();
  app.add_option("--rate", o.rate_hz, "frames pushed to the page per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 120.0));
  add_observer_name_option(app, o.name);
  app.add_option("--replay", o.replay_dir,
                 "a run folder to replay (its CSV or HDF5 recording) instead of a live run");
  app.add_option("--speed", o.replay_speed,
                 "replay: simulated seconds per wall-clock second (the page changes it too)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  return program_main(app, argc, argv, "view", cli.log_level, [&]() -> int {
    // With DDS Security a view is a monitor: it reads what a monitor reads, under its identity.
    if (cli.dds.identity.empty()) cli.dds.identity = "monitor";
    validate(cli.dds);
    cli.place();
    parse_http_address(http, o.http_host, o.http_port);
    require_run_name(o.name, "--name");
    if (!o.replay_dir.empty() && !std::filesystem::is_directory(o.replay_dir))
      throw ConfigError("(command line)", "--replay", "'" + o.replay_dir + "' is not a folder");
    return run_view(cli, o);
  });
}
