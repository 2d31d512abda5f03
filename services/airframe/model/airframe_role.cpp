#include "heliflex/airframe/airframe_role.hpp"

#include "heliflex/eigen_arrays.hpp"

namespace heliflex::airframe {
AirframeInputs inputs_from(const heliflex::ControlSample& c, const heliflex::RotorLoadsSample& l) {
  AirframeInputs in;
  in.rotor_force = to_vec3(l.force_fus);
  in.rotor_moment = to_vec3(l.moment_fus);
  in.tail_collective = c.theta0tr;
  std::size_t n = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j)
      in.rotor_modal_inertia(i, j) = in.rotor_modal_inertia(j, i) = l.modal_inertia[n++];
  return in;
}

RigidBodyAirframe::RigidBodyAirframe(AirframeParams params, const AirframeState& initial,
                                     const AirframeInputs& start)
    : p_(std::move(params)), initial_(initial), state_(initial), start_(start) {}

heliflex::AirframeSample RigidBodyAirframe::sample(std::int64_t step, double t,
                                                   const AirframeInputs& in) const {
  heliflex::AirframeSample s;
  s.step = step;
  s.t = t;
  s.position = to_array(state_.position);
  s.velocity = to_array(state_.velocity);
  s.rates = to_array(state_.rates);
  s.quaternion = {state_.attitude.w(), state_.attitude.x(), state_.attitude.y(),
                  state_.attitude.z()};
  s.euler = to_array(euler_angles(state_.attitude));
  const AirframeDerivative d = airframe_derivative(p_, state_, in);
  s.velocity_dot = to_array(d.velocity_dot);
  s.rates_dot = to_array(d.rates_dot);
  return s;
}

heliflex::AirframeSample RigidBodyAirframe::initial_state(double t0) {
  state_ = initial_;
  return sample(0, t0, start_);
}

heliflex::AirframeSample RigidBodyAirframe::step(const heliflex::ControlSample& controls,
                                                 const heliflex::RotorLoadsSample& loads,
                                                 std::int64_t k, double t, double dt) {
  const AirframeInputs in = inputs_from(controls, loads);
  state_ = rk4_step(p_, state_, in, dt);
  return sample(k + 1, t + dt, in);
}

}  // namespace heliflex::airframe
