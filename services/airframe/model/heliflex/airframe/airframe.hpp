// Bo 105 airframe: 6-DOF rigid body (Euler's equations with the full inertia tensor, Ixz
// included; quaternion attitude valid at any attitude), fuselage aerodynamics (Padfield-style
// fits vs incidence and sideslip, with a documented extension beyond 20 deg), horizontal and
// vertical stabilisers (2-D lift and drag with stall), tail rotor (blade-element thrust and
// torque with steady aerofoil data and the Pitt-Peters uniform dynamic inflow state) and
// gravity; integrated by 4th-order Runge-Kutta with the main rotor loads held over the step
// (paper, section "Integrated aeroelastic rotor-aircraft model"; Padfield, Helicopter Flight
// Dynamics, ch. 3 and 4).
//
// Frames: fuselage (body) axes, origin CG, x forward, y starboard, z down; earth axes x north,
// y east, z down. The air is at rest in earth axes (no wind in this model).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <string>

namespace heliflex::airframe {

using Vec3 = Eigen::Vector3d;

struct SurfaceParams {
  double area_m2 = 0;
  Vec3 position_m = Vec3::Zero();  // aerodynamic centre relative to the CG, fus axes
  double incidence_rad = 0;
  double lift_slope = 0;  // per rad
  double cl_max = 0;      // |C_L| at stall
  double cd0 = 0.01;
};

struct TailRotorParams {
  double radius_m = 0.95;
  int blades = 2;
  double chord_m = 0.18;
  double omega_rad_s = 232.5;
  double lift_slope = 5.7;         // per rad
  double delta0 = 0.008;           // profile drag coefficient
  Vec3 position_m = Vec3::Zero();  // hub relative to the CG, fus axes
  // Thrust along +y (starboard): with the main rotor turning anticlockwise seen from above, the
  // thrust of a tail rotor aft of the CG then yaws the nose left, against the rotor torque.
  double solidity() const;
};

struct FuselageParams {
  double ref_speed_m_s = 30.48;  // speed of the fits; loads scale with dynamic pressure
  // Cubic fits in alpha or beta (rad): c0 + c1 x + c2 x^2 + c3 x^3 (N or N m at ref speed).
  double x[4], z[4], m[4], y[4], n[4];
  double fit_limit_rad = 20.0 * 3.14159265358979 / 180;  // validity of the fits
  double frontal_area_m2 = 1.0;  // equivalent flat plate at alpha = 0 (cross-flow extension)
  double plan_area_m2 = 7.5;
  double side_area_m2 = 8.3;
  double extra_flat_plate_m2 = 0;  // drag correction along the airflow (paper: 1.86 m^2 helps)
};

struct AirframeParams {
  std::string file;
  double mass_kg = 2200;
  double ixx = 1433, iyy = 4973, izz = 4099, ixz = 660;  // kg m^2
  double air_density = 1.225;  // kg/m^3, ISA sea level unless the scenario's flight says otherwise
  double gravity = 9.80665;    // m/s^2
  FuselageParams fuselage;
  SurfaceParams htail, fin;
  TailRotorParams tail_rotor;
  bool fuselage_aero = true, stabilisers = true, tail_rotor_on = true;
  // Main-rotor downwash on the horizontal stabiliser (documented option, default off): the
  // surface sees k v_i of the rotor's uniform momentum-theory induced velocity (Glauert, from the
  // rotor thrust of the step), v_i = T / (2 rho A sqrt(V_edge^2 + (v_i - V_axial)^2)).
  double htail_downwash_factor = 0;  // k, 0..2
  // The same on the fuselage (option, default off): the fits are of the isolated fuselage, and
  // its incidence under the rotor is that of its velocity relative to air moving down by
  // k v_i (k 0..2: 1 at the disc, 2 far downstream in momentum theory).
  double fuselage_downwash_factor = 0;
  double main_rotor_radius_m = 4.91;
  Eigen::Matrix3d inertia() const;
};

// Loads the aircraft YAML (`airframe` section); throws ConfigError naming file, key, range.
AirframeParams load_aircraft_file(const std::string& file);
AirframeParams parse_aircraft(const std::string& yaml_text, const std::string& name);

struct AirframeState {
  Vec3 position = Vec3::Zero();  // m, earth axes
  Vec3 velocity = Vec3::Zero();  // m/s, u v w, fus axes (relative to the air)
  Vec3 rates = Vec3::Zero();     // rad/s, p q r
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // rotates fus -> earth
  double tail_inflow = 0.05;  // tail rotor induced inflow ratio lambda_i (uniform state)
  bool operator==(const AirframeState& o) const {
    return position == o.position && velocity == o.velocity && rates == o.rates &&
           attitude.coeffs() == o.attitude.coeffs() && tail_inflow == o.tail_inflow;
  }
  template <class V, class S>  // heliflex/state_archive.hpp
  static void fields(V& v, S& s) {
    v("position", s.position);
    v("velocity", s.velocity);
    v("rates", s.rates);
    v("attitude", s.attitude);
    v("tail_inflow", s.tail_inflow);
  }
};

struct AirframeInputs {
  Vec3 rotor_force = Vec3::Zero();   // N, main rotor on the fuselage, fus axes (Eq. 56)
  Vec3 rotor_moment = Vec3::Zero();  // N m, about the CG, fus axes (Eq. 57)
  double tail_collective = 0;        // rad
  // The blades' modal inertia about the CG, fus axes, in (u_dot v_dot w_dot, p_dot q_dot r_dot)
  // (RotorLoads.modal_inertia): the part of the rotor's mass that reacts to the airframe's
  // accelerations through the blade modes at once. The airframe solves with its mass matrix less
  // this, and the rotor loads above leave out its product with the accelerations they were
  // computed with: the coupling through it is implicit (services/rotor/README.md, "Coupling").
  // Zero (the trim, hub_accelerations off): the mass and inertia alone.
  Eigen::Matrix<double, 6, 6> rotor_modal_inertia = Eigen::Matrix<double, 6, 6>::Zero();
};

// Loads of each component, fus axes, moments about the CG.
struct AirframeLoads {
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();  // total incl. gravity and rotor
  Vec3 fuselage_force = Vec3::Zero(), fuselage_moment = Vec3::Zero();
  Vec3 htail_force = Vec3::Zero(), fin_force = Vec3::Zero();
  Vec3 tail_rotor_force = Vec3::Zero();
  Vec3 htail_moment = Vec3::Zero(), fin_moment = Vec3::Zero(), tail_rotor_moment = Vec3::Zero();
  Vec3 gravity_force = Vec3::Zero();  // fus axes
  double tail_rotor_thrust = 0;       // N
  double tail_rotor_power = 0;        // W
  double tail_ct = 0;                 // thrust coefficient of the tail rotor
};

struct AirframeDerivative {
  Vec3 position_dot, velocity_dot, rates_dot;
  Eigen::Vector4d attitude_dot;  // (w, x, y, z)
  double tail_inflow_dot = 0;
};

// All loads for a state and inputs (pure).
AirframeLoads airframe_loads(const AirframeParams& p, const AirframeState& s,
                             const AirframeInputs& in);
// Time derivative of the state (Euler's equations, kinematics, inflow dynamics).
AirframeDerivative airframe_derivative(const AirframeParams& p, const AirframeState& s,
                                       const AirframeInputs& in);
// One RK4 step of dt with the inputs held.
AirframeState rk4_step(const AirframeParams& p, const AirframeState& s, const AirframeInputs& in,
                       double dt);
// Hold mode for trim: the accelerations (u_dot, v_dot, w_dot, p_dot, q_dot, r_dot) of the
// commanded state under all loads (gravity and rotor included) without integrating: the
// airframe's part of the trim residual; zero in equilibrium.
Eigen::Matrix<double, 6, 1> trim_residual(const AirframeParams& p, const AirframeState& s,
                                          const AirframeInputs& in);
// Momentum-theory induced velocity of the main rotor (m/s) used for the downwash option.
double rotor_induced_velocity(const AirframeParams& p, const AirframeState& s, double thrust_n);
// 3-2-1 Euler angles (phi, theta, psi) of an attitude, and back.
Vec3 euler_angles(const Eigen::Quaterniond& q);
Eigen::Quaterniond from_euler(double phi, double theta, double psi);

// Component fits and models, exposed for tests.
Vec3 fuselage_force_fit(const FuselageParams& f, double alpha, double beta, double q_ratio);
double tail_rotor_thrust_coefficient(const TailRotorParams& t, double theta0, double mu,
                                     double lambda_total);

}  // namespace heliflex::airframe
