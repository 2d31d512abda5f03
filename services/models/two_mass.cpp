#include "heliflex/two_mass.hpp"

#include <cmath>

#include "heliflex/yaml_fields.hpp"

namespace heliflex {

TwoMassParams parse_two_mass(const Scenario& s) {
  TwoMassParams p;
  const YamlFields top(s.root, s.file, scenario_schema());
  const YamlFields v = top.child("verification");
  v.only_keys();
  p.mass1_kg = v.number("mass1_kg");
  p.mass2_kg = v.number("mass2_kg");
  p.stiffness_n_m = v.number("stiffness_n_m");
  p.x1_m = v.number("x1_m");
  p.v1_m_s = v.number("v1_m_s");
  p.x2_m = v.number("x2_m");
  p.v2_m_s = v.number("v2_m_s");
  return p;
}

std::array<double, 4> two_mass_exact(const TwoMassParams& p, double F, double t) {
  const double m1 = p.mass1_kg, m2 = p.mass2_kg, M = m1 + m2;
  // Centre of mass: uniform acceleration F/M.
  const double xc0 = (m1 * p.x1_m + m2 * p.x2_m) / M;
  const double vc0 = (m1 * p.v1_m_s + m2 * p.v2_m_s) / M;
  const double xc = xc0 + vc0 * t + 0.5 * F / M * t * t;
  const double vc = vc0 + F / M * t;
  // Relative coordinate y = x2 - x1: y'' = -w^2 y - F/m1.
  const double w2 = p.stiffness_n_m * (1 / m1 + 1 / m2);
  const double y0 = p.x2_m - p.x1_m, vy0 = p.v2_m_s - p.v1_m_s;
  double y, vy;
  if (w2 > 0) {
    const double w = std::sqrt(w2), yeq = -F / (m1 * w2);
    y = yeq + (y0 - yeq) * std::cos(w * t) + vy0 / w * std::sin(w * t);
    vy = -(y0 - yeq) * w * std::sin(w * t) + vy0 * std::cos(w * t);
  } else {
    y = y0 + vy0 * t - 0.5 * F / m1 * t * t;
    vy = vy0 - F / m1 * t;
  }
  // x1 = xc - m2/M y, x2 = xc + m1/M y.
  return {xc - m2 / M * y, vc - m2 / M * vy, xc + m1 / M * y, vc + m1 / M * vy};
}

namespace {

// Exact integration of a constant acceleration over dt.
void advance_held(double& x, double& v, double a, double dt) {
  x += v * dt + 0.5 * a * dt * dt;
  v += a * dt;
}

class TwoMassRotor final : public RotorModel {
 public:
  explicit TwoMassRotor(const TwoMassParams& p) : p_(p), x2_(p.x2_m), v2_(p.v2_m_s) {}
  RotorOutput make_output() const override {
    RotorOutput o;
    o.state.modal_states.assign(2, 0.0);
    return o;
  }
  void step(const ControlSample&, const AirframeSample& af, std::int64_t k, double t, double dt,
            RotorOutput& out) override {
    const double f = p_.stiffness_n_m * (x2_ - af.position[0]);  // N, on mass 1, +x
    out.loads = RotorLoadsSample{};
    out.loads.step = k;
    out.loads.t = t;
    out.loads.force_fus[0] = f;
    out.state.step = k;
    out.state.t = t;
    out.state.modal_states[0] = x2_;
    out.state.modal_states[1] = v2_;
    advance_held(x2_, v2_, -f / p_.mass2_kg, dt);
  }
  void save_state(StateWriter& w) const override {
    w("x2", x2_);
    w("v2", v2_);
  }
  void load_state(StateReader& r) override {
    r("x2", x2_);
    r("v2", v2_);
  }

 private:
  TwoMassParams p_;
  double x2_, v2_;
};

class TwoMassAirframe final : public AirframeModel {
 public:
  explicit TwoMassAirframe(const TwoMassParams& p) : p_(p) {}
  AirframeSample initial_state(double t0) override {
    s_ = AirframeSample{};
    s_.t = t0;
    s_.position[0] = p_.x1_m;
    s_.velocity[0] = p_.v1_m_s;
    return s_;
  }
  AirframeSample step(const ControlSample& c, const RotorLoadsSample& loads, std::int64_t k,
                      double t, double dt) override {
    const double a = (loads.force_fus[0] + c.aux[0]) / p_.mass1_kg;
    advance_held(s_.position[0], s_.velocity[0], a, dt);
    s_.velocity_dot[0] = a;
    s_.step = k + 1;
    s_.t = t + dt;
    return s_;
  }
  void save_state(StateWriter& w) const override { w("mass1", s_); }
  void load_state(StateReader& r) override { r("mass1", s_); }

 private:
  TwoMassParams p_;
  AirframeSample s_;
};

}  // namespace

std::unique_ptr<RotorModel> make_two_mass_rotor(const TwoMassParams& p) {
  return std::make_unique<TwoMassRotor>(p);
}
std::unique_ptr<AirframeModel> make_two_mass_airframe(const TwoMassParams& p) {
  return std::make_unique<TwoMassAirframe>(p);
}

}  // namespace heliflex
