#include "heliflex/config_check.hpp"

#include <spdlog/spdlog.h>

#include "heliflex/airframe/airframe.hpp"
#include "heliflex/bo105_system.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/models.hpp"
#include "heliflex/pilot_controls.hpp"
#include "heliflex/rotor/airfoil_table.hpp"
#include "heliflex/rotor/blade.hpp"
#include "heliflex/rotor/rotor_role.hpp"
#include "heliflex/schema.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {
namespace {

// The aircraft file against its schema, and its controls section (travel, SCAS gains) as the
// controls read it, also when the scenario flies neither; returns the file and the files it
// names (blade, C81).
std::vector<std::string> aircraft_files(const std::string& file, const YAML::Node& doc) {
  aircraft_schema().check(doc, file);
  if (doc["controls"]) {
    load_control_travel(file);
    if (doc["controls"]["scas"]) load_scas(file);
  }
  const rotor::RotorInstallation inst = rotor::load_rotor_installation(file);
  return {file, inst.blade_file, inst.airfoil_file};
}

}  // namespace

std::vector<std::string> check_scenario(const Scenario& s, bool aircraft_required,
                                        bool read_replay) {
  scenario_schema().check(s.root, s.file);
  if (s.system != "bo105") {
    make_rotor_model(s);  // the two-mass system's parameters
    make_controls_model(s);
    return {};
  }
  initial_airframe(s);
  flight_atmosphere(s);
  rotor_fidelity(s);
  if (!aircraft_required) {
    try {
      aircraft_file(s);
    } catch (const ConfigError& e) {
      spdlog::info("{}: not on this host; each service checks the aircraft file it has", e.what());
      return {};
    }
  }
  // The models read the rest of it: rotor, blade and C81, airframe.
  const std::string a = aircraft_file(s);
  std::vector<std::string> files = aircraft_files(a, load_yaml_file(a));
  make_rotor_model(s);
  make_airframe_model(s);
  if (read_replay || s.controls_source != ControlSource::kReplay) make_controls_model(s);
  return files;
}

ConfigCheck validate_config_file(const std::string& file, const std::string& type) {
  const YAML::Node doc = load_yaml_file(file);
  ConfigCheck c;
  c.type = type.empty() ? detect_file_type(doc) : type;
  if (c.type.empty())
    throw ConfigError(file, "(document)",
                      "not a heliflex configuration file: a scenario has 'system', an aircraft "
                      "'airframe' and 'rotor', a blade 'stations', a stick mapping 'collective', "
                      "'longitudinal', 'lateral', 'pedals' or 'buttons'");
  const Schema* schema = schema_named(c.type);
  if (!schema)
    throw ConfigError(
        "(command line)", "type",
        "'" + c.type + "' is not a file type; one of: scenario, aircraft, blade, stick");
  if (c.type == "scenario") {
    c.files = check_scenario(load_scenario_file(file), true, true);
  } else if (c.type == "aircraft") {
    c.files = aircraft_files(file, doc);
    c.files.erase(c.files.begin());  // the file itself
    airframe::load_aircraft_file(file);
    rotor::load_blade_file(c.files[0]);
    rotor::load_c81(c.files[1]);
  } else if (c.type == "blade") {
    schema->check(doc, file);
    rotor::load_blade_file(file);
  } else {
    // A stick mapping has no rule beyond its schema (heliflex-stick reads it through it).
    schema->check(doc, file);
  }
  return c;
}

}  // namespace heliflex
