// heliflex-bridge: the aircraft to a networked simulator's other parts (deploy/README.md
// "FlightGear and DIS"): FlightGear's native FDM for an out-the-window view (--fg), DIS Entity
// State PDUs for the simulation network (--dis). An observer like the view: it joins and leaves
// at any time, reads best effort and never holds up a run. The logic is heliflex/bridge.hpp.
#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "heliflex/bridge.hpp"
#include "heliflex/build_id.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/errors.hpp"

using namespace heliflex;
using namespace heliflex::dds;

int main(int argc, char** argv) {
  CLI::App app{"heliflex bridge: the aircraft to FlightGear (native FDM) and to DIS"};
  app.set_version_flag("--version", version_line());
  CommonCli cli;
  cli.dds.transport = "udp";  // as a monitor: never shared memory (a stopped reader holds it)
  cli.add(app);
  BridgeOptions o;
  o.name = default_bridge_name();
  std::vector<std::string> fg;
  std::string dis;
  int exercise = 1, site = 1, application = 1, entity = 1, force = 1;
  std::string marking = "BO105";
  app.add_option("--fg", fg,
                 "HOST:PORT[@HZ]: FlightGear native FDM (version 24) packets at HZ a second (60 "
                 "if not given), for fgfs --native-fdm=socket,in,HZ,,PORT,udp --fdm=null; "
                 "repeatable");
  app.add_option("--dis", dis,
                 "HOST:PORT: DIS Entity State PDUs (IEEE 1278.1-2012), e.g. 127.0.0.1:3000 or a "
                 "broadcast address");
  app.add_option("--rate", o.read_rate_hz,
                 "airframe states read per second (the run is decimated to it; DIS checks its "
                 "dead reckoning at each)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 240.0));
  app.add_option("--dis-exercise", exercise, "DIS exercise id")
      ->capture_default_str()
      ->check(CLI::Range(1, 255));
  app.add_option("--dis-site", site, "DIS site id")
      ->capture_default_str()
      ->check(CLI::Range(1, 65534));
  app.add_option("--dis-application", application, "DIS application id")
      ->capture_default_str()
      ->check(CLI::Range(1, 65534));
  app.add_option("--dis-entity", entity, "DIS entity id")
      ->capture_default_str()
      ->check(CLI::Range(1, 65534));
  app.add_option("--dis-force", force, "DIS force id: 0 other, 1 friendly, 2 opposing, 3 neutral")
      ->capture_default_str()
      ->check(CLI::Range(0, 3));
  app.add_option("--dis-marking", marking,
                 "DIS marking: the aircraft's name, 1 to 11 ASCII characters")
      ->capture_default_str();
  add_observer_name_option(app, o.name);
  return program_main(app, argc, argv, "bridge", cli.log_level, [&]() -> int {
    // With DDS Security a bridge is a monitor: it reads what a monitor reads, under its identity.
    if (cli.dds.identity.empty()) cli.dds.identity = "monitor";
    validate(cli.dds);
    cli.place();
    require_run_name(o.name, "--name");
    for (const auto& f : fg) o.fg.push_back(parse_udp_target(f, "--fg", 60, true));
    if (!dis.empty()) o.dis = parse_udp_target(dis, "--dis", 0, false);
    if (o.fg.empty() && !o.dis)
      throw ConfigError("(command line)", "--fg/--dis",
                        "nothing to send: give --fg HOST:PORT[@HZ], --dis HOST:PORT or both");
    if (marking.empty() || marking.size() > 11)
      throw ConfigError("(command line)", "--dis-marking",
                        "'" + marking + "' must be 1 to 11 characters");
    for (char c : marking)
      if (c < 0x20 || c > 0x7e)
        throw ConfigError("(command line)", "--dis-marking",
                          "'" + marking + "' must be printable ASCII");
    o.dis_template.exercise = static_cast<std::uint8_t>(exercise);
    o.dis_template.id = {static_cast<std::uint16_t>(site), static_cast<std::uint16_t>(application),
                         static_cast<std::uint16_t>(entity)};
    o.dis_template.force = static_cast<std::uint8_t>(force);
    o.dis_template.marking = marking;
    return run_bridge(cli, o);
  });
}
