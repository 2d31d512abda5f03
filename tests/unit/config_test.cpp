// Unit tests of configuration loading and validation (common/).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "heliflex/bo105_system.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/two_mass.hpp"

namespace heliflex {
namespace {

const char* kGood = R"(
system: verification_two_mass
run: {dt_s: 0.002, duration_s: 1.0}
verification: {mass1_kg: 1, mass2_kg: 2, stiffness_n_m: 10}
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "t.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, GoodFileParsesWithDefaults) {
  const Scenario s = parse_scenario(kGood, "dir/t.yaml");
  EXPECT_EQ(s.name, "t.yaml");
  EXPECT_EQ(s.n_steps, 500);
  EXPECT_EQ(s.window_steps, 16);
  EXPECT_EQ(s.pacing.mode, PacingMode::kAsFastAsPossible);
  EXPECT_DOUBLE_EQ(s.deadlines.liveliness_s, 1.0);
}

TEST(Scenario, OutOfRangeNamesFileKeyAndRange) {
  std::string t = kGood;
  t.replace(t.find("dt_s: 0.002"), 11, "dt_s: 5");
  EXPECT_EQ(error_of(t), "t.yaml: run.dt_s: value 5 is out of range; allowed [1e-5, 0.1]");
}

TEST(Scenario, NonNumberAndNonFiniteRefused) {
  std::string t = kGood;
  t.replace(t.find("dt_s: 0.002"), 11, "dt_s: fast");
  EXPECT_NE(error_of(t).find("run.dt_s: 'fast' is not a number"), std::string::npos);
  t = kGood;
  t.replace(t.find("dt_s: 0.002"), 11, "dt_s: .nan");
  EXPECT_NE(error_of(t).find("run.dt_s"), std::string::npos);
}

// flight.origin (heliflex-bridge): its defaults (KSFO), the values given, and a latitude
// outside [-85, 85] or an unknown key refused naming them.
TEST(Scenario, FlightOriginDefaultsValuesAndRange) {
  const std::string bo105 =
      "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: 1}\n";
  const Scenario d = parse_scenario(bo105, "t.yaml");
  EXPECT_DOUBLE_EQ(d.origin.latitude_deg, 37.618972);
  EXPECT_DOUBLE_EQ(d.origin.longitude_deg, -122.374889);
  EXPECT_DOUBLE_EQ(d.origin.heading_deg, 0);
  EXPECT_DOUBLE_EQ(d.origin.elevation_m, 0);
  const Scenario o = parse_scenario(
      bo105 +
          "flight: {origin: {latitude_deg: 52.3, longitude_deg: 10.5, heading_deg: 90, "
          "elevation_m: 88}}\n",
      "t.yaml");
  EXPECT_DOUBLE_EQ(o.origin.latitude_deg, 52.3);
  EXPECT_DOUBLE_EQ(o.origin.longitude_deg, 10.5);
  EXPECT_DOUBLE_EQ(o.origin.heading_deg, 90);
  EXPECT_DOUBLE_EQ(o.origin.elevation_m, 88);
  EXPECT_EQ(error_of(bo105 + "flight: {origin: {latitude_deg: 89}}\n"),
            "t.yaml: flight.origin.latitude_deg: value 89 is out of range; allowed [-85, 85]");
  EXPECT_NE(error_of(bo105 + "flight: {origin: {lat: 1}}\n").find("flight.origin.lat"),
            std::string::npos);
}

TEST(Scenario, UnknownKeyAndChoiceListed) {
  std::string t = std::string(kGood) + "colour: red\n";
  EXPECT_NE(error_of(t).find("t.yaml: colour: unknown key"), std::string::npos);
  t = kGood;
  t.replace(t.find("duration_s: 1.0"), 15, "duration_s: 1.0, pacing: warp");
  EXPECT_NE(error_of(t).find("run.pacing: 'warp' is not allowed; one of: as_fast_as_possible, "
                             "real_time, factor"),
            std::string::npos);
}

// Found by fuzz_scenario (tests/fuzz/regressions/scenario/complex-key.yaml): a YAML complex key
// ("? key") made yaml-cpp throw past our validation and end the process.
TEST(Scenario, ComplexKeyRefusedNotThrownThrough) {
  const std::string t = std::string(kGood) + "? [a, b]\n: 1\n";
  EXPECT_NE(error_of(t).find("keys must be plain names"), std::string::npos) << error_of(t);
}

TEST(Scenario, HelicopterKeysRefusedForVerificationSystem) {
  EXPECT_EQ(error_of(std::string(kGood) + "trim: {type: free_flight}\n"),
            "t.yaml: trim: not used by system verification_two_mass (only by bo105)");
}

TEST(Scenario, SyntaxErrorNamesLine) {
  EXPECT_NE(error_of("system: [unclosed\nrun: {").find("t.yaml: line"), std::string::npos);
}

TEST(Scenario, MissingSectionNamed) {
  EXPECT_EQ(error_of("system: verification_two_mass\n"),
            "t.yaml: run: missing (a map is required)");
}

TEST(Scenario, MissingFileNamed) {
  try {
    load_scenario_file("/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.yaml: (file): cannot be opened for reading");
  }
}

TEST(TwoMass, ModelSectionValidated) {
  std::string t = kGood;
  t.replace(t.find("mass2_kg: 2"), 11, "mass2_kg: 0");
  const Scenario s = parse_scenario(t, "t.yaml");
  try {
    parse_two_mass(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "t.yaml: verification.mass2_kg: value 0 is out of range; allowed [0.001, 1e6]");
  }
}

}  // namespace
}  // namespace heliflex

#include "heliflex/models.hpp"
#include "heliflex/rotor/rotor_role.hpp"

namespace heliflex {
namespace {

std::string rotor_error_of(const std::string& fidelity) {
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: 0.1}\n"
      "fidelity: " +
          fidelity + "\n",
      "b.yaml");
  try {
    make_rotor_model(s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// fidelity.wake_distortion and wake_curvature_kr reach the rotor model.
TEST(Bo105Scenario, WakeCurvatureReachesTheRotor) {
  auto scenario = [](const std::string& fidelity) {
    return parse_scenario(
        "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: "
        "0.1}\nfidelity: " +
            fidelity + "\n",
        "b.yaml");
  };
  const Scenario fixed = scenario("{wake_distortion: curvature, wake_curvature_kr: 0.5}");
  EXPECT_TRUE(rotor_fidelity(fixed).wake_curvature);
  EXPECT_EQ(rotor_fidelity(fixed).wake_curvature_kr, 0.5);
  auto model = make_rotor_model(fixed);
  ASSERT_NE(dynamic_cast<rotor::RotorRole&>(*model).wake_curvature(), nullptr);
  const Scenario scheduled = scenario("{wake_distortion: curvature, inflow_states: 15}");
  EXPECT_TRUE(std::isnan(rotor_fidelity(scheduled).wake_curvature_kr));
  model = make_rotor_model(scheduled);
  ASSERT_NE(dynamic_cast<rotor::RotorRole&>(*model).wake_curvature(), nullptr);
  model = make_rotor_model(scenario("{wake_distortion: none}"));
  EXPECT_EQ(dynamic_cast<rotor::RotorRole&>(*model).wake_curvature(), nullptr);
}

// Wind-tunnel trim targets are required and range-checked.
TEST(Bo105Scenario, WindTunnelTrimValidated) {
  const std::string base =
      "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: 0.2}\n";
  auto err = [&](const std::string& trim) {
    try {
      parse_scenario(base + trim, "w.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(err("trim: {type: wind_tunnel, advance_ratio: 0.2, shaft_angle_deg: 4, "
                "thrust_coefficient: 0.005}\n"),
            "");
  EXPECT_NE(err("trim: {type: wind_tunnel, advance_ratio: 0.2, shaft_angle_deg: 4}\n")
                .find("trim.thrust_coefficient: missing"),
            std::string::npos);
  EXPECT_NE(err("trim: {type: wind_tunnel, advance_ratio: 0.9, shaft_angle_deg: 4, "
                "thrust_coefficient: 0.005}\n")
                .find("trim.advance_ratio: value 0.9 is out of range; allowed [0, 0.5]"),
            std::string::npos);
  EXPECT_NE(err("trim: {type: free_flight, advance_ratio: 0.2}\n").find("unknown key"),
            std::string::npos);
}

// Options of the Bo 105 system that this build does not have are refused by name, never
// replaced silently; the ones it has are accepted.
TEST(Bo105Scenario, FidelityOptionsValidated) {
  EXPECT_EQ(rotor_error_of("{modes_per_dof: 3, elements: 10, elastic_rates: backward_difference, "
                           "element_spacing: cosine, blade_load_stations: [0.2, 0.5]}"),
            "");
  EXPECT_EQ(rotor_error_of("{inflow_states: 33}"), "");
  EXPECT_EQ(rotor_error_of("{inflow_states: 34}"),
            "b.yaml: fidelity.inflow_states: '34' is not allowed; one of: uniform, 15, 33, 47, 62, "
            "96, custom");
  EXPECT_EQ(rotor_error_of("{inflow_states: custom, inflow_harmonics: 2, inflow_radial_power: 1}"),
            "b.yaml: fidelity.inflow_radial_power: must be at least inflow_harmonics (2)");
  EXPECT_EQ(rotor_error_of("{unsteady_aero: true}"), "");
  EXPECT_EQ(rotor_error_of("{unsteady_aero: 3}"),
            "b.yaml: fidelity.unsteady_aero: must be true or false");
  EXPECT_EQ(rotor_error_of("{wake_distortion: curvature}"), "");
  EXPECT_EQ(rotor_error_of("{wake_distortion: curvature, wake_curvature_kr: 1.0}"), "");
  EXPECT_EQ(rotor_error_of("{wake_distortion: true}"),
            "b.yaml: fidelity.wake_distortion: 'true' is not allowed; one of: none, curvature");
  EXPECT_EQ(rotor_error_of("{wake_distortion: curvature, wake_curvature_kr: 4}"),
            "b.yaml: fidelity.wake_curvature_kr: value 4 is out of range; allowed [0, 3]");
  EXPECT_EQ(rotor_error_of("{wake_curvature_kr: 1.0}"),
            "b.yaml: fidelity.wake_curvature_kr: only with wake_distortion: curvature");
  EXPECT_EQ(rotor_error_of("{modes_per_dof: 40}"),
            "b.yaml: fidelity.modes_per_dof: value 40 is out of range; allowed [1, 12]");
  EXPECT_EQ(rotor_error_of("{blade_load_stations: [1.5]}"),
            "b.yaml: fidelity.blade_load_stations[0]: value 1.5 is out of range; allowed [0, 1]");
  EXPECT_NE(rotor_error_of("{blade_load_stations: [0.5, 0.01]}")
                .find("b.yaml: fidelity.blade_load_stations[1]: value 0.01 is not outside the "
                      "blade's root offset; allowed (0.075, 1]"),
            std::string::npos);
}

// The air comes from the scenario's flight: ISA at the altitude, ISA + dT, or a given density;
// bad values are refused by key and range; the aircraft file carries no air.
TEST(Bo105Scenario, AtmosphereFromTheFlight) {
  const auto scenario = [](const std::string& flight) {
    return parse_scenario(
        "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: 0.1}\nflight: " +
            flight + "\n",
        "a.yaml");
  };
  const Atmosphere isa1000 = isa(1000.0), hot = isa(1000.0, 20.0), sl = isa(0.0);
  const Scenario s1 = scenario("{speed_kt: 0, altitude_m: 1000}");
  EXPECT_DOUBLE_EQ(rotor_installation(s1).air_density, isa1000.density_kg_m3);
  EXPECT_DOUBLE_EQ(rotor_installation(s1).speed_of_sound, isa1000.speed_of_sound_m_s);
  EXPECT_DOUBLE_EQ(airframe_params(s1).air_density, isa1000.density_kg_m3);
  const Scenario s2 = scenario("{altitude_m: 1000, isa_temperature_offset_k: 20}");
  EXPECT_DOUBLE_EQ(airframe_params(s2).air_density, hot.density_kg_m3);
  EXPECT_DOUBLE_EQ(rotor_installation(s2).speed_of_sound, hot.speed_of_sound_m_s);
  const Scenario s3 = scenario("{air_density_kg_m3: 1.0}");
  EXPECT_DOUBLE_EQ(rotor_installation(s3).air_density, 1.0);
  EXPECT_DOUBLE_EQ(airframe_params(s3).air_density, 1.0);
  EXPECT_DOUBLE_EQ(rotor_installation(s3).speed_of_sound, sl.speed_of_sound_m_s);
  const auto error = [&](const std::string& flight) {
    try {
      flight_atmosphere(scenario(flight));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("{isa_temperature_offset_k: 80}"),
            "a.yaml: flight.isa_temperature_offset_k: value 80 is out of range; allowed [-50, 50]");
  EXPECT_EQ(error("{air_density_kg_m3: 0}"),
            "a.yaml: flight.air_density_kg_m3: value 0 is out of range; allowed [0.1, 2]");
  std::ifstream in(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/aircraft/bo105.yaml");
  std::stringstream text_in;
  text_in << in.rdbuf();
  std::string text = text_in.str();
  text.replace(text.find("airframe:\n"), 10, "airframe:\n  air_density_kg_m3: 1.1\n");
  try {
    airframe::parse_aircraft(text, "x.yaml");
    ADD_FAILURE() << "an aircraft file with air_density_kg_m3 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml: airframe.air_density_kg_m3: the air belongs to "
                                         "the flight, not the aircraft"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace heliflex
