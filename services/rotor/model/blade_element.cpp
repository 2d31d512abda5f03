#include "heliflex/rotor/blade_element.hpp"

#include <cmath>
#include <stdexcept>

namespace heliflex::rotor {

SectionFlow section_flow(const Vec3& u_b, const Vec3& air_b, double a) {
  const Vec3 w = air_b - u_b;  // air relative to the section, b frame
  SectionFlow f;
  f.speed = std::hypot(w.y(), w.z());
  // Flow toward +y_b (leading to trailing edge) with a component from below (-z_b, since z_b
  // points down) has a positive angle of attack.
  f.alpha = std::atan2(-w.z(), w.y());
  f.mach = f.speed / a;
  return f;
}

QuasiSteadyAerodynamics::QuasiSteadyAerodynamics(std::shared_ptr<const AirfoilTable> table,
                                                 double rho, double a)
    : table_(std::move(table)), rho_(rho), a_(a) {}

namespace {
// The section's flow (the air moving with the induced velocity, against the element's own
// velocity, in b) and the direction of that flow in the b y-z plane.
struct ElementFlow {
  SectionFlow f;
  double dy = 0, dz = 0;
  Vec3 air_b = Vec3::Zero(), w = Vec3::Zero();  // induced velocity, relative flow (b)
};
ElementFlow element_flow(const AeroElementInput& in, const InducedVelocity* inflow, double a) {
  const Vec3 air_o = inflow ? inflow->at(in.blade, in.element, in.r_m, in.azimuth) : Vec3::Zero();
  const Vec3 air_b = in.T_b * air_o;
  const Vec3 w = air_b - in.velocity_b;
  ElementFlow ef;
  ef.air_b = air_b;
  ef.w = w;
  ef.f = section_flow(in.velocity_b, air_b, a);
  if (ef.f.speed >= 1e-6) ef.dy = w.y() / ef.f.speed, ef.dz = w.z() / ef.f.speed;
  return ef;
}
// Lift normal to the flow (up, -z_b, for positive alpha), drag along it, moment about x_b.
void section_loads(const ElementFlow& ef, double rho, double chord, double cl, double cd, double cm,
                   Vec3& force_b, Vec3& moment_b) {
  force_b.setZero();
  moment_b.setZero();
  if (ef.f.speed < 1e-6) return;  // no flow, no load (no singularity at rest)
  const double q = 0.5 * rho * ef.f.speed * ef.f.speed * chord;
  force_b.y() = q * (cl * ef.dz + cd * ef.dy);
  force_b.z() = q * (-cl * ef.dy + cd * ef.dz);
  moment_b.x() = q * chord * cm;
}
// The element's share of the power split (Aerodynamics::AeroPower); force_b has no radial part.
void add_power(const ElementFlow& ef, const Vec3& force_b, double width_m, AeroPower& p) {
  p.induced -= force_b.dot(ef.air_b) * width_m;
  p.profile += (force_b.y() * ef.w.y() + force_b.z() * ef.w.z()) * width_m;
}
}  // namespace

void QuasiSteadyAerodynamics::element_loads(const AeroElementInput& in, Vec3& force_b,
                                            Vec3& moment_b) {
  const ElementFlow ef = element_flow(in, inflow_, a_);
  const SectionFlow& f = ef.f;
  const SectionTableValues v = table_->at(f.alpha, f.mach);
  section_loads(ef, rho_, in.chord_m, v.cl, v.cd, v.cm, force_b, moment_b);
  add_power(ef, force_b, in.width_m, power_);
}

UnsteadyAerodynamics::UnsteadyAerodynamics(std::shared_ptr<const AirfoilTable> table, double rho,
                                           double a, int blades, int elements, double dt,
                                           LeishmanBeddoesConstants k)
    : lb_(std::move(table), k),
      rho_(rho),
      a_(a),
      dt_(dt),
      elements_(elements),
      state_(static_cast<std::size_t>(blades * elements)) {}

void UnsteadyAerodynamics::element_loads(const AeroElementInput& in, Vec3& force_b,
                                         Vec3& moment_b) {
  const ElementFlow ef = element_flow(in, inflow_, a_);
  const SectionFlow& f = ef.f;
  SectionInput si;
  si.alpha = f.alpha;
  si.q = f.speed > 1e-3 ? in.pitch_rate * in.chord_m / f.speed : 0.0;
  si.speed = f.speed;
  si.mach = f.mach;
  si.chord = in.chord_m;
  si.speed_of_sound = a_;
  si.dt = dt_;
  // The state advances even at rest (every lag holds there), so it stays in step.
  const SectionCoefficients c =
      lb_.step(si, state_[static_cast<std::size_t>(in.blade * elements_ + in.element)]);
  section_loads(ef, rho_, in.chord_m, c.cl, c.cd, c.cm, force_b, moment_b);
  add_power(ef, force_b, in.width_m, power_);
}

void UnsteadyAerodynamics::set_state(const std::vector<LeishmanBeddoesState>& s) {
  if (s.size() != state_.size())
    throw std::invalid_argument("UnsteadyAerodynamics::set_state: another number of elements");
  state_ = s;
}

}  // namespace heliflex::rotor
