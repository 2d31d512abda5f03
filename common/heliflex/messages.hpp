// Plain data exchanged between the models of a step, independent of DDS. The DDS shells convert
// them one-to-one to the IDL types of idl/heliflex.idl (same fields, same units and frames), the
// in-process harness passes them directly.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "heliflex/message_fields.hpp"

namespace heliflex {

using Vec3 = std::array<double, 3>;

struct ControlSample {
  std::int64_t step = 0;
  double t = 0;                 // s
  double theta0 = 0;            // rad, collective
  double theta1s = 0;           // rad, longitudinal cyclic
  double theta1c = 0;           // rad, lateral cyclic
  double theta0tr = 0;          // rad, tail rotor collective
  std::array<double, 4> aux{};  // verification systems: external inputs (N)
  bool operator==(const ControlSample&) const = default;
  template <class V, class S>  // the one field list (message_fields.hpp)
  static void fields(V& v, S& s) {
    v("step", s.step, Columns{"step", ""});
    v("t", s.t, Columns{"t", "s"});
    v("theta0", s.theta0, Columns{"theta0", "rad"});
    v("theta1s", s.theta1s, Columns{"theta1s", "rad"});
    v("theta1c", s.theta1c, Columns{"theta1c", "rad"});
    v("theta0tr", s.theta0tr, Columns{"theta0tr", "rad"});
    v("aux", s.aux, Columns{"aux0,aux1,aux2,aux3", "N"});
  }
};

// The pilot's controls as a stick, a cockpit or a script writes them (PilotInput topic):
// positions as fractions of each control's travel. Turned into blade angles by the aircraft's
// control travel (services/models/heliflex/pilot_controls.hpp).
struct PilotSample {
  std::uint64_t sequence = 0;  // +1 per sample of one source
  double collective = 0;       // 0 (lever full down) .. 1 (full up)
  double longitudinal = 0;     // -1 (stick full aft) .. 1 (full forward)
  double lateral = 0;          // -1 (stick full left) .. 1 (full right)
  double pedals = 0;           // -1 (left pedal full in) .. 1 (right pedal full in)
  bool trim_release = false;   // button: the stick's trim release is held
  bool scas_on = false;        // button: stability augmentation engaged
};

struct AirframeSample {
  std::int64_t step = 0;
  double t = 0;                                  // s
  Vec3 position{};                               // m, earth axes
  Vec3 velocity{};                               // m/s, u v w, fus axes
  Vec3 rates{};                                  // rad/s, p q r
  std::array<double, 4> quaternion{1, 0, 0, 0};  // (w x y z), rotates fus -> earth components
  Vec3 euler{};                                  // rad, phi theta psi
  Vec3 velocity_dot{};                           // m/s^2
  Vec3 rates_dot{};                              // rad/s^2
  bool operator==(const AirframeSample&) const = default;
  template <class V, class S>  // the one field list (message_fields.hpp)
  static void fields(V& v, S& s) {
    v("step", s.step, Columns{"step", ""});
    v("t", s.t, Columns{"t", "s"});
    v("position", s.position, Columns{"x_earth,y_earth,z_earth", "m"});
    v("velocity", s.velocity, Columns{"u,v,w", "m/s"});
    v("rates", s.rates, Columns{"p,q,r", "rad/s"});
    v("quaternion", s.quaternion, Columns{"q_w,q_x,q_y,q_z", ""});
    v("euler", s.euler, Columns{"phi,theta,psi", "rad"});
    v("velocity_dot", s.velocity_dot, Columns{"u_dot,v_dot,w_dot", "m/s2"});
    v("rates_dot", s.rates_dot, Columns{"p_dot,q_dot,r_dot", "rad/s2"});
  }
};

struct RotorLoadsSample {
  std::int64_t step = 0;
  double t = 0;         // s
  Vec3 force_fus{};     // N, fus axes
  Vec3 moment_fus{};    // N m, about CG, fus axes
  Vec3 force_hub_o{};   // N, O frame
  Vec3 moment_hub_o{};  // N m, about hub, O frame
  double thrust = 0;    // N
  double torque = 0;    // N m
  double power = 0;     // W
  // The blades' modal inertia about the CG in fus axes (RotorLoads.modal_inertia): upper triangle
  // of the 6x6, row by row; kg, kg m, kg m^2.
  std::array<double, 21> modal_inertia{};
  bool operator==(const RotorLoadsSample&) const = default;
  template <class V, class S>  // the one field list (message_fields.hpp)
  static void fields(V& v, S& s) {
    v("step", s.step, Columns{"step", ""});
    v("t", s.t, Columns{"t", "s"});
    v("force_fus", s.force_fus, Columns{"Fx_fus,Fy_fus,Fz_fus", "N"});
    v("moment_fus", s.moment_fus, Columns{"Mx_fus,My_fus,Mz_fus", "Nm"});
    v("force_hub_o", s.force_hub_o, Columns{"Fx_O,Fy_O,Fz_O", "N"});
    v("moment_hub_o", s.moment_hub_o, Columns{"Mx_O,My_O,Mz_O", "Nm"});
    v("thrust", s.thrust, Columns{"thrust", "N"});
    v("torque", s.torque, Columns{"torque", "Nm"});
    v("power", s.power, Columns{"power", "W"});
    v("modal_inertia", s.modal_inertia,
      Columns{"J11,J12,J13,J14,J15,J16,J22,J23,J24,J25,J26,J33,J34,J35,J36,J44,J45,J46,J55,J56,"
              "J66",
              "kg,kg,kg,kgm,kgm,kgm,kg,kg,kgm,kgm,kgm,kg,kgm,kgm,kgm,kgm2,kgm2,kgm2,kgm2,kgm2,"
              "kgm2"});
  }
};

struct RotorStateSample {
  std::int64_t step = 0;
  double t = 0;                        // s
  double azimuth = 0;                  // rad
  double omega = 0;                    // rad/s
  std::array<double, 6> multiblade{};  // rad
  std::array<double, 3> torsion_mbc{};
  double thrust_coefficient = 0;
  double power = 0;                   // W
  std::vector<double> inflow_states;  // sized once at configuration
  std::vector<double> modal_states;   // generalized coordinates (verification: x2, v2)
  bool operator==(const RotorStateSample&) const = default;
  template <class V, class S>  // the one field list (message_fields.hpp)
  static void fields(V& v, S& s) {
    v("step", s.step, Columns{"step", ""});
    v("t", s.t, Columns{"t", "s"});
    v("azimuth", s.azimuth, Columns{"azimuth", "rad"});
    v("omega", s.omega, Columns{"omega", "rad/s"});
    v("multiblade", s.multiblade, Columns{"beta0,beta1c,beta1s,zeta0,zeta1c,zeta1s", "rad"});
    v("torsion_mbc", s.torsion_mbc, Columns{"theta_el0,theta_el1c,theta_el1s", "rad"});
    v("thrust_coefficient", s.thrust_coefficient, Columns{"CT", ""});
    v("power", s.power, Columns{"power", "W"});
    v("inflow_states", s.inflow_states, Columns{"inflow_{}", ""});
    v("modal_states", s.modal_states, Columns{"modal_{}", ""});
  }
};

struct BladeLoadsSample {
  std::int64_t step = 0;
  double t = 0;
  int blade = 1;
  double azimuth = 0;
  std::vector<double> stations;
  std::vector<double> flap_moment;
  std::vector<double> lag_moment;
  std::vector<double> torsion_moment;
  bool operator==(const BladeLoadsSample&) const = default;
  // The one field list (message_fields.hpp). One blade of the BladeLoads topic, which carries
  // all blades of a step in one sample (services/shell/convert.cpp); the recorder writes a row
  // per blade, its stations' radius and moments interleaved.
  template <class V, class S>
  static void fields(V& v, S& s) {
    using Seq =
        std::conditional_t<std::is_const_v<S>, const std::vector<double>, std::vector<double>>;
    v("step", s.step, Columns{"step", ""});
    v("t", s.t, Columns{"t", "s"});
    v("blade", s.blade, Columns{"blade", ""});
    v("azimuth", s.azimuth, Columns{"azimuth", "rad"});
    Interleaved<Seq, 4> stations{{&s.stations, &s.flap_moment, &s.lag_moment, &s.torsion_moment}};
    v("stations", stations, Columns{"r{},flap{},lag{},torsion{}", "r/R,Nm,Nm,Nm"});
  }
};

// The main rotor's aerodynamic power in one step, split (heliflex::rotor::AeroPower): induced
// (lift against the induced velocity) and profile (drag along the sections' relative flow).
// Not on the RotorLoads topic; the trim averages it into its power budget.
struct RotorPowerSplit {
  double induced = 0;  // W
  double profile = 0;  // W
};

// What the rotor produces in one step: loads at t_k (fed to the airframe), and its state.
struct RotorOutput {
  RotorLoadsSample loads;
  RotorStateSample state;
  std::vector<BladeLoadsSample> blade_loads;  // one per blade, or empty if not computed
  RotorPowerSplit power_split;
};

// True if every value is finite.
template <std::size_t N>
bool all_finite(const std::array<double, N>& a) {
  return detail::finite(a);
}
// True if every floating-point field of a step input is finite. A DDS service rejects and
// counts a received sample that is not; a model that produces one has diverged.
bool all_finite(const ControlSample& c);
bool all_finite(const AirframeSample& a);
bool all_finite(const RotorLoadsSample& l);
bool all_finite(const RotorStateSample& s);
bool all_finite(const BladeLoadsSample& b);

}  // namespace heliflex
