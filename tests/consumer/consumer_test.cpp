// What a user's project does with an installed heliflex: step the rotor model in its own
// program, and test a distributed run with the run fixture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "heliflex/data_dir.hpp"
#include "heliflex/models.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/testing/run.hpp"

namespace {

std::filesystem::path prefix() {
  return std::getenv("HELIFLEX_PREFIX");
}

// The Bo 105 rotor stepped in this process: its aircraft, blade and aerofoil files come from the
// installed tree, found from the installed library.
TEST(Consumer, StepsTheBo105RotorFromTheInstalledData) {
  EXPECT_EQ(std::filesystem::canonical(heliflex::data_root()),
            std::filesystem::canonical(prefix() / "share" / "heliflex"));
  const heliflex::Scenario s = heliflex::parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 0}\n"
      "fidelity: {modes_per_dof: 3, elements: 10}\nrun: {dt_s: 0.002, duration_s: 0.4}\n"
      "controls: {trim: {theta0_deg: 8}}\n",
      "consumer.yaml");
  auto controls = heliflex::make_controls_model(s);
  auto rotor = heliflex::make_rotor_model(s);
  auto airframe = heliflex::make_airframe_model(s);
  heliflex::RotorOutput out = rotor->make_output();
  const heliflex::AirframeSample held = airframe->initial_state(0.0);
  for (long long k = 0; k < s.n_steps; ++k) {
    const double t = static_cast<double>(k) * s.dt_s;
    rotor->step(controls->inputs(k, t), held, k, t, s.dt_s, out);
  }
  // Thrust of the Bo 105 rotor at 8 deg collective in hover, near its weight (about 22 kN).
  EXPECT_TRUE(std::isfinite(out.loads.thrust));
  EXPECT_GT(out.loads.thrust, 10e3);
  EXPECT_LT(out.loads.thrust, 50e3);
  EXPECT_GT(out.loads.power, 0.0);
}

// heliflex's run fixture against the installed programs: the two-mass verification system,
// distributed on a domain of its own, ends ok and equals heliflex-sim byte for byte.
TEST(Consumer, RunFixtureRunsADistributedScenario) {
  const auto dir = std::filesystem::path(std::getenv("HELIFLEX_TEST_DIR"));
  const auto scenario = dir / "two-mass.yaml";
  std::ofstream(scenario)
      << "system: verification_two_mass\nrun: {dt_s: 0.001, duration_s: 0.2, window_steps: 8}\n"
         "deadlines: {discovery_s: 20, configure_s: 20}\n"
         "verification: {mass1_kg: 1.0, mass2_kg: 2.0, stiffness_n_m: 400.0, x2_m: 0.05}\n"
         "controls: {inputs: [{control: aux0, shape: step, start_s: 0.0, amplitude: 10.0}]}\n";
  heliflex::testing::Run run({.scenario = scenario,
                              .out = dir / "run",
                              .domain = std::atoi(std::getenv("HELIFLEX_TEST_DOMAIN")),
                              .deadline_s = 60});
  ASSERT_TRUE(run.wait()) << run.log("supervisor");
  EXPECT_EQ(run.report().status, "ok") << run.report().error;
  const auto sim = heliflex::testing::sim(scenario, dir / "sim");
  ASSERT_EQ(sim.exit_code, 0);
  EXPECT_EQ(sim.report().status, "ok");
  for (const char* f : {"controls.csv", "airframe_state.csv", "rotor_loads.csv"}) {
    EXPECT_FALSE(run.csv(f).empty()) << f;
    EXPECT_EQ(run.csv(f), sim.csv(f)) << f;
  }
}

}  // namespace
