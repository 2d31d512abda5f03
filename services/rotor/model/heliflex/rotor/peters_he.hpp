// Peters-He finite-state induced-flow model (Peters & He, "Correlation of Measured Induced
// Velocities with a Finite-State Wake Model", JAHS 36(3), 1991; Peters, Boyd & He, JAHS 34(4),
// 1989), the paper's Refs. 12-13, in its closed forms (bo105.md):
//
//   lambda_i(r, psi) = sum over (m, n), n + m odd, n >= m + 1, n <= Q + 1 of
//                      phi_n^m(r) [alpha_n^m cos(m psi) + beta_n^m sin(m psi)]
//   M d(alpha)/d(Omega t) + V (L^c)^-1 alpha = tau^c / 2,   the same for beta with L^s,
//
// with the radial shapes phi_n^m, the apparent mass M = diag((2/pi) H_n^m), the influence
// matrices L^c, L^s from Gamma and the wake skew X = tan(|chi|/2), the mass-flow parameters
// V_T (for (0, 1)) and V (all others), and the pressure coefficients tau_n^m from the
// blade-element thrust of every blade and element (1/(2 pi) for m = 0, 1/pi otherwise, the
// lift per unit length over rho Omega^2 R^3). psi is measured from the downstream direction of
// the in-plane wind (held below mu = 0.01; the states are not rotated when it turns: fine for
// the slowly turning wind of these scenarios). The skew and the mass-flow parameters are those
// of the mean wake: computed from lambda0 through a first-order lag of one revolution. Time:
// backward Euler in Omega t, the system refactored only when X changes by 1e-3 or the mass
// flow by 0.2 %. The pressure forcing of a step is the mean of that step's and the last step's
// coefficients, and the forcing of the blade-passage harmonics (m a multiple of the blade
// count) is turned forward by m Omega dt, the lag of that explicit coupling (see advance()).
//
// Checks (tests/validation/peters_he_test.cpp): the state counts of the named models, Gamma's
// closed-form entries, hover with a uniform pressure converging to momentum theory as radial
// states are added (one state: 9/8 of it, exact for the elliptic loading the (0,1) pressure
// shape is), the steady uniform state in the rotor against momentum theory; in skewed flow
// the states against the Galerkin projections of the exact actuator-disc solution (Kinner's
// elliptic loading) and the inflow against that solution, and the uniform loading projected on
// Pitt-Peters' three shapes against Pitt-Peters' L matrix.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <utility>
#include <vector>

#include "heliflex/rotor/blade_element.hpp"
#include "heliflex/rotor/wake_curvature.hpp"

namespace heliflex::rotor {

struct PetersHeState {
  int m, n;  // harmonic, radial index (n + m odd)
};

class PetersHeInflow final : public InducedVelocity {
 public:
  // (highest harmonic, highest radial power) of a named state count: 15 -> (4, 4), 33 -> (4, 8),
  // 47 -> (6, 9), 62 -> (8, 10) (the paper's), 96 -> (8, 14); {-1, -1} for another count.
  static std::pair<int, int> for_state_count(int states);
  // Closed forms, public for tests.
  static double H(int m, int n);
  static double shape(int m, int n, double r_bar);
  static double gamma(int r, int j, int m, int n);  // row (r, j), column (m, n)
  static int count_states(int max_harmonic, int max_power);

  // element_r_m / element_width_m: the rotor's element stations (the forcing and the induced
  // velocity are evaluated there; other radii are evaluated directly).
  PetersHeInflow(double radius_m, double omega, double air_density, int max_harmonic, int max_power,
                 std::vector<double> element_r_m, std::vector<double> element_width_m, int blades,
                 double lambda0 = 0.05);

  Vec3 at(int blade, int element, double r_m, double azimuth) const override;
  // Advances over dt with the hub velocity relative to the air (in O), and the aerodynamic
  // thrust per unit length (N/m along +z_O) of every blade and element (blade-major) at the
  // blades' azimuths.
  void advance(const Vec3& hub_velocity_o, const std::vector<double>& element_thrust,
               const std::vector<double>& blade_azimuth, double dt);

  int states() const { return static_cast<int>(cos_.size() + sin_.size()); }
  double lambda0() const;  // the uniform (momentum) part, sqrt(3) alpha_1^0
  double skew_x() const { return s_.X; }
  // For the wake curvature: sqrt(3) alpha_1^0, sqrt(15/2) beta_2^1, sqrt(15/2) alpha_2^1 (their
  // shapes are 1 and r exactly; 0 for a state the model lacks), the one-revolution mean inflow,
  // the skew and the downstream direction.
  FirstHarmonicInflow first_harmonic() const;
  double thrust_coefficient(double thrust_n) const;
  // All states, cosine then sine (for the RotorState topic).
  void copy_states(std::vector<double>& out) const;
  const Eigen::MatrixXd& L_cos() const { return Lc_; }
  const Eigen::MatrixXd& L_sin() const { return Ls_; }
  const std::vector<PetersHeState>& cos_states() const { return cos_; }
  const std::vector<PetersHeState>& sin_states() const { return sin_; }
  // Builds L^c and L^s for a skew parameter X (tests).
  void build_L(double X);

  // What carries from one step to the next: the states, the last pressure coefficients (the
  // two-step mean), the flow parameters the matrices were last built and factorised for (the
  // matrices are refreshed only when these move: restoring rebuilds them at the same values),
  // the downstream direction and the lagged mean inflow.
  struct State {
    Eigen::VectorXd alpha, beta, prev_tau_c, prev_tau_s;
    bool have_prev_tau = false;
    double X = 0, vt = -1, v = -1, odt = -1, psi_wind = 0, lambda_mean = -1;
    bool operator==(const State&) const = default;
    template <class V, class S>
    static void fields(V& v, S& s) {
      v("alpha", s.alpha);
      v("beta", s.beta);
      v("have_prev_tau", s.have_prev_tau);
      v("prev_tau_c", s.prev_tau_c);
      v("prev_tau_s", s.prev_tau_s);
      v("X", s.X);
      v("vt", s.vt);
      v("v", s.v);
      v("odt", s.odt);
      v("psi_wind", s.psi_wind);
      v("lambda_mean", s.lambda_mean);
    }
  };
  const State& state() const { return s_; }
  void set_state(const State& s);  // std::invalid_argument for another model's

 private:
  void factorise(double vt, double v, double odt);
  double induced(int element, double r_bar, double psi) const;
  double R_, omega_, rho_, tip_speed_;
  std::vector<PetersHeState> cos_, sin_;
  std::vector<double> r_, width_;
  int blades_;
  // Radial shapes at the elements, [element][cosine states, then sine states], rows
  // contiguous: the induced velocity at an element is one dot product with coef_, the pressure
  // projection of a blade's loads one product with its transpose.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> phi_;
  Eigen::VectorXd tau_c_, tau_s_, rhs_c_, rhs_s_, Mc_, Ms_, load_, proj_;
  std::vector<double> cos_m_, sin_m_;
  Eigen::MatrixXd Lc_, Ls_, Lc_inv_, Ls_inv_, Ac_, As_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_c_, lu_s_;
  // cos(m psi), sin(m psi) of the last azimuth asked for (every element of a blade shares it),
  // and the states weighted by them (alpha cos(m psi), then beta sin(m psi)); reset when the
  // states change.
  mutable double cached_psi_ = std::numeric_limits<double>::quiet_NaN();
  mutable std::vector<double> cached_cos_, cached_sin_;
  mutable Eigen::VectorXd coef_;
  // Blade-passage harmonics (m a multiple of the blade count): their (cosine, sine) state
  // indices, and cos, sin of m Omega dt, the turn of their forcing per step (advance()).
  std::vector<std::pair<std::size_t, std::size_t>> passage_;
  std::vector<std::pair<double, double>> passage_turn_;
  double passage_dt_ = -1;
  Eigen::Index cos12_ = -1, sin12_ = -1;  // indices of the (1, 2) states, -1 if none
  // The state (alpha, beta; the pressure coefficients kept for the two-step mean; the (X, vt,
  // v, odt) the matrices were built and factorised at (vt, v, odt -1 before); the downstream
  // direction's azimuth in O; lambda0 through a one-revolution lag, -1 before the first step), held
  // as the value stepped. The matrices, their factorisation and the azimuth caches above are
  // functions of it or scratch.
  State s_;
};

}  // namespace heliflex::rotor
