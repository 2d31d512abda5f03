#include "heliflex/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "heliflex/control_schedule.hpp"
#include "heliflex/data_dir.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/schema.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {

Scenario parse_scenario(const std::string& yaml_text, const std::string& name) {
  Scenario s;
  s.file = name;
  s.name = std::filesystem::path(name).filename().string();
  s.yaml_text = yaml_text;
  s.root = load_yaml_text(yaml_text, name);
  if (!s.root.IsMap()) throw ConfigError(name, "(document)", "must be a YAML map");
  const YamlFields top(s.root, name, scenario_schema());
  if (top.node()["manoeuvre"])
    throw ConfigError(name, "manoeuvre",
                      "not available in this build; use controls.inputs for scripted inputs");
  top.only_keys();
  s.system = top.choice("system");
  // Keys of the helicopter scenarios are refused for the verification system rather than
  // silently ignored.
  if (s.system == "verification_two_mass") {
    for (const char* k : {"aircraft", "flight", "fidelity", "trim", "derivatives"})
      if (top.has(k))
        throw ConfigError(name, k, "not used by system verification_two_mass (only by bo105)");
  }
  if (s.system == "bo105") {
    if (!top.has("aircraft"))
      throw ConfigError(name, "aircraft", "missing (an aircraft file, e.g. bo105.yaml)");
    s.derivatives = top.boolean("derivatives");
    if (const auto t = top.optional_child("trim")) {
      s.trim_type = t->choice("type");
      if (s.trim_type == "wind_tunnel") {
        t->only_keys({"type", "advance_ratio", "shaft_angle_deg", "thrust_coefficient",
                      "hub_moment_x_nm", "hub_moment_y_nm", "from"});
        auto& w = s.wind_tunnel;
        w.advance_ratio = t->number("advance_ratio");
        w.shaft_angle = t->number("shaft_angle_deg") * 3.14159265358979323846 / 180;
        w.thrust_coefficient = t->number("thrust_coefficient");
        w.hub_moment_x = t->number("hub_moment_x_nm");
        w.hub_moment_y = t->number("hub_moment_y_nm");
      } else {
        t->only_keys({"type", "max_iterations", "from"});
        s.trim_max_iterations = static_cast<int>(t->integer("max_iterations"));
      }
      if (t->has("from")) {
        if (s.trim_type == "none")
          throw ConfigError(name, "trim.from",
                            "needs trim.type free_flight or wind_tunnel (the saved trim's type)");
        s.trim_from = t->text("from");
        if (s.trim_from.empty())
          throw ConfigError(name, "trim.from", "empty: give a saved trim (RUN/trim.ckpt)");
      }
    }
    s.ground_elevation_m = 0;
    double altitude = 0;
    if (const auto f = top.optional_child("flight")) {
      s.ground_elevation_m = f->number("ground_elevation_m");
      altitude = f->number("altitude_m");
      if (const auto o = f->optional_child("origin")) {
        o->only_keys();
        s.origin = {o->number("latitude_deg"), o->number("longitude_deg"), o->number("heading_deg"),
                    o->number("elevation_m")};
      }
    }
    // No ground for the wind tunnel's held hub, nor under a flight that starts at or below it
    // (flight.altitude_m 0, the default, over sea level): only a flight from above comes down.
    if (s.trim_type == "wind_tunnel" || !(altitude > s.ground_elevation_m))
      s.ground_elevation_m = -std::numeric_limits<double>::infinity();
    if (s.derivatives && !s.trim_from.empty())
      throw ConfigError(name, "derivatives",
                        "true needs the trim to be run (not with trim.from); allowed: false");
    if (s.derivatives && s.trim_type != "free_flight")
      throw ConfigError(name, "derivatives",
                        "true needs trim.type free_flight (derivatives are taken about a "
                        "free-flight trim); allowed: false");
  }

  const YamlFields run = top.child("run");
  run.only_keys();
  s.dt_s = run.number("dt_s");
  s.duration_s = run.number("duration_s");
  const double steps = std::round(s.duration_s / s.dt_s);
  if (steps < 1 || steps > 1e9) {
    throw ConfigError(name, "run.duration_s", "must give between 1 and 1e9 steps of run.dt_s");
  }
  s.n_steps = static_cast<long long>(steps);
  s.window_steps = static_cast<int>(run.integer("window_steps"));
  s.require_monitors = static_cast<int>(run.integer("require_monitors"));
  s.restart_on_fault = static_cast<int>(run.integer("restart_on_fault"));
  const std::string pacing = run.choice("pacing");
  if (pacing == "real_time") {
    s.pacing.mode = PacingMode::kRealTime;
    s.pacing.real_time_factor = 1.0;
  } else if (pacing == "factor") {
    s.pacing.mode = PacingMode::kFactor;
    s.pacing.real_time_factor = run.number("real_time_factor");
  }
  if (run.has("max_lag_s")) {
    if (s.pacing.mode == PacingMode::kAsFastAsPossible)
      throw ConfigError(name, "run.max_lag_s",
                        "applies to paced runs only: set run.pacing to real_time or factor");
    s.pacing.max_lag_s = run.number("max_lag_s");
  }

  if (const auto d = top.optional_child("deadlines")) {
    d->only_keys();
    s.deadlines.discovery_s = d->number("discovery_s");
    s.deadlines.configure_s = d->number("configure_s");
    s.deadlines.step_s = d->number("step_s");
    s.deadlines.liveliness_s = d->number("liveliness_s");
    s.deadlines.trim_evaluation_s = d->number("trim_evaluation_s");
  }
  if (const auto c = top.optional_child("controls")) {
    const ControlSchedule cs = parse_control_schedule(*c);
    s.controls_source = cs.source;
    s.scas = cs.scas;
    s.stale_input_s = cs.stale_input_s;
    if (s.scas && s.system != "bo105")
      throw ConfigError(
          name, "controls.scas",
          "needs an aircraft's SCAS gains (system bo105); allowed for " + s.system + ": false");
    if (s.controls_source == ControlSource::kLive) {
      if (s.pacing.mode == PacingMode::kAsFastAsPossible)
        throw ConfigError(name, "controls.source",
                          "live needs run.pacing real_time or factor (a pilot flies in wall-clock "
                          "time; this run is as_fast_as_possible)");
      if (s.system != "bo105")
        throw ConfigError(name, "controls.source",
                          "live needs an aircraft's control travel (system bo105); allowed for " +
                              s.system + ": schedule, replay");
    }
  }
  return s;
}

Scenario replay_scenario(const Scenario& s, const std::string& controls_csv) {
  YAML::Node root = YAML::Clone(s.root);
  YAML::Node c = root["controls"];
  for (const char* k : {"source", "stale_input_s", "scas", "inputs", "replay_file"}) c.remove(k);
  c["source"] = "replay";
  c["replay_file"] = controls_csv;
  YAML::Node run = root["run"];
  for (const char* k : {"pacing", "real_time_factor", "max_lag_s"}) run.remove(k);
  run["pacing"] = "as_fast_as_possible";
  YAML::Emitter em;
  em << root;
  return parse_scenario(em.c_str(), s.file);
}

Scenario load_scenario_file(const std::string& file) {
  return parse_scenario(read_config_file(file), file);
}

// The aircraft file named in the scenario: as given if it exists, else in the data's aircraft/
// (HELIFLEX_DATA_DIR or the installed tree's, heliflex/data_dir.hpp). Each host resolves it
// itself: the scenario travels in the run config, the files do not.
std::string aircraft_file(const Scenario& s) {
  const YamlFields top(s.root, s.file, scenario_schema());
  const std::string name = top.text("aircraft");
  const std::filesystem::path dir = data_path("aircraft");
  for (const auto& p : {std::filesystem::path(name), dir / name})
    if (std::filesystem::exists(p)) return p.string();
  throw ConfigError(s.file, "aircraft",
                    "'" + name + "' not found (looked as given and in " + dir.string() +
                        "; HELIFLEX_DATA_DIR sets the data folder)");
}

Atmosphere flight_atmosphere(const Scenario& s) {
  const YamlFields top(s.root, s.file, scenario_schema());
  const auto f = top.optional_child("flight");
  if (!f) return isa(0.0);
  Atmosphere a = isa(f->number("altitude_m"), f->number("isa_temperature_offset_k"));
  if (f->has("air_density_kg_m3")) a.density_kg_m3 = f->number("air_density_kg_m3");
  return a;
}

}  // namespace heliflex
