#include "heliflex/dds/convert.hpp"

#include <cmath>

namespace heliflex::dds {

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
void trimmed_controls(const heliflex::TrimResult& m, ControlSample& c) {
  c.theta0 = m.controls()[0];
  c.theta1s = m.controls()[1];
  c.theta1c = m.controls()[2];
  c.theta0tr = m.controls()[3];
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
