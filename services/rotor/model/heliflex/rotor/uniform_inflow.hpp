// Uniform dynamic inflow: the (m, n) = (0, 1) state of Peters-He, i.e. the uniform state of
// Pitt & Peters (1981) with apparent mass M = 128 / (75 pi) (Peters & HaQuang 1988):
//   (M / Omega) d(lambda0)/dt + 2 V_T lambda0 = C_T,   V_T = sqrt(mu^2 + (lambda0 + mu_z)^2),
// lambda0 the induced inflow ratio (positive down through the disc), mu the edgewise and mu_z
// the axial (climb) advance ratio of the hub, C_T from the rotor's aerodynamic thrust. In the
// steady state this is momentum theory (hover: lambda0 = sqrt(C_T / 2); Glauert in forward
// flight). It is the lowest-fidelity inflow option; the Peters-He harmonics come with the
// aerodynamics issue.
#pragma once

#include <array>

#include "heliflex/rotor/blade_element.hpp"
#include "heliflex/rotor/wake_curvature.hpp"

namespace heliflex::rotor {

class UniformInflow final : public InducedVelocity {
 public:
  UniformInflow(double radius_m, double omega, double air_density, double lambda0 = 0.05);
  Vec3 at(int, int, double, double) const override { return Vec3(0, 0, -s_.lambda0 * tip_speed_); }
  // Advances over dt with the hub velocity (relative to the air, in O) and the aerodynamic
  // thrust (N, along +z_O) of the step.
  void advance(const Vec3& hub_velocity_o, double thrust_n, double dt);
  double lambda0() const { return s_.lambda0; }
  // For the wake curvature: [lambda0, 0, 0], the skew of the last step (quasi-steady, chi =
  // atan2(mu, lambda0 + mu_z)) and its downstream direction (held below mu = 0.01).
  FirstHarmonicInflow first_harmonic() const;
  double thrust_coefficient(double thrust_n) const;
  double radius() const { return radius_; }  // m

  struct State {
    double lambda0 = 0, mu = 0, mu_z = 0;
    std::array<double, 2> wind{};  // the last in-plane downstream direction
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("lambda0", s.lambda0);
      v("mu", s.mu);
      v("mu_z", s.mu_z);
      v("wind", s.wind);
    }
  };
  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s; }

 private:
  const double radius_, omega_, rho_, tip_speed_;  // parameters
  // lambda0; mu and mu_z of the last step; its last in-plane downstream direction (mu > 0.01)
  State s_;
};

}  // namespace heliflex::rotor
