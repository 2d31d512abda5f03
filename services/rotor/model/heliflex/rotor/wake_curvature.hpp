// Wake curvature: a RECONSTRUCTION of the curvature part of Zhao, Prasad & Peters' dynamic wake
// distortion model (JAHS 49(4), 2004; the paper's Ref. 26), not that paper's model. The paper
// prints none of its equations and no public copy of it was found. What is built here follows
// the 3-state Pitt-Peters inflow with curvature states of two public implementations of the
// GenHel lineage, commented "Based on Zhao 2004" (sources A: J-GenHel, GenHel.jl 876-968 and
// H60_constants.jl 147-151; B: the MATLAB-Coder GHrotor.c of "H60Sim"), and a third,
// independent one (C: EvalDynamicInflowModel). docs/DESIGN.md section 4 "Wake curvature" lists
// the five points where they disagree and the choice made at each.
//
// The model, nondimensional, wind axes (psi from the downstream direction), psi = Omega t,
// lambda = [lambda0, lambda1s, lambda1c], lambda(r, psi) = lambda0 + r (lambda1s sin psi +
// lambda1c cos psi), positive down:
//   M dlambda/dpsi + Vm (L~ + dL)^-1 lambda = tau          (B's ordering; choice 5)
//   M = diag(128/(75 pi), 16/(45 pi), 16/(45 pi)),  Vm = diag(V_T, V, V),
//   L~(X) = [1/2, 0, -15 pi X/64; 0, 2(1 + X^2), 0; 15 pi X/64, 0, 2(1 - X^2)],
//   dL = K_R (dL1 + dL2 + dL3)                              (delta_L() below)
//   dkappa/dpsi = (15 pi V_T / 32)(kappa_qs - kappa)         (V_T: choice 2)
//   kappa_c,qs = (q - beta1c')/Omega / lambda_m,  kappa_s,qs = (p - beta1s')/Omega / lambda_m
//                                                            (tip-path-plane rates: choice 3)
// with lambda_m = max(lambda_mean + mu_z, 0.001) and K_R scheduled (choice 4) or given.
//
// How it is carried onto heliflex's inflow models (an inference, in no source): the undistorted
// model (uniform inflow, or Peters-He) is left as it is and the distortion is an added inflow
// delta = lambda - lambda_u of the same three shapes, with, to first order in dL,
//   M ddelta/dpsi + Vm L~^-1 delta = Vm L~^-1 dL L~^-1 lambda_u,
// where lambda_u are the undistorted model's uniform and first-harmonic states in Pitt-Peters'
// normalisation (Peters-He: sqrt(3) alpha_1^0, sqrt(15/2) beta_2^1, sqrt(15/2) alpha_2^1, whose
// radial shapes are exactly 1 and r; uniform inflow: [lambda0, 0, 0]). In the steady state this
// is exactly the distorted Pitt-Peters model for any dL: delta = dL Vm^-1 tau. In hover it gives
// delta_1c = K_R (q - beta1c')/Omega and delta_1s = K_R (p - beta1s')/Omega, the classical
// curvature result (tests/validation/wake_curvature_test.cpp). The wake skew X and the mass-flow
// parameters are the undistorted model's (no separate skew state; sources A and B lag one).
// Time: backward Euler in psi for delta, the exact exponential for kappa; beta1c', beta1s' by
// a backward difference of the rotor's multiblade flapping.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "heliflex/rotor/blade_element.hpp"

namespace heliflex::rotor {

// The undistorted inflow model's part that the curvature acts on (see above).
struct FirstHarmonicInflow {
  Vec3 lambda = Vec3::Zero();  // [lambda0, lambda1s, lambda1c], wind axes, Pitt-Peters shapes
  double lambda_mean = 0.05;   // the mean inflow of the mass-flow parameters (lagged for PH)
  double skew_x = 0;           // X = tan(chi / 2) of the model's wake
  double wind_azimuth = 0;     // rad, azimuth (in O) of the downstream direction
};

class WakeCurvature final : public InducedVelocity {
 public:
  // base: the undistorted model this adds to. fixed_kr: K_R, or NaN for source B's schedule.
  WakeCurvature(const InducedVelocity& base, double radius_m, double omega, double air_density,
                double fixed_kr = std::numeric_limits<double>::quiet_NaN());
  Vec3 at(int blade, int element, double r_m, double azimuth) const override;

  // Advances over dt: hub velocity relative to the air and the rates of frame O (both in O,
  // which is x aft, y starboard, z up), the rotor's multiblade tip flapping beta1c, beta1s (rad,
  // azimuth in O), and the undistorted model after its own step.
  void advance(const Vec3& hub_velocity_o, const Vec3& rates_o, double beta1c, double beta1s,
               const FirstHarmonicInflow& undistorted, double dt);

  // Source B's K_R: 1.5 up to 20 kt equivalent airspeed, linear to 0 at 40 kt, 0 above.
  static double scheduled_kr(double equivalent_airspeed_m_s);
  static Eigen::Matrix3d L_tilde(double X);
  // K_R (dL1 + dL2 + dL3) of sources A and B (wake-curvature.md), rows and columns
  // [lambda0, lambda1s, lambda1c].
  static Eigen::Matrix3d delta_L(double kr, double kappa_c, double kappa_s, double X, double mu);

  double kappa_c() const { return s_.kappa_c; }
  double kappa_s() const { return s_.kappa_s; }
  double kr() const { return s_.kr; }
  const Vec3& distortion() const { return s_.delta; }  // [delta0, delta1s, delta1c]

  struct State {
    double kappa_c = 0, kappa_s = 0, kr = 0, prev_beta1c = 0, prev_beta1s = 0;
    bool have_prev_beta = false;
    double wind_azimuth = 0;
    Vec3 delta = Vec3::Zero();
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("kappa_c", s.kappa_c);
      v("kappa_s", s.kappa_s);
      v("kr", s.kr);
      v("prev_beta1c", s.prev_beta1c);
      v("prev_beta1s", s.prev_beta1s);
      v("have_prev_beta", s.have_prev_beta);
      v("wind_azimuth", s.wind_azimuth);
      v("delta", s.delta);
    }
  };
  const State& state() const { return s_; }
  void set_state(const State& s);

 private:
  // Parameters, set up by the constructor.
  const InducedVelocity& base_;
  double R_, omega_, tip_speed_, fixed_kr_;
  double rho_ratio_sqrt_ = 1;  // sqrt(rho / rho_0): true to equivalent airspeed
  State s_;                    // the state: all that carries from one step to the next
  // Scratch: the last azimuth's cosine and sine (not state).
  mutable double cached_psi_ = std::numeric_limits<double>::quiet_NaN();
  mutable double cached_cos_ = 1, cached_sin_ = 0;
};

}  // namespace heliflex::rotor
