// "No heap allocation inside a time step": counts calls of the global operator new while the
// Bo 105 rotor role (elastic rotor, blade-element aerodynamics, uniform inflow with wake
// curvature, blade loads) and
// the airframe role step, after the first steps have sized every buffer. Its own executable,
// because it replaces the global allocation functions.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "heliflex/models.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace heliflex {
namespace {

TEST(NoAllocation, RotorAndAirframeStepsAllocateNothing) {
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 40, altitude_m: 100}\n"
      "fidelity: {modes_per_dof: 6, elements: 20, wake_distortion: curvature}\nrun: {dt_s: 0.002, "
      "duration_s: 1}\n"
      "controls: {trim: {theta0_deg: 8, theta1s_deg: -2, theta0tr_deg: 6}}\n",
      "alloc.yaml");
  auto controls = make_controls_model(s);
  auto rotor = make_rotor_model(s);
  auto airframe = make_airframe_model(s);
  RotorOutput out = rotor->make_output();
  AirframeSample af = airframe->initial_state(0);
  auto step = [&](std::int64_t k) {
    const double t = k * s.dt_s;
    const ControlSample c = controls->inputs(k, t);
    rotor->step(c, af, k, t, s.dt_s, out);
    af = airframe->step(c, out.loads, k, t, s.dt_s);
  };
  for (std::int64_t k = 0; k < 5; ++k) step(k);
  {
    const long c0 = g_allocations.load();
    auto* probe = new std::vector<double>(16);  // the counter does see allocations
    delete probe;
    ASSERT_GT(g_allocations.load(), c0);
  }
  const long before = g_allocations.load();
  for (std::int64_t k = 5; k < 105; ++k) step(k);
  EXPECT_EQ(g_allocations.load() - before, 0) << "allocations in 100 steps";
}

}  // namespace
}  // namespace heliflex
