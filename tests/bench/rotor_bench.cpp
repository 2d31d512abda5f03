// Computational time ratio (compute time / simulated time, the paper's Fig. 10 measure) of the
// elastic rotor with a fixed aerodynamic forcing (a uniform lift per unit length on every
// element, in place of the aerodynamics issue's models): Bo 105 blade, 4 blades, dt = 2 ms,
// 1, 3 and 6 modes per DOF, 20 and 40 elements; then the same rotor at 80 kt with the C81
// table aerodynamics and uniform inflow, quasi-steady vs Leishman-Beddoes, and the cost of one
// Leishman-Beddoes section step; the cost of the two-way hub coupling. Prints tables.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "heliflex/rotor/blade_element.hpp"
#include "heliflex/rotor/elastic_rotor.hpp"
#include "heliflex/rotor/leishman_beddoes.hpp"
#include "heliflex/rotor/peters_he.hpp"
#include "heliflex/rotor/uniform_inflow.hpp"
#include "heliflex/rotor/wake_curvature.hpp"

using namespace heliflex::rotor;

namespace {
// Seconds for `steps` calls of step(i) after `warm` untimed ones (i counts on from 0).
template <class Step>
double time_steps(int warm, int steps, Step&& step) {
  for (int i = 0; i < warm; ++i) step(i);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = warm; i < warm + steps; ++i) step(i);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class FixedForcing final : public Aerodynamics {
 public:
  void element_loads(const AeroElementInput&, Vec3& f, Vec3& m) override {
    f = Vec3(0, 0, -1100.0);  // N/m along -z_b (lift up): about the Bo 105's 2.2 t over 4 blades
    m.setZero();
  }
};
}  // namespace

int main() {
  const BladeDefinition b =
      load_blade_file(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/aircraft/bo105-blade.yaml");
  std::printf("elastic rotor, Bo 105 blade, 4 blades, dt = 2 ms, fixed aerodynamic forcing\n");
  std::printf("| modes per DOF | elements | us per step | CTR |\n|---|---|---|---|\n");
  for (int modes : {1, 3, 6})
    for (int elements : {20, 40}) {
      RotorConfig c;
      c.modes = modes;
      c.elements = elements;
      c.modal_damping = 0.02;
      ElasticRotor rotor(b, c);
      FixedForcing aero;
      RotorOutputs out;
      RotorInputs in;
      in.theta0 = 0.15;
      const int steps = 2000;  // 4 s simulated
      const double s = time_steps(50, steps, [&](int k) { rotor.step(k * c.dt, in, aero, out); });
      std::printf("| %d | %d | %.1f | %.4f |\n", modes, elements, 1e6 * s / steps,
                  s / (steps * c.dt));
    }
  std::printf("\nBo 105 rotor at 80 kt (mu 0.19), C81 tables, uniform inflow, dt = 2 ms\n");
  std::printf(
      "| aerodynamics | modes per DOF | elements | us per step | CTR |\n|---|---|---|---|---|\n");
  auto table = std::make_shared<AirfoilTable>(
      load_c81(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/airfoils/naca23012-hart2.c81"));
  for (int unsteady = 0; unsteady < 2; ++unsteady)
    for (int modes : {3, 6})
      for (int elements : {20, 40}) {
        RotorConfig c;
        c.modes = modes;
        c.elements = elements;
        c.modal_damping = 0.05;
        ElasticRotor rotor(b, c);
        UniformInflow inflow(b.radius, c.omega, 1.225);
        QuasiSteadyAerodynamics qs(table, 1.225, 340.3);
        UnsteadyAerodynamics lb(table, 1.225, 340.3, c.blades, c.elements, c.dt,
                                on_rotor_constants());
        qs.set_inflow(&inflow);
        lb.set_inflow(&inflow);
        Aerodynamics& aero = unsteady ? static_cast<Aerodynamics&>(lb) : qs;
        RotorOutputs out;
        RotorInputs in;
        in.theta0 = 4.8 * 0.01745;
        in.theta1s = -1.26 * 0.01745;
        in.hub.velocity_o = Vec3(41.15, 0, -1.2);
        const int steps = 2000;
        const double s = time_steps(200, steps, [&](int i) {
          rotor.step(i * c.dt, in, aero, out);
          inflow.advance(in.hub.velocity_o, out.aero_force_o.z(), c.dt);
        });
        std::printf("| %s | %d | %d | %.1f | %.4f |\n",
                    unsteady ? "Leishman-Beddoes" : "quasi-steady", modes, elements,
                    1e6 * s / steps, s / (steps * c.dt));
      }
  // The two-way hub coupling (RotorConfig::deferred_advance, fidelity.hub_accelerations): the
  // forcing's gradient with respect to the hub accelerations assembled in every step and the
  // corrected advance, against the plain step; interleaved, three rounds, the hub accelerating
  // differently every step.
  std::printf(
      "\nHub coupling at 80 kt, quasi-steady, uniform inflow, 20 elements: plain step vs "
      "deferred advance (three interleaved rounds)\n");
  std::printf(
      "| modes per DOF | round | plain us per step | deferred us per step | ratio |\n"
      "|---|---|---|---|---|\n");
  for (int modes : {3, 6})
    for (int round = 1; round <= 3; ++round) {
      double us[2];
      for (int deferred = 0; deferred < 2; ++deferred) {
        RotorConfig c;
        c.modes = modes;
        c.elements = 20;
        c.modal_damping = 0.05;
        c.deferred_advance = deferred == 1;
        ElasticRotor rotor(b, c);
        UniformInflow inflow(b.radius, c.omega, 1.225);
        QuasiSteadyAerodynamics qs(table, 1.225, 340.3);
        qs.set_inflow(&inflow);
        RotorOutputs out;
        RotorInputs in;
        in.theta0 = 4.8 * 0.01745;
        in.theta1s = -1.26 * 0.01745;
        in.hub.velocity_o = Vec3(41.15, 0, -1.2);
        const int steps = 2000;
        const double s = time_steps(200, steps, [&](int i) {
          const Vec3 a(0.1 * std::sin(0.01 * i), 0.0, 0.2 * std::cos(0.01 * i));
          rotor.advance(a, 0.5 * a);
          in.hub.acceleration_o = a;
          in.hub.rates_dot_o = 0.5 * a;
          rotor.step(i * c.dt, in, qs, out);
          inflow.advance(in.hub.velocity_o, out.aero_force_o.z(), c.dt);
        });
        us[deferred] = 1e6 * s / steps;
      }
      std::printf("| %d | %d | %.1f | %.1f | %.3f |\n", modes, round, us[0], us[1], us[1] / us[0]);
    }
  // Peters-He: cost of one inflow step (forcing from 4 x 20 elements, flow parameters,
  // backward-Euler solve) at 80 kt, and the paper's Fig. 10 as a table: rotor CTR with
  // Leishman-Beddoes and Peters-He for flow states x modes x elements.
  std::printf("\nPeters-He inflow step at 80 kt (4 blades x 20 elements of forcing)\n");
  std::printf("| states | us per step |\n|---|---|\n");
  {
    RotorConfig c;
    c.elements = 20;
    ElasticRotor rotor(b, c);
    for (int n : {15, 33, 47, 62, 96}) {
      const auto [m, q] = PetersHeInflow::for_state_count(n);
      PetersHeInflow ph(b.radius, c.omega, 1.225, m, q, rotor.element_radii(),
                        rotor.element_widths(), 4);
      std::vector<double> thrust(80, 1000.0), az(4);
      const int steps = 5000;
      const double s = time_steps(0, steps, [&](int i) {
        for (int k = 0; k < 4; ++k)
          az[static_cast<std::size_t>(k)] = c.omega * i * c.dt + 1.5708 * k;
        ph.advance(Vec3(41.15, 0, -1.2), thrust, az, c.dt);
      });
      std::printf("| %d | %.1f |\n", n, 1e6 * s / steps);
    }
  }
  std::printf(
      "\nFig. 10 as a table: CTR at 80 kt, Leishman-Beddoes, Peters-He, dt = 2 ms, 4 blades "
      "(fastest of 3 blocks of 1000 steps)\n");
  std::printf("| flow states | modes per DOF | elements | CTR |\n|---|---|---|---|\n");
  for (int n : {15, 33, 62, 96})
    for (int modes : {3, 6})
      for (int elements : {10, 20, 30}) {
        RotorConfig c;
        c.modes = modes;
        c.elements = elements;
        c.modal_damping = 0.05;
        ElasticRotor rotor(b, c);
        const auto [m, q] = PetersHeInflow::for_state_count(n);
        PetersHeInflow ph(b.radius, c.omega, 1.225, m, q, rotor.element_radii(),
                          rotor.element_widths(), c.blades);
        UnsteadyAerodynamics lb(table, 1.225, 340.3, c.blades, c.elements, c.dt,
                                on_rotor_constants());
        lb.set_inflow(&ph);
        RotorOutputs out;
        RotorInputs in;
        in.theta0 = 4.9 * 0.01745;
        in.theta1s = -1.2 * 0.01745;
        in.theta1c = 0.3 * 0.01745;
        in.hub.velocity_o = Vec3(41.15, 0, -1.2);
        const int steps = 1000, warm = 200;
        const auto step = [&](int i) {
          rotor.step(i * c.dt, in, lb, out);
          ph.advance(in.hub.velocity_o, out.element_thrust, out.blade_azimuth, c.dt);
        };
        time_steps(warm, 0, step);
        double s = 1e9;  // the fastest of three blocks: the least disturbed by the machine
        for (int block = 0; block < 3; ++block)
          s = std::min(s, time_steps(0, steps, [&](int i) { step(warm + block * steps + i); }));
        std::printf("| %d | %d | %d | %.4f |\n", n, modes, elements, s / (steps * c.dt));
      }
  // Wake curvature: the same rotor near hover (17 kt) pitching and rolling, with and without
  // the curvature on its Peters-He inflow, blocks interleaved (fastest of 3 each).
  std::printf(
      "\nWake curvature: CTR at 17 kt, p 0.2 q 0.1 rad/s, Leishman-Beddoes, 62 states, 6 modes, "
      "20 elements (fastest of 3 interleaved blocks of 1000 steps)\n");
  std::printf("| wake curvature | CTR |\n|---|---|\n");
  {
    double best[2] = {1e9, 1e9};
    for (int block = 0; block < 3; ++block)
      for (int with : {0, 1}) {
        RotorConfig c;
        c.modes = 6;
        c.elements = 20;
        c.modal_damping = 0.05;
        ElasticRotor rotor(b, c);
        PetersHeInflow ph(b.radius, c.omega, 1.225, 8, 10, rotor.element_radii(),
                          rotor.element_widths(), c.blades);
        WakeCurvature wc(ph, b.radius, c.omega, 1.225);
        UnsteadyAerodynamics lb(table, 1.225, 340.3, c.blades, c.elements, c.dt,
                                on_rotor_constants());
        lb.set_inflow(with ? static_cast<const InducedVelocity*>(&wc) : &ph);
        RotorOutputs out;
        RotorInputs in;
        in.theta0 = 6.3 * 0.01745;
        in.hub.velocity_o = Vec3(8.75, 0, 0);
        in.hub.rates_o = Vec3(-0.2, 0.1, 0);
        const auto step = [&](int i) {
          rotor.step(i * c.dt, in, lb, out);
          ph.advance(in.hub.velocity_o, out.element_thrust, out.blade_azimuth, c.dt);
          if (with)
            wc.advance(in.hub.velocity_o, in.hub.rates_o, out.flap.x1c, out.flap.x1s,
                       ph.first_harmonic(), c.dt);
        };
        time_steps(200, 0, step);
        best[with] = std::min(best[with], time_steps(0, 1000, [&](int i) { step(200 + i); }));
      }
    std::printf("| without | %.4f |\n| with | %.4f |\n", best[0] / (1000 * 0.002),
                best[1] / (1000 * 0.002));
  }
  {
    LeishmanBeddoes model(table);
    LeishmanBeddoesState st;
    SectionInput si;
    si.mach = 0.5;
    si.speed = 170;
    si.chord = 0.27;
    si.speed_of_sound = 340.3;
    si.dt = 0.002;
    const int n = 1'000'000;
    double sink = 0;
    const double s = time_steps(0, n, [&](int i) {
      si.alpha = 0.1 + 0.1 * std::sin(0.01 * i);
      sink += model.step(si, st).cn;
    });
    std::printf("\nLeishman-Beddoes section step: %.3f us (checksum %.3f)\n", 1e6 * s / n, sink);
  }
  return 0;
}
