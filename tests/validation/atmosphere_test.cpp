// The ISA troposphere against the U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562, Table I,
// geometric altitude; identical to ICAO Doc 7488 below 11 km). The table gives 5 significant
// figures: temperature within 0.01 K, pressure and density within 0.02 %, speed of sound within
// 0.01 m/s (deploy/README.md "The flight's air").
#include "heliflex/atmosphere.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace heliflex {
namespace {

struct Row {
  double h_m, t_k, p_pa, rho, a_m_s;
};
// U.S. Standard Atmosphere 1976, Table I (geometric altitude).
constexpr Row kTable[] = {
    {0, 288.150, 101325.0, 1.2250, 340.29},     {500, 284.900, 95461.0, 1.1673, 338.37},
    {1000, 281.651, 89876.0, 1.1117, 336.43},   {2000, 275.154, 79501.0, 1.0066, 332.53},
    {3000, 268.659, 70121.0, 0.90925, 328.58},  {5000, 255.676, 54048.0, 0.73643, 320.55},
    {10000, 223.252, 26500.0, 0.41351, 299.53},
};

TEST(Atmosphere, MatchesUsStandardAtmosphere1976) {
  for (const Row& r : kTable) {
    const Atmosphere a = isa(r.h_m);
    EXPECT_NEAR(a.temperature_k, r.t_k, 0.01) << r.h_m;
    EXPECT_NEAR(a.pressure_pa / r.p_pa, 1.0, 2e-4) << r.h_m;
    EXPECT_NEAR(a.density_kg_m3 / r.rho, 1.0, 2e-4) << r.h_m;
    EXPECT_NEAR(a.speed_of_sound_m_s, r.a_m_s, 0.01) << r.h_m;
  }
}

// ISA + dT: the pressure of the standard day at that altitude, the temperature shifted, the
// density from the gas law (so rho ratio = T_isa / (T_isa + dT) exactly).
TEST(Atmosphere, TemperatureOffsetKeepsPressure) {
  const Atmosphere s = isa(1000.0), hot = isa(1000.0, 20.0);
  EXPECT_DOUBLE_EQ(hot.pressure_pa, s.pressure_pa);
  EXPECT_NEAR(hot.temperature_k, s.temperature_k + 20.0, 1e-12);
  EXPECT_NEAR(hot.density_kg_m3 / s.density_kg_m3, s.temperature_k / (s.temperature_k + 20.0),
              1e-14);
}

TEST(Atmosphere, RefusesOutsideTheTroposphere) {
  EXPECT_THROW(isa(-1.0), std::invalid_argument);
  EXPECT_THROW(isa(11001.0), std::invalid_argument);
  EXPECT_THROW(isa(0.0, 150.0), std::invalid_argument);
}

}  // namespace
}  // namespace heliflex
