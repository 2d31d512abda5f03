// Blade definition files: validation errors name the file, the key and the allowed range.
#include <gtest/gtest.h>

#include <cmath>

#include "heliflex/errors.hpp"
#include "heliflex/rotor/blade.hpp"

namespace heliflex::rotor {
namespace {

const char* kBlade = R"(
radius: 4.91
root_offset: 0.1
hub: hingeless
stations:
  - {r: 0.1, mass: 10, ei_flap: 1e4, ei_lag: 1e5, gj: 1e4, polar_inertia: 0.05, chord: 0.27}
  - {r: 1.0, mass: 5, ei_flap: 3e3, ei_lag: 3e4, gj: 6e3, polar_inertia: 0.04, chord: 0.27, twist: -0.1}
)";

std::string error_of(const std::string& text) {
  try {
    parse_blade(text, "b.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(BladeFile, ParsesAndInterpolatesLinearly) {
  const BladeDefinition b = parse_blade(kBlade, "b.yaml");
  EXPECT_EQ(b.stations.size(), 2u);
  EXPECT_TRUE(std::isinf(b.pitch_control_stiffness));
  const BladeStation s = b.at(0.55 * 4.91);
  EXPECT_NEAR(s.mass, 7.5, 1e-12);
  EXPECT_NEAR(s.twist, -0.05, 1e-12);
}

TEST(BladeFile, OutOfRangeNamesStationKey) {
  std::string t = kBlade;
  t.replace(t.find("mass: 5,"), 8, "mass: -5,");
  EXPECT_EQ(error_of(t),
            "b.yaml: stations[1].mass: value -5 is out of range; allowed [1e-6, 100000]");
}

TEST(BladeFile, StationsMustIncreaseAndSpanTheBlade) {
  std::string t = kBlade;
  t.replace(t.find("r: 1.0"), 6, "r: 0.05");
  EXPECT_NE(error_of(t).find("stations[1].r: value 0.05 is out of range; allowed [0.1, 1]"),
            std::string::npos);
  t = kBlade;
  t.replace(t.find("r: 1.0"), 6, "r: 0.9");
  EXPECT_NE(error_of(t).find("b.yaml: stations: with more than one station they must run from"),
            std::string::npos);
}

TEST(BladeFile, SpringsOnlyForSpringHinged) {
  std::string t = std::string(kBlade) + "flap_spring: 1000\n";
  EXPECT_EQ(error_of(t),
            "b.yaml: flap_spring: only allowed with hub: spring_hinged (hub is hingeless)");
  t = kBlade;
  t.replace(t.find("hub: hingeless"), 14, "hub: teetering");
  EXPECT_EQ(error_of(t),
            "b.yaml: hub: 'teetering' is not allowed; one of: hingeless, hinged, spring_hinged");
}

TEST(BladeFile, PitchControlStiffnessInfiniteOrNumber) {
  std::string t = std::string(kBlade) + "pitch_control_stiffness: 5e4\n";
  EXPECT_DOUBLE_EQ(parse_blade(t, "b.yaml").pitch_control_stiffness, 5e4);
  t = std::string(kBlade) + "pitch_control_stiffness: soft\n";
  EXPECT_NE(error_of(t).find("pitch_control_stiffness: 'soft' is not a number"), std::string::npos);
}

}  // namespace
}  // namespace heliflex::rotor
