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

// Each recorded message's one field list (message_fields.hpp): F(member, CSV columns, unit) per
// field, in the IDL's order, members named as the IDL type's.
#define HELIFLEX_CONTROL_SAMPLE_FIELDS(F) \
  F(step, "step", "")                     \
  F(t, "t", "s")                          \
  F(theta0, "theta0", "rad")              \
  F(theta1s, "theta1s", "rad")            \
  F(theta1c, "theta1c", "rad")            \
  F(theta0tr, "theta0tr", "rad")          \
  F(aux, "aux0,aux1,aux2,aux3", "N")
struct ControlSample {
  std::int64_t step = 0;
  double t = 0;                 // s
  double theta0 = 0;            // rad, collective
  double theta1s = 0;           // rad, longitudinal cyclic
  double theta1c = 0;           // rad, lateral cyclic
  double theta0tr = 0;          // rad, tail rotor collective
  std::array<double, 4> aux{};  // verification systems: external inputs (N)
  bool operator==(const ControlSample&) const = default;
  HELIFLEX_MESSAGE_FIELDS(HELIFLEX_CONTROL_SAMPLE_FIELDS)
};

// The pilot's controls as a stick, a cockpit or a script writes them (PilotInput topic):
// positions as fractions of each control's travel. Turned into blade angles by the aircraft's
// control travel (heliflex/control_travel.hpp).
struct PilotSample {
  std::uint64_t sequence = 0;  // +1 per sample of one source
  double collective = 0;       // 0 (lever full down) .. 1 (full up)
  double longitudinal = 0;     // -1 (stick full aft) .. 1 (full forward)
  double lateral = 0;          // -1 (stick full left) .. 1 (full right)
  double pedals = 0;           // -1 (left pedal full in) .. 1 (right pedal full in)
  bool trim_release = false;   // button: the stick's trim release is held
  bool scas_on = false;        // button: stability augmentation engaged
};

#define HELIFLEX_AIRFRAME_SAMPLE_FIELDS(F)     \
  F(step, "step", "")                          \
  F(t, "t", "s")                               \
  F(position, "x_earth,y_earth,z_earth", "m")  \
  F(velocity, "u,v,w", "m/s")                  \
  F(rates, "p,q,r", "rad/s")                   \
  F(quaternion, "q_w,q_x,q_y,q_z", "")         \
  F(euler, "phi,theta,psi", "rad")             \
  F(velocity_dot, "u_dot,v_dot,w_dot", "m/s2") \
  F(rates_dot, "p_dot,q_dot,r_dot", "rad/s2")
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
  HELIFLEX_MESSAGE_FIELDS(HELIFLEX_AIRFRAME_SAMPLE_FIELDS)
};

#define HELIFLEX_ROTOR_LOADS_SAMPLE_FIELDS(F)                                          \
  F(step, "step", "")                                                                  \
  F(t, "t", "s")                                                                       \
  F(force_fus, "Fx_fus,Fy_fus,Fz_fus", "N")                                            \
  F(moment_fus, "Mx_fus,My_fus,Mz_fus", "Nm")                                          \
  F(force_hub_o, "Fx_O,Fy_O,Fz_O", "N")                                                \
  F(moment_hub_o, "Mx_O,My_O,Mz_O", "Nm")                                              \
  F(thrust, "thrust", "N")                                                             \
  F(torque, "torque", "Nm")                                                            \
  F(power, "power", "W")                                                               \
  F(modal_inertia,                                                                     \
    "J11,J12,J13,J14,J15,J16,J22,J23,J24,J25,J26,J33,J34,J35,J36,J44,J45,J46,J55,J56," \
    "J66",                                                                             \
    "kg,kg,kg,kgm,kgm,kgm,kg,kg,kgm,kgm,kgm,kg,kgm,kgm,kgm,kgm2,kgm2,kgm2,kgm2,kgm2,"  \
    "kgm2")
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
  HELIFLEX_MESSAGE_FIELDS(HELIFLEX_ROTOR_LOADS_SAMPLE_FIELDS)
};

#define HELIFLEX_ROTOR_STATE_SAMPLE_FIELDS(F)                     \
  F(step, "step", "")                                             \
  F(t, "t", "s")                                                  \
  F(azimuth, "azimuth", "rad")                                    \
  F(omega, "omega", "rad/s")                                      \
  F(multiblade, "beta0,beta1c,beta1s,zeta0,zeta1c,zeta1s", "rad") \
  F(torsion_mbc, "theta_el0,theta_el1c,theta_el1s", "rad")        \
  F(thrust_coefficient, "CT", "")                                 \
  F(power, "power", "W")                                          \
  F(inflow_states, "inflow_{}", "")                               \
  F(modal_states, "modal_{}", "")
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
  HELIFLEX_MESSAGE_FIELDS(HELIFLEX_ROTOR_STATE_SAMPLE_FIELDS)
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
