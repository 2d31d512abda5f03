// Checking configuration files before a run: `--validate FILE` and `--print-schema TYPE` of every
// program that reads one, and the supervisor's check of a scenario before discovery.
#pragma once

#include <string>
#include <vector>

#include "heliflex/scenario.hpp"

namespace heliflex {

struct ConfigCheck {
  std::string type;                // scenario, aircraft, blade or stick
  std::vector<std::string> files;  // the other files it was checked with (aircraft, blade, C81)
};

// The whole file, against its schema (every key, also of sections a run would not read) and
// then as a run reads it: for a scenario every model built (the aircraft file with its blade and
// aerofoil, live controls' travel, the SCAS gains, a replay's controls.csv). The type is
// detected from the top-level keys unless given. Throws ConfigError naming file, key and range.
ConfigCheck validate_config_file(const std::string& file, const std::string& type = "");

// A scenario's every section, before any service is started. The aircraft file (and what it
// names) only if this host has it or `aircraft_required`; a replay's controls.csv only with
// `read_replay` (it is the controls host's file). Returns the aircraft file and the files it
// names, if it was checked. Throws ConfigError.
std::vector<std::string> check_scenario(const Scenario& s, bool aircraft_required,
                                        bool read_replay);

}  // namespace heliflex
