#include "heliflex/dds/convert.hpp"

#include "heliflex/eigen_arrays.hpp"

namespace heliflex::dds {

void to_idl(const ControlSample& c, const std::string& run_id, heliflex::ControlInputs& m) {
  m.run_id(run_id);
  m.step(c.step);
  m.t(c.t);
  m.theta0(c.theta0);
  m.theta1s(c.theta1s);
  m.theta1c(c.theta1c);
  m.theta0tr(c.theta0tr);
  m.aux(c.aux);
}
void to_idl(const PilotSample& p, const std::string& source, heliflex::PilotInput& m) {
  m.source(source);
  m.sequence_number(p.sequence);
  m.collective(p.collective);
  m.longitudinal(p.longitudinal);
  m.lateral(p.lateral);
  m.pedals(p.pedals);
  m.trim_release(p.trim_release);
  m.scas_on(p.scas_on);
}

void from_idl(const heliflex::PilotInput& m, PilotSample& p) {
  p.sequence = m.sequence_number();
  p.collective = m.collective();
  p.longitudinal = m.longitudinal();
  p.lateral = m.lateral();
  p.pedals = m.pedals();
  p.trim_release = m.trim_release();
  p.scas_on = m.scas_on();
}

void from_idl(const heliflex::ControlInputs& m, ControlSample& c) {
  c.step = m.step();
  c.t = m.t();
  c.theta0 = m.theta0();
  c.theta1s = m.theta1s();
  c.theta1c = m.theta1c();
  c.theta0tr = m.theta0tr();
  c.aux = m.aux();
}

void to_idl(const AirframeSample& a, const std::string& run_id, heliflex::AirframeState& m) {
  m.run_id(run_id);
  m.step(a.step);
  m.t(a.t);
  m.position(a.position);
  m.velocity(a.velocity);
  m.rates(a.rates);
  m.quaternion(a.quaternion);
  m.euler(a.euler);
  m.velocity_dot(a.velocity_dot);
  m.rates_dot(a.rates_dot);
}
void from_idl(const heliflex::AirframeState& m, AirframeSample& a) {
  a.step = m.step();
  a.t = m.t();
  a.position = m.position();
  a.velocity = m.velocity();
  a.rates = m.rates();
  a.quaternion = m.quaternion();
  a.euler = m.euler();
  a.velocity_dot = m.velocity_dot();
  a.rates_dot = m.rates_dot();
}

void to_idl(const RotorLoadsSample& l, const std::string& run_id, heliflex::RotorLoads& m) {
  m.run_id(run_id);
  m.step(l.step);
  m.t(l.t);
  m.force_fus(l.force_fus);
  m.moment_fus(l.moment_fus);
  m.force_hub_o(l.force_hub_o);
  m.moment_hub_o(l.moment_hub_o);
  m.thrust(l.thrust);
  m.torque(l.torque);
  m.power(l.power);
  m.modal_inertia(l.modal_inertia);
}
void from_idl(const heliflex::RotorLoads& m, RotorLoadsSample& l) {
  l.step = m.step();
  l.t = m.t();
  l.force_fus = m.force_fus();
  l.moment_fus = m.moment_fus();
  l.force_hub_o = m.force_hub_o();
  l.moment_hub_o = m.moment_hub_o();
  l.thrust = m.thrust();
  l.torque = m.torque();
  l.power = m.power();
  l.modal_inertia = m.modal_inertia();
}

void to_idl(const RotorStateSample& s, const std::string& run_id, heliflex::RotorState& m) {
  m.run_id(run_id);
  m.step(s.step);
  m.t(s.t);
  m.azimuth(s.azimuth);
  m.omega(s.omega);
  m.multiblade(s.multiblade);
  m.torsion_mbc(s.torsion_mbc);
  m.thrust_coefficient(s.thrust_coefficient);
  m.power(s.power);
  m.inflow_states() = s.inflow_states;
  m.modal_states() = s.modal_states;
}
void from_idl(const heliflex::RotorState& m, RotorStateSample& s) {
  s.step = m.step();
  s.t = m.t();
  s.azimuth = m.azimuth();
  s.omega = m.omega();
  s.multiblade = m.multiblade();
  s.torsion_mbc = m.torsion_mbc();
  s.thrust_coefficient = m.thrust_coefficient();
  s.power = m.power();
  s.inflow_states = m.inflow_states();
  s.modal_states = m.modal_states();
}

void to_idl(const std::vector<BladeLoadsSample>& blades, const std::string& run_id,
            heliflex::BladeLoads& m) {
  m.run_id(run_id);
  if (blades.empty()) {
    m.step(0);
    m.t(0.0);
    m.stations().clear();
  } else {  // copy-assignments into the sample's buffers: no allocation after the first step
    m.step(blades.front().step);
    m.t(blades.front().t);
    m.stations() = blades.front().stations;
  }
  const std::size_t S = m.stations().size();
  m.azimuth().resize(blades.size());
  for (auto* v : {&m.flap_moment(), &m.lag_moment(), &m.torsion_moment()})
    v->resize(blades.size() * S);
  for (std::size_t i = 0; i < blades.size(); ++i) {
    const BladeLoadsSample& b = blades[i];
    m.azimuth()[i] = b.azimuth;
    for (std::size_t s = 0; s < S; ++s) {
      m.flap_moment()[i * S + s] = b.flap_moment[s];
      m.lag_moment()[i * S + s] = b.lag_moment[s];
      m.torsion_moment()[i * S + s] = b.torsion_moment[s];
    }
  }
}

void from_idl(const heliflex::BladeLoads& m, std::vector<BladeLoadsSample>& blades) {
  const std::size_t nb = m.azimuth().size(), S = m.stations().size();
  const bool consistent = m.flap_moment().size() == nb * S && m.lag_moment().size() == nb * S &&
                          m.torsion_moment().size() == nb * S;
  blades.resize(consistent ? nb : 0);
  for (std::size_t i = 0; i < blades.size(); ++i) {
    BladeLoadsSample& b = blades[i];
    b.step = m.step();
    b.t = m.t();
    b.blade = static_cast<int>(i) + 1;
    b.azimuth = m.azimuth()[i];
    b.stations = m.stations();
    b.flap_moment.assign(m.flap_moment().begin() + static_cast<std::ptrdiff_t>(i * S),
                         m.flap_moment().begin() + static_cast<std::ptrdiff_t>((i + 1) * S));
    b.lag_moment.assign(m.lag_moment().begin() + static_cast<std::ptrdiff_t>(i * S),
                        m.lag_moment().begin() + static_cast<std::ptrdiff_t>((i + 1) * S));
    b.torsion_moment.assign(m.torsion_moment().begin() + static_cast<std::ptrdiff_t>(i * S),
                            m.torsion_moment().begin() + static_cast<std::ptrdiff_t>((i + 1) * S));
  }
}

const char* state_name(heliflex::ServiceState s) {
  switch (s) {
    case heliflex::SERVICE_STARTING:
      return "STARTING";
    case heliflex::SERVICE_CONFIGURING:
      return "CONFIGURING";
    case heliflex::SERVICE_READY:
      return "READY";
    case heliflex::SERVICE_RUNNING:
      return "RUNNING";
    case heliflex::SERVICE_DONE:
      return "DONE";
    case heliflex::SERVICE_ERROR:
      return "ERROR";
  }
  return "?";
}

void to_idl(const TrimPointSpec& p, const std::string& run_id, long long eval_id,
            heliflex::TrimPoint& m) {
  m.run_id(run_id);
  m.eval_id(eval_id);
  m.controls() = p.controls;
  m.velocity() = to_array(p.velocity);
  m.rates() = to_array(p.rates);
  m.euler() = {p.roll, p.pitch, 0.0};
  m.start_from(p.start_from);
}

TrimPointSpec from_idl(const heliflex::TrimPoint& m) {
  TrimPointSpec p;
  p.controls = m.controls();
  p.velocity = to_vec3(m.velocity());
  p.rates = to_vec3(m.rates());
  p.roll = m.euler()[0];
  p.pitch = m.euler()[1];
  p.start_from = m.start_from();
  return p;
}

namespace {
// What both services' TrimEvaluation carry: the evaluation, who answers, loads in fus axes.
void evaluation_header(const std::string& run_id, long long eval_id, const char* service,
                       const Eigen::Vector3d& force, const Eigen::Vector3d& moment,
                       heliflex::TrimEvaluation& m) {
  m = heliflex::TrimEvaluation{};
  m.run_id(run_id);
  m.eval_id(eval_id);
  m.service(service);
  m.force_fus() = to_array(force);
  m.moment_fus() = to_array(moment);
}
}  // namespace

void to_idl(const RotorHeld& r, const std::string& run_id, long long eval_id,
            heliflex::TrimEvaluation& m) {
  evaluation_header(run_id, eval_id, "rotor", r.force, r.moment, m);
  m.multiblade() = r.multiblade;
  m.hub_force_o() = to_array(r.hub_force_o);
  m.hub_moment_o() = to_array(r.hub_moment_o);
  m.power(r.power);
  m.induced_power(r.induced_power);
  m.profile_power(r.profile_power);
  m.revolutions(r.revolutions);
  m.periodic(r.periodic);
}

void to_idl(const AirframeHeld& a, const std::string& run_id, long long eval_id,
            heliflex::TrimEvaluation& m) {
  evaluation_header(run_id, eval_id, "airframe", a.force, a.moment, m);
  m.power(a.tail_rotor_power);
  m.periodic(true);
  for (int i = 0; i < 6; ++i) {
    m.residual()[static_cast<std::size_t>(i)] = a.residual(i);
    m.acceleration()[static_cast<std::size_t>(i)] = a.acceleration(i);
  }
}

RotorHeld rotor_held_from_idl(const heliflex::TrimEvaluation& m) {
  RotorHeld r;
  r.force = to_vec3(m.force_fus());
  r.moment = to_vec3(m.moment_fus());
  r.multiblade = m.multiblade();
  r.hub_force_o = to_vec3(m.hub_force_o());
  r.hub_moment_o = to_vec3(m.hub_moment_o());
  r.power = m.power();
  r.induced_power = m.induced_power();
  r.profile_power = m.profile_power();
  r.revolutions = m.revolutions();
  r.periodic = m.periodic();
  return r;
}

AirframeHeld airframe_held_from_idl(const heliflex::TrimEvaluation& m) {
  AirframeHeld a;
  a.force = to_vec3(m.force_fus());
  a.moment = to_vec3(m.moment_fus());
  a.tail_rotor_power = m.power();
  for (int i = 0; i < 6; ++i) {
    a.residual(i) = m.residual()[static_cast<std::size_t>(i)];
    a.acceleration(i) = m.acceleration()[static_cast<std::size_t>(i)];
  }
  return a;
}

void to_idl(const TrimSolution& t, const std::string& run_id, heliflex::TrimResult& m) {
  m.run_id(run_id);
  m.converged(t.converged);
  m.iterations(t.iterations);
  m.residual_norm(t.residual_norm);
  m.controls() = t.controls;
  m.euler() = {t.roll, t.pitch, 0.0};
  m.power(t.power_w);
}

TrimSolution from_idl(const heliflex::TrimResult& m) {
  TrimSolution t;
  t.converged = m.converged();
  t.iterations = m.iterations();
  t.residual_norm = m.residual_norm();
  t.controls = m.controls();
  t.roll = m.euler()[0];
  t.pitch = m.euler()[1];
  t.power_w = m.power();
  return t;
}

bool all_finite(const heliflex::TrimPoint& m) {
  return heliflex::all_finite(m.controls()) && heliflex::all_finite(m.velocity()) &&
         heliflex::all_finite(m.rates()) && heliflex::all_finite(m.euler());
}

bool all_finite(const heliflex::TrimEvaluation& m) {
  return std::isfinite(m.power()) && std::isfinite(m.induced_power()) &&
         std::isfinite(m.profile_power()) && heliflex::all_finite(m.force_fus()) &&
         heliflex::all_finite(m.moment_fus()) && heliflex::all_finite(m.multiblade()) &&
         heliflex::all_finite(m.residual()) && heliflex::all_finite(m.acceleration()) &&
         heliflex::all_finite(m.hub_force_o()) && heliflex::all_finite(m.hub_moment_o());
}

}  // namespace heliflex::dds
