// Quasi-steady blade-element aerodynamics in the element frame b (x radial, y to the trailing
// edge, z down): the flow relative to the element (its absolute velocity, Eq. 36, against the
// air moving with the induced velocity) gives the angle of attack and Mach number in the b
// y-z plane; lift, drag and moment coefficients come from the C81 table. Lift acts normal to
// the in-plane flow, drag along it, the moment about the elastic axis (taken at the quarter
// chord), positive nose up. Radial flow is ignored (no yawed-flow correction); no tip-loss
// factor (the dynamic inflow model carries the wake). This is the table-driven quasi-steady
// option of the paper's aerodynamics; Leishman-Beddoes unsteady aerodynamics will use the same
// interface.
#pragma once

#include <memory>
#include <vector>

#include "heliflex/rotor/airfoil_table.hpp"
#include "heliflex/rotor/elastic_rotor.hpp"
#include "heliflex/rotor/leishman_beddoes.hpp"

namespace heliflex::rotor {

struct SectionFlow {
  double alpha = 0;  // rad, angle of attack (positive: flow from below the chord)
  double mach = 0;
  double speed = 0;  // m/s, in the y-z plane of b
};
// Flow seen by a section whose velocity in b is u_b with the air moving at air_b (both in b).
SectionFlow section_flow(const Vec3& u_b, const Vec3& air_b, double speed_of_sound);

// Induced velocity field that the aerodynamics sees, in O (m/s), at an element.
class InducedVelocity {
 public:
  virtual ~InducedVelocity() = default;
  // element: the rotor's element index at r_m (models that tabulate per element use it), or -1.
  virtual Vec3 at(int blade, int element, double r_m, double azimuth) const = 0;
};

class QuasiSteadyAerodynamics final : public Aerodynamics {
 public:
  QuasiSteadyAerodynamics(std::shared_ptr<const AirfoilTable> table, double air_density,
                          double speed_of_sound);
  void set_inflow(const InducedVelocity* inflow) { inflow_ = inflow; }
  void element_loads(const AeroElementInput& in, Vec3& force_b, Vec3& moment_b) override;

 private:
  std::shared_ptr<const AirfoilTable> table_;
  double rho_, a_;
  const InducedVelocity* inflow_ = nullptr;
};

// Leishman-Beddoes unsteady aerodynamics (leishman_beddoes.hpp) at every element, with the same
// section flow and load axes as the quasi-steady model; one model state per blade and element,
// advanced once per rotor step (element_loads is called once per element and step). The
// section's pitch rate (cyclic and elastic torsion) gives the nondimensional rate q = theta_dot
// c / V; plunge and inflow changes enter through the angle of attack itself.
class UnsteadyAerodynamics final : public Aerodynamics {
 public:
  UnsteadyAerodynamics(std::shared_ptr<const AirfoilTable> table, double air_density,
                       double speed_of_sound, int blades, int elements, double dt,
                       LeishmanBeddoesConstants k = {});
  void set_inflow(const InducedVelocity* inflow) { inflow_ = inflow; }
  void element_loads(const AeroElementInput& in, Vec3& force_b, Vec3& moment_b) override;
  const LeishmanBeddoes& model() const { return lb_; }
  // Every element's state, blade-major (the power split is taken every step: not state).
  const std::vector<LeishmanBeddoesState>& state() const { return state_; }
  void set_state(const std::vector<LeishmanBeddoesState>& s);  // std::invalid_argument if resized

 private:
  LeishmanBeddoes lb_;
  double rho_, a_, dt_;
  int elements_;
  std::vector<LeishmanBeddoesState> state_;  // blade-major, allocated once
  const InducedVelocity* inflow_ = nullptr;
};

}  // namespace heliflex::rotor
