// heliflex-bridge's logic (deploy/README.md "FlightGear and DIS"): an observer, like the view,
// that reads the run's airframe state (best effort, decimated by the writers to its rate) and
// sends the aircraft to the simulators of a network: FlightGear's native FDM packets for an
// out-the-window view, and DIS Entity State PDUs. It never holds up a run: nothing it does is
// on a step's path, and a simulator that is not listening costs nothing but the UDP send.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "heliflex/control_travel.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/dis.hpp"
#include "heliflex/fg_net_fdm.hpp"
#include "heliflex/messages.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex::dds {

// A UDP destination and the rate sent to it.
struct UdpTarget {
  std::string host;
  int port = 0;
  double rate_hz = 0;  // FlightGear: packets per second; DIS: unused (dead reckoning decides)
};

struct BridgeOptions {
  std::string name;               // observer name (valid_run_name)
  std::vector<UdpTarget> fg;      // --fg HOST:PORT[@HZ]
  std::optional<UdpTarget> dis;   // --dis HOST:PORT
  double read_rate_hz = 60;       // airframe samples read per second (the DIS check rate too)
  dis::EntityState dis_template;  // exercise, ids, force, type and marking of the PDUs
};

// bridge-<host>-<pid>, as default_monitor_name.
std::string default_bridge_name();

// "HOST:PORT[@HZ]" -> a target; ConfigError naming `option` otherwise. `default_rate` when no
// "@HZ" is given; `rate_allowed` false refuses one.
UdpTarget parse_udp_target(const std::string& text, const std::string& option, double default_rate,
                           bool rate_allowed);

// What the outputs need of a run: where its flat earth lies, its air's density ratio and the
// control reference (stick positions), from its scenario.
struct BridgeRun {
  geo::Origin origin;
  double density_ratio = 1;
  ControlReference controls;
};
BridgeRun bridge_run(const Scenario& s);

// One airframe state (and the newest controls, if any) on the globe. Pure.
fg::AircraftSample aircraft_sample(const BridgeRun& run, const AirframeSample& a,
                                   const ControlSample* controls);

// Runs until SIGINT/SIGTERM; returns the exit code.
int run_bridge(const CommonCli& cli, const BridgeOptions& options);

}  // namespace heliflex::dds
