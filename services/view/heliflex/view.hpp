// heliflex-view's logic (deploy/README.md "Live view"): a read-only observer that serves a web
// page on HTTP and pushes the run's state to it (server-sent events) at a display rate, from a
// live run on the DDS domain or from a recorded run folder (--replay).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "heliflex/control_travel.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/messages.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex::dds {

struct ViewOptions {
  std::string name;                     // observer name (valid_run_name)
  std::string http_host = "127.0.0.1";  // loopback unless told otherwise
  int http_port = 8080;
  double rate_hz = 30;        // frames pushed per second (the run is decimated to it)
  std::string replay_dir;     // "" : live; else a run folder (CSV, or HDF5 made CSV)
  double replay_speed = 1.0;  // replay: simulated seconds per wall-clock second
};

// view-<host>-<pid>, as default_monitor_name.
std::string default_view_name();

// "ADDR:PORT" -> host and port; ConfigError naming --http otherwise.
void parse_http_address(const std::string& text, std::string& host, int& port);

// What a frame is made of: the newest samples of a run, and what the controls panel shows
// them against. Any of them may be missing (null).
struct ViewSamples {
  const AirframeSample* airframe = nullptr;
  const ControlSample* controls = nullptr;
  const RotorLoadsSample* loads = nullptr;
  const RotorStateSample* rotor = nullptr;
  const PilotSample* pilot = nullptr;     // a live pilot's newest input (a fresh one only)
  const ControlSample* trim = nullptr;    // the trim the controls fly about (the trim marks)
  const ControlTravel* travel = nullptr;  // the aircraft's control travel (stick positions)
};

// One frame of the page: the values a flight display shows (airspeed, altitude, vertical speed,
// heading, attitude and rates in display units), the blade angles with their trim, the stick
// positions (the pilot's own, or those the blade angles correspond to through the travel) with
// the trim's, the rotor's loads, and the blades' tip flap and lag angles over the azimuth from
// their multiblade coordinates. Pure: the live view and the replay build frames with it.
nlohmann::json view_frame(const ViewSamples& s);

// Serves until SIGINT/SIGTERM (live) or, for a replay, until stopped; returns the exit code.
int run_view(const CommonCli& cli, const ViewOptions& options);

}  // namespace heliflex::dds
