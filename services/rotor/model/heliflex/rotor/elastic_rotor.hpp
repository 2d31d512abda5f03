// The elastic rotor of Goulos et al. (2014): Nb blades, each a sum of its rotating modes
// (flap, lag, torsion; modal_analysis.hpp), marched in time with all nonlinear inertial terms
// of the fuselage and blade motion (kinematics.hpp, Eqs. 18-45), element loads (Eqs. 49-50)
// and hub loads (Eqs. 51-57), and the modal response by the convolution integral.
//
// Forced modal equations (not printed in the paper; the construction used here):
//   q_i'' + 2 zeta w_i q_i' + w_i^2 q_i = Q_i,   modes mass-normalised,
//   Q_i = int [ f . n + (linear inertia already on the left) ] X_i dr,
// where f is the D'Alembert element load of Eq. 49 (aerodynamic minus rho A times the full
// nonlinear absolute acceleration of Eq. 37) projected on the direction n of the degree of
// freedom in the blade frame A_i (flap +z_A, lag -y_A, torsion the moment about x_A), and the
// terms added back are exactly the linear terms that the modal analysis put on the left: the
// relative acceleration rho A w'' (all DOFs), the lag's -Omega^2 rho A w (Eq. 6b) and the
// torsion's rho A Omega^2 Y^2 theta (Eq. 6c); centrifugal stiffening of flap and lag has no
// component along n at zero precone and is in w_i^2 (Eq. 6a). So the nonlinear inertial terms
// (Coriolis, hub motion, precone, large deflection) force the modes, as the paper describes.
// The elastic velocities are the convolution state; the accelerations follow from the modal
// equations with the forcing of the previous step.
//
// Section CG offset: Eq. 49 takes the acceleration of the elastic axis while Eq. 50 applies the
// inertial force at the CG offset; for Y_offset != 0 the two are inconsistent and produce a
// spurious shaft torque rho A Omega^2 Y int r dr per blade in steady rotation (about 640 N m for
// the Bo 105 blade). Here both use the acceleration of the section CG,
// a_cg = a + omega_A' x r_off + omega_A x (omega_A x r_off) (rotation of the section relative
// to A_i neglected in this correction), so a spinning rotor in vacuum carries no torque.
//
// Propeller moment (not in the paper's Eq. 50, which has the pitch inertia rho I_p theta''
// only): a pitched section spinning at Omega has its chordwise mass pulled toward the plane of
// rotation, a nose-down moment -I Omega^2 sin(theta) cos(theta) per unit span, theta its whole
// pitch to the rotor plane (collective, cyclic, built-in twist and elastic torsion). It is the
// span component of the section's gyroscopic D'Alembert moment -w x (I_s w), w the blade frame's
// rate (shaft and body) in the element frame b and I_s = diag(I, 0, I) the inertia of a thin
// section whose mass lies along its chord; all of that vector is added (its normal component,
// I w_x w_y, is small). The CG offset's share (m Y^2 of I_p) is already in the D'Alembert load
// at the CG and in Eq. 6c, so I = I_p - m Y^2, the section's inertia about its own CG.
// Approximations: a thin section (the part of I_p about the chord line is left out), the
// section's angular acceleration apart from the torsion's left out of this term, and the term
// forces the torsion modes from the state of the step (the modal analysis's torsion frequencies
// do not include its stiffening, I Omega^2 cos 2 theta, about 8 % of the first torsion mode's
// w^2 for the Bo 105). Tested against the closed-form static twist of a uniform blade
// (ElasticRotorVacuum.PropellerMomentTwistsTheBladeNoseDown).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "heliflex/rotor/finite_difference.hpp"
#include "heliflex/rotor/kinematics.hpp"
#include "heliflex/rotor/loads.hpp"
#include "heliflex/rotor/modal_analysis.hpp"
#include "heliflex/rotor/modal_response.hpp"
#include "heliflex/rotor/multiblade.hpp"

namespace heliflex::rotor {

// Aerodynamic loads per unit length on an element, in its frame b (the aerodynamics issue
// fills this interface; NoAerodynamics is the rotor in vacuum).
struct AeroElementInput {
  int blade = 0, element = 0;
  double r_m = 0, chord_m = 0, azimuth = 0;
  double width_m = 0;  // the element's span (weights its share of the power split)
  Vec3 velocity_b = Vec3::Zero(), acceleration_b = Vec3::Zero();  // of the element, frame b
  Mat3 T_b = Mat3::Identity();                                    // O -> b (Eq. 38)
  double pitch_rate = 0;  // rad/s, section pitch rate of the controls (cyclic), nose up
};
// Power the aerodynamic loads take from the blades, W, summed over the elements. With f the
// element's load, u its velocity, v_i the induced velocity and w = v_i - u the section's relative
// flow (so -f.u = -f.v_i + f.w): induced = -f.v_i (lift against the induced velocity), profile =
// f.w (drag along the relative flow). Their sum is the power the aerodynamic loads absorb in
// the element's absolute motion; the shaft's power minus it is the power the hub force delivers
// to the aircraft (parasite and climb) plus the rate of the blades' motion energy, which a
// periodic revolution averages out.
struct AeroPower {
  double induced = 0, profile = 0;  // W
};
class Aerodynamics {
 public:
  virtual ~Aerodynamics() = default;
  virtual void element_loads(const AeroElementInput& in, Vec3& force_b, Vec3& moment_b) = 0;
  // The split since the last call (models that do not split it report zeros).
  AeroPower take_power() {
    const AeroPower p = power_;
    power_ = {};
    return p;
  }

 protected:
  AeroPower power_;
};
class NoAerodynamics final : public Aerodynamics {
 public:
  void element_loads(const AeroElementInput&, Vec3& f, Vec3& m) override {
    f.setZero();
    m.setZero();
  }
};

struct RotorConfig {
  int blades = 4;
  int elements = 20;            // between eR and R
  bool cosine_spacing = false;  // elements concentrated toward the tip (and root), else uniform
  int modes = 6;                // per degree of freedom
  double omega = 44.4;          // rad/s
  double precone = 0;           // rad
  // zeta of every mode in place of the blade file's structural_damping (none: the blade's).
  std::optional<double> modal_damping;
  double dt = 0.002;  // s
  // Air density (kg/m^3) of the torsion modes' quasi-steady aerodynamic pitch damping (0: none,
  // the rotor in vacuum). The section aerodynamics take the controls' pitch rate only (see
  // step()), so the elastic torsion rate's own aerodynamic moment is carried here, in the modal
  // equation, where the convolution integrates it exactly: thin-aerofoil theory about the
  // quarter chord (Theodorsen 1935 with a = -1/2: the circulatory part vanishes there, the
  // non-circulatory part is M = -pi rho V b^3 theta'), so mode i's damping per unit
  // generalized inertia is c_i = int (pi/8) rho (Omega r) c^3 X_i(r)^2 dr. Approximations: the
  // hover tangential speed Omega r (the 1P part mu sin psi of forward flight is left out),
  // incompressible, the elastic axis at the quarter chord (where the section loads act), each
  // mode alone (the cross terms between torsion modes are left out).
  double air_density = 0;
  std::vector<double> load_stations;  // r/R of the structural-load stations (> root offset)
  // Elastic velocities and accelerations for the kinematics: from the convolution state and the
  // modal equations (default), or by the paper's backward differences (Eqs. 47-48) of the
  // modal coordinates: those refer to t - dt (they need the sample after t), and are moved to t
  // by one Taylor step (w'(t) = w'(t-dt) + dt w''(t-dt)).
  bool backward_difference_rates = false;
  // Same-step hub accelerations (RotorFidelity::hub_accelerations): step() computes the loads
  // and the modal forcing with the hub accelerations it is given (a prediction) and also the
  // forcing's linear dependence on them, and leaves the blades where they are; advance() then
  // corrects the forcing to the accelerations of that step once the airframe has them and
  // moves the blades to t + dt. The forcing depends on the hub's linear and angular
  // accelerations only through the D'Alembert terms -m (a + alpha x rho) of Eqs. 49-50, so the
  // correction is exact.
  bool deferred_advance = false;
};

struct RotorInputs {
  double theta0 = 0, theta1s = 0, theta1c = 0;  // rad; theta_c = theta1c cos psi + theta1s sin psi
  HubMotion hub;                                // in O
};

struct RotorOutputs {
  Vec3 force_o = Vec3::Zero(), moment_o = Vec3::Zero();  // Eqs. 51-52, about the hub centre
  // The aerodynamic part alone (drives the dynamic inflow), in O, about the hub centre.
  Vec3 aero_force_o = Vec3::Zero(), aero_moment_o = Vec3::Zero();
  Multiblade flap, lag;                       // of the tip equivalent angles asin(w_tip / (R - eR))
  std::vector<double> tip_flap_m, tip_lag_m;  // per blade
  double azimuth = 0;                         // of blade 1
  std::vector<double> blade_azimuth;          // per blade
  std::vector<std::vector<StationMoments>> station_moments;  // [blade][station]
  // Aerodynamic force per unit length along +z_O of every element (blade-major), N/m: the
  // pressure forcing of a finite-state inflow model.
  std::vector<double> element_thrust;
};

class ElasticRotor {
 public:
  ElasticRotor(const BladeDefinition& blade, const RotorConfig& cfg);
  // Loads at time t from the current state, then advances the blades to t + dt (with
  // deferred_advance: once advance() is called).
  void step(double t, const RotorInputs& in, Aerodynamics& aero, RotorOutputs& out);
  // With deferred_advance: the last step's forcing with the hub's acceleration and angular
  // acceleration (in O) of that step instead of the predicted ones, and the blades moved on.
  // Does nothing when no step is pending.
  void advance(const Vec3& hub_acceleration_o, const Vec3& hub_rates_dot_o);
  // The pending step advanced with the accelerations it was computed with.
  void advance_as_predicted() {
    advance(state_.predicted_acceleration, state_.predicted_rates_dot);
  }
  bool advance_pending() const { return state_.pending; }
  // With deferred_advance, after step(): the blades' modal inertia J, the loads' instantaneous
  // linear dependence on the hub's acceleration and angular acceleration (O frame, moments about
  // the hub centre) through the modal accelerations. The forcing's D'Alembert part is G times
  // those accelerations (G the forcing gradient), the modes have unit modal mass, and by
  // reciprocity the hub load of modal accelerations q'' is G^T q'': J = sum over the blades of
  // G^T G (symmetric, positive semi-definite).
  Mat6 modal_inertia() const {
    Mat6 j = Mat6::Zero();
    for (const auto& g : state_.forcing_gradient) j.noalias() += g.transpose().lazyProduct(g);
    return j;
  }
  const ModalResult& modes() const { return modes_; }
  const std::vector<double>& element_radii() const { return r_; }       // m
  const std::vector<double>& element_widths() const { return width_; }  // m
  const RotorConfig& config() const { return cfg_; }
  const BladeDefinition& blade() const { return blade_; }
  const std::vector<BladeStation>& element_properties() const { return props_; }
  // Sets a blade's modal state (test fixture); its forcing history restarts.
  void set_state(int blade, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot);
  // All that carries from one step to the next, per blade: the modal response with its forcing
  // history, the last forcing (the accelerations of the next step) and, with
  // backward_difference_rates, the past samples of Eqs. 47-48.
  // With deferred_advance, also the pending step's forcing, its dependence on the hub
  // accelerations and the accelerations it was computed with.
  struct State {
    std::vector<ModalResponse::State> response;
    std::vector<Eigen::VectorXd> last_forcing;
    std::vector<BackwardDifferences::State> differences;
    bool pending = false;
    std::vector<Eigen::VectorXd> pending_forcing;
    std::vector<Eigen::MatrixXd> forcing_gradient;
    Vec3 predicted_acceleration = Vec3::Zero(), predicted_rates_dot = Vec3::Zero();
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("response", s.response);
      v("last_forcing", s.last_forcing);
      v("differences", s.differences);
      v("pending", s.pending);
      v("pending_forcing", s.pending_forcing);
      v("forcing_gradient", s.forcing_gradient);
      v("predicted_acceleration", s.predicted_acceleration);
      v("predicted_rates_dot", s.predicted_rates_dot);
    }
  };
  const State& state() const { return state_; }
  void set_state(const State& s);  // std::invalid_argument for another rotor's
  const Eigen::VectorXd& generalized_velocities(int blade) const {
    return state_.response[static_cast<std::size_t>(blade)].q_dot;
  }
  const Eigen::VectorXd& generalized_coordinates(int blade) const {
    return state_.response[static_cast<std::size_t>(blade)].q;
  }

 private:
  // Kinematics input of a point at radius r_m on a blade at `azimuth` (no deflection set).
  ElementMotionInput motion_base(Angle azimuth, const Mat3& A, double r_m) const;

  // Parameters: set up by the constructor, not changed after it.
  BladeDefinition blade_;
  RotorConfig cfg_;
  ModalResult modes_;
  int n_;  // modes per DOF
  std::vector<double> r_, width_;
  // Mode shapes sampled at the element mid-points: [dof][element] -> vector over modes.
  std::vector<Eigen::VectorXd> xf_, xl_, xt_;
  std::vector<BladeStation> props_;
  std::vector<double> own_inertia_;  // kg m, I_p - m Y^2 per element (the propeller moment's)
  Eigen::VectorXd omega2_, zeta_, damping_;         // w^2, zeta, 2 zeta w per mode
  Eigen::VectorXd tip_f_, tip_l_;                   // flap / lag shapes at the tip
  ModalResponse::Params modal_;                     // the convolution of every blade's modes
  std::vector<double> station_r_;                   // m
  bool articulated_ = false;                        // hinged or spring-hinged hub
  Eigen::VectorXd root_slope_f_, root_slope_l_;     // mode slopes at the hinge
  Eigen::MatrixXd shapes_f_, shapes_l_, shapes_t_;  // n x elements: the mode shapes there
  std::vector<Eigen::VectorXd> sf_, sl_;            // flap / lag shapes at the stations

  // The state: all that carries from one step to the next (state(), set_state()).
  State state_;

  // Scratch of a step (sized once; nothing in it carries over).
  ModalResponse::Scratch modal_scratch_;
  std::vector<ElementLoadSample> samples_;
  Eigen::VectorXd Q_, qdd_;
  std::vector<double> psi_, beta_tip_, zeta_tip_;  // per blade
  Eigen::VectorXd fd_qd_, fd_qdd_, qd_use_;
  Eigen::Matrix<double, 6, 1> correction_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> rows_f_, rows_l_, rows_t_;  // per element
};

}  // namespace heliflex::rotor
