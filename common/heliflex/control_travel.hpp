// From the pilot's controls to blade angles: the aircraft's control travel (the `controls`
// section of the aircraft file) and the checks a PilotInput sample must pass. Pure functions of
// the configuration; used by the live controls model (controls.source: live), by heliflex-stick
// and by the observers that show the stick (heliflex-view, heliflex-bridge), which link no model.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "heliflex/messages.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex {

// One control: the blade angle at each end of its travel (rad), linear between.
struct ControlAxis {
  double at_min = 0;  // collective at 0, the others at -1
  double at_max = 0;  // at 1
};

// The aircraft file's `controls` section:
//   controls:
//     centre: trim | absolute
//     collective_deg:   {at_min: .., at_max: ..}   # theta0 at lever down (0) and up (1)
//     longitudinal_deg: {at_min: .., at_max: ..}   # theta1s at stick full aft (-1), forward (1)
//     lateral_deg:      {at_min: .., at_max: ..}   # theta1c at stick full left (-1), right (1)
//     pedals_deg:       {at_min: .., at_max: ..}   # theta0tr at left pedal (-1), right (1)
// centre trim: the travel's centre (collective 0.5, the others 0) gives the trim (or the
// scenario's controls.trim) and the travel moves the angles by the same amounts about it;
// absolute: the angles are the travel's own.
struct ControlTravel {
  bool centre_on_trim = true;
  ControlAxis collective, longitudinal, lateral, pedals;
};

// Reads the section; ConfigError naming the file, key and range. A file without the section is
// refused naming it (live controls need it).
ControlTravel load_control_travel(const std::string& aircraft_file);
// The same, or nothing for a file without the section (the report's control derivatives).
std::optional<ControlTravel> find_control_travel(const std::string& aircraft_file);

// Radians of blade angle per % of full travel (stop to stop) of each control in the sense of a
// positive input of Table 1's control derivatives (Goulos et al. 2014, Table 1, from its
// Ref. 35): collective up, longitudinal stick aft, lateral stick right, right pedal. The sense
// is read off the table's own on-axis signs (Z_theta0 < 0: collective up climbs; M_theta1s > 0:
// the stick input pitches nose up, so aft; L_theta1c > 0: it rolls to starboard, so right), the
// identification literature's "positive input, positive response" convention. In the order
// theta0, theta1s, theta1c, theta0tr.
std::array<double, 4> table1_rad_per_percent(const ControlTravel& t);

// "" if every value of `p` is finite and inside its travel (collective [0, 1], the others
// [-1, 1]), else what is wrong, e.g. "lateral 1.5 outside [-1, 1]". Never clamped.
std::string pilot_sample_problem(const PilotSample& p);

// The blade angles for stick positions `p` (checked with pilot_sample_problem first) about
// `trim` (theta0, theta1s, theta1c, theta0tr; aux and step/t are taken from trim).
ControlSample blade_angles(const ControlTravel& travel, const ControlSample& trim,
                           const PilotSample& p);

// The inverse of blade_angles: the stick positions that give the blade angles `c` about `trim`
// (not checked against the travel: a SCAS increment or a scripted input may lie outside it, and
// is shown where it is). A travel whose two ends are equal gives its centre.
PilotSample stick_positions(const ControlTravel& travel, const ControlSample& trim,
                            const ControlSample& c);

// The trim the controls fly about and the aircraft's control travel, from a scenario: the
// scenario's controls.trim (a trimmed run replaces it by its TrimResult) and the `controls`
// section of its aircraft file, looked up as every service does (aircraft_file). Without them
// `problem` says why (an aircraft file this host lacks, or one without a controls section).
struct ControlReference {
  std::optional<ControlSample> trim;
  std::optional<ControlTravel> travel;
  std::string problem;
};
ControlReference control_reference(const Scenario& s);

}  // namespace heliflex
