// Lockstep verification system: two point masses joined by a linear spring, split across the
// rotor role (mass 2) and the airframe role (mass 1), driven by an external force on mass 1
// from the controls role (aux0, N). It is not helicopter physics: it exists so that the DDS
// lockstep, the in-process harness and a networked deployment can be checked against a system
// whose exact solution is known (two_mass_exact). Scenario: `system: verification_two_mass`.
//
// Coupling (the same Gauss-Seidel order as the helicopter, roles.hpp): at step k the rotor role
// computes the spring force f_k = k (x2 - x1) on mass 1 from airframe(k), advances mass 2 with
// -f_k held; the airframe role advances mass 1 with f_k + F_k held. Each mass integrates its held
// acceleration exactly over the step, so the coupled scheme converges at first order in dt.
#pragma once

#include <array>

#include "heliflex/roles.hpp"

namespace heliflex {

struct TwoMassParams {
  double mass1_kg = 1.0;                                // airframe role
  double mass2_kg = 1.0;                                // rotor role
  double stiffness_n_m = 100;                           // spring
  double x1_m = 0, v1_m_s = 0, x2_m = 0.1, v2_m_s = 0;  // initial state
};

TwoMassParams parse_two_mass(const Scenario& s);

// Exact continuous solution for a constant force F on mass 1 from t = 0: {x1, v1, x2, v2}.
std::array<double, 4> two_mass_exact(const TwoMassParams& p, double force_n, double t);

std::unique_ptr<RotorModel> make_two_mass_rotor(const TwoMassParams& p);
std::unique_ptr<AirframeModel> make_two_mass_airframe(const TwoMassParams& p);

}  // namespace heliflex
