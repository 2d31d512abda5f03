// Scenario file (YAML): what to run, with which time step, pacing and deadlines. Loaded and
// validated by the supervisor, sent verbatim in RunConfig, and parsed again (same validation)
// by every service, so that all processes agree on one document.
#pragma once

#include <yaml-cpp/yaml.h>

#include <limits>
#include <string>

#include "heliflex/atmosphere.hpp"

namespace heliflex {

enum class PacingMode { kAsFastAsPossible, kRealTime, kFactor };

// Where the controls come from (controls.source): the scenario's schedule; the newest
// PilotInput of a live pilot, turned into blade angles at each step; or a recorded controls.csv.
enum class ControlSource { kSchedule, kLive, kReplay };

// Most observers a run may wait for (run.require_monitors). Any number more may watch.
constexpr int kMaxRequiredMonitors = 32;
// Most service restarts a run may allow (run.restart_on_fault).
constexpr int kMaxRestarts = 100;

struct Pacing {
  PacingMode mode = PacingMode::kAsFastAsPossible;
  double real_time_factor = 1.0;  // simulated seconds per wall second (kFactor; 1 for kRealTime)
  // A paced run that falls behind catches up (steps whose slot has passed are released at
  // once); more than this far behind (s of wall time) it ends with an error. 0 = no limit.
  double max_lag_s = 0;
};

// Every wait on another process has one of these deadlines (seconds of wall time).
struct Deadlines {
  double discovery_s = 20.0;         // all required services seen
  double configure_s = 20.0;         // all services READY after the run config
  double step_s = 1.5;               // no progress on the step clock for this long = hung service
  double liveliness_s = 1.0;         // no heartbeat for this long = dead service
  double trim_evaluation_s = 120.0;  // one held trim evaluation answered by rotor and airframe
};

struct Scenario {
  std::string file;       // where it was read from (for error messages)
  std::string name;       // file name without folder
  std::string yaml_text;  // the document itself
  YAML::Node root;
  std::string system;     // "verification_two_mass" (lockstep verification) or "bo105"
  double dt_s = 0.002;    // s
  double duration_s = 1;  // s
  long long n_steps = 0;  // round(duration / dt)
  int window_steps = 16;  // time-advance grant window (steps granted ahead of the last completed)
  // Observers (heliflex-monitor instances) the distributed run waits for before it starts
  // (run.require_monitors; the supervisor's --require-monitor asks for at least one).
  int require_monitors = 0;
  // Distributed runs: a service that dies is restarted (by whatever started it), every service
  // rolls back to the last checkpoint, and the run goes on, this many times (run.restart_on_fault;
  // the supervisor's --restart-on-fault overrides it). 0: a fault ends the run.
  int restart_on_fault = 0;
  Pacing pacing;
  Deadlines deadlines;
  ControlSource controls_source = ControlSource::kSchedule;  // controls.source
  // controls.scas: the controls read the airframe state of each step (rate feedback), so the
  // controls of step k wait for the airframe state of step k.
  bool scas = false;
  double stale_input_s = 0.5;      // controls.stale_input_s (live controls)
  std::string trim_type = "none";  // bo105: "free_flight", "wind_tunnel" (in process) or "none"
  int trim_max_iterations = 25;    // free-flight trim: Newton iterations before giving up
  // trim.from: a saved trim (RUN/trim.ckpt) to fly from instead of trimming, as written (the
  // path is resolved by whoever reads it: heliflex-sim, the supervisor; saved_trim_run).
  std::string trim_from;
  bool derivatives = false;  // bo105 with trim: stability and control derivatives
  // bo105: the ground's elevation (m above sea level, flat; flight.ground_elevation_m). A flight
  // that starts above it and whose CG comes down to it ends with EnvelopeError (errors.hpp):
  // the model has no undercarriage. -infinity (no ground) for the verification system, the
  // wind tunnel and a flight that starts at or below it (flight.altitude_m 0 over sea level).
  double ground_elevation_m = -std::numeric_limits<double>::infinity();
  // flight.origin: where the run's flat earth lies on the WGS-84 ellipsoid, for the outputs
  // that place the aircraft on the globe (heliflex-bridge). The default is San Francisco
  // International (KSFO), FlightGear's default airport, whose scenery Debian's FlightGear data
  // carries: its aerodrome reference point (FAA, 37-37-08.3 N, 122-22-29.6 W).
  struct GeoOrigin {
    double latitude_deg = 37.618972;
    double longitude_deg = -122.374889;
    double heading_deg = 0;  // true heading of the run's x axis
    double elevation_m = 0;  // height above the ellipsoid of the run's z = 0 (its sea level)
  } origin;
  // trim: {type: wind_tunnel, ...}: the rotor alone on a fixed hub in a uniform stream.
  struct WindTunnel {
    double advance_ratio = 0;       // mu = V cos(alpha_s) / (Omega R)
    double shaft_angle = 0;         // rad, alpha_s, shaft tilted forward (into the wind) > 0
    double thrust_coefficient = 0;  // target C_T = T / (rho pi R^2 (Omega R)^2)
    double hub_moment_x = 0;        // N m, target hub moment about x_O (aft; a roll moment)
    double hub_moment_y = 0;        // N m, target hub moment about y_O (a pitch moment)
  } wind_tunnel;
};

// Both throw ConfigError naming the file, key and allowed range.
Scenario load_scenario_file(const std::string& file);
Scenario parse_scenario(const std::string& yaml_text, const std::string& name);

// The scenario `s` (a recorded run's scenario.yaml) flying the controls recorded in
// `controls_csv` (controls.source: replay) as fast as possible: the pilot and the SCAS are in
// the recording, so live keys, scas and scheduled inputs are dropped.
Scenario replay_scenario(const Scenario& s, const std::string& controls_csv);

// The aircraft file named in the scenario: as given if it exists, else in the data's aircraft/
// (HELIFLEX_DATA_DIR or the installed tree's, heliflex/data_dir.hpp); ConfigError naming the
// scenario's `aircraft` key when neither exists.
std::string aircraft_file(const Scenario& s);

// The flight's air: the ISA at flight.altitude_m (default 0) with flight.isa_temperature_offset_k
// (default 0); flight.air_density_kg_m3, when given, replaces the density (the speed of sound
// stays the ISA temperature's). One atmosphere for the whole run: the density does not follow
// the aircraft's height as it climbs or descends (an approximation: 0.1 % per 10 m).
Atmosphere flight_atmosphere(const Scenario& s);

}  // namespace heliflex
