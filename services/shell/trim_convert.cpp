#include "heliflex/dds/trim_convert.hpp"

#include "heliflex/eigen_arrays.hpp"

namespace heliflex::dds {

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

}  // namespace heliflex::dds
