// A flight that leaves what the model can fly ends with a named event: a rotor state past the
// blade model's validity (RotorRole::kTipDeflectionLimit); the aircraft coming down
// to the scenario's ground (flight.ground_elevation_m) ends the in-process run with
// EnvelopeError at that step, the recording kept with the contact step; a flight that starts at
// or below the ground, or the two-mass system, has no ground.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "heliflex/errors.hpp"
#include "heliflex/harness.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex {
namespace {

// The airframe recording's rows: (step, z_earth).
std::vector<std::pair<long long, double>> airframe_rows(const std::filesystem::path& dir) {
  std::ifstream in(dir / "airframe_state.csv");
  std::string line;
  std::getline(in, line);  // header: step,t[s],x_earth[m],y_earth[m],z_earth[m],...
  std::vector<std::pair<long long, double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string step, t, x, y, z;
    std::getline(s, step, ',');
    std::getline(s, t, ',');
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    std::getline(s, z, ',');
    rows.emplace_back(std::stoll(step), std::stod(z));
  }
  return rows;
}

// Runs `s` in process recording into `dir` (emptied first) and returns the EnvelopeError's
// message that ended it ("" if none did), printed.
std::string envelope_event(const Scenario& s, const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  std::string what;
  {
    Recorder rec(dir.string());
    try {
      run_in_process(s, &rec);
    } catch (const EnvelopeError& e) {
      what = e.what();
    }
  }
  std::printf("%s\n", what.c_str());
  return what;
}

// A Bo 105 with its collective at 0 deg from rest 3 m above flat ground at 200 m: it falls
// (about 0.8 s in vacuum) and the run of 3 s ends at the contact step.
TEST(GroundContact, EndsTheFlightNamedAtTheStepAndKeepsTheRecording) {
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\n"
      "flight: {speed_kt: 0, altitude_m: 203, ground_elevation_m: 200}\n"
      "fidelity: {modes_per_dof: 2, elements: 10}\nrun: {dt_s: 0.002, duration_s: 3}\n",
      "ground.yaml");
  EXPECT_EQ(s.ground_elevation_m, 200.0);
  const auto dir = std::filesystem::temp_directory_path() / "heliflex-ground-contact-test";
  const std::string what = envelope_event(s, dir);
  ASSERT_EQ(what.rfind(std::string(kEnvelopePrefix) + "the aircraft hit the ground at t = ", 0), 0u)
      << what;
  const auto rows = airframe_rows(dir);
  ASSERT_GE(rows.size(), 3u);
  const auto& [k_last, z_last] = rows.back();
  EXPECT_LE(-z_last, 200.0);  // the contact step is recorded: at or below the ground
  EXPECT_GT(-rows[rows.size() - 2].second, 200.0);  // and the one before it above
  EXPECT_NE(what.find("(step " + std::to_string(k_last) + ";"), std::string::npos) << what;
  EXPECT_LT(k_last, 1500);  // well before the run's 3 s
  std::filesystem::remove_all(dir);
}

// No ground under a flight that starts at or below it (the default altitude 0 over sea level),
// nor for the verification system: both run their whole duration.
TEST(GroundContact, NoGroundUnderAFlightThatStartsAtOrBelowIt) {
  const Scenario at_sea_level = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 0}\n"
      "fidelity: {modes_per_dof: 2, elements: 10}\nrun: {dt_s: 0.002, duration_s: 0.2}\n",
      "sea.yaml");
  EXPECT_EQ(at_sea_level.ground_elevation_m, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(run_in_process(at_sea_level, nullptr).steps, 100);
  const Scenario two_mass =
      load_scenario_file(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/scenarios/two-mass.yaml");
  EXPECT_EQ(two_mass.ground_elevation_m, -std::numeric_limits<double>::infinity());
}

// A rotor driven past the blade model's validity ends with that event, named, before its loads
// become NaN: the Bo 105 at 80 kt, untrimmed, collective 20 deg and a step to 30 deg at 0.2 s.
// Without the check this run diverged at step 1013 (2.026 s, "the rotor's loads are not
// finite"), the flapping past 48 deg. The recording ends with the airframe state the rotor
// stepped on.
TEST(RotorValidity, HugeCollectiveEndsWithTheRotorOutsideTheModel) {
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 80, altitude_m: 500}\n"
      "fidelity: {modes_per_dof: 3, elements: 20}\nrun: {dt_s: 0.002, duration_s: 3}\n"
      "controls:\n  trim: {theta0_deg: 20, theta1s_deg: -1.2, theta1c_deg: 0.8, theta0tr_deg: 3}\n"
      "  inputs: [{control: theta0, shape: step, start_s: 0.2, amplitude_deg: 10}]\n",
      "collective.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "heliflex-rotor-validity-test";
  const std::string what = envelope_event(s, dir);
  ASSERT_EQ(
      what.rfind(std::string(kEnvelopePrefix) + "the rotor left the model's validity at t = ", 0),
      0u)
      << what;
  EXPECT_NE(what.find("tip flap deflection"), std::string::npos) << what;
  EXPECT_NE(what.find("past 25 % of its length (1.135 m)"), std::string::npos) << what;
  const auto rows = airframe_rows(dir);
  ASSERT_GE(rows.size(), 2u);
  const long long k_last = rows.back().first;
  // The rotor's step k ran on airframe state k, the last recorded.
  EXPECT_NE(what.find("(step " + std::to_string(k_last) + ")"), std::string::npos) << what;
  EXPECT_LT(k_last, 1013);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace heliflex
