#include "heliflex/rotor/wake_curvature.hpp"

#include <algorithm>
#include <numbers>

namespace heliflex::rotor {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kSeaLevelDensity = 1.225;  // kg/m^3, ISA: the reference of equivalent airspeed
constexpr double kKnot = 0.514444;          // m/s
}  // namespace

WakeCurvature::WakeCurvature(const InducedVelocity& base, double R, double omega, double rho,
                             double fixed_kr)
    : base_(base), R_(R), omega_(omega), tip_speed_(omega * R), fixed_kr_(fixed_kr) {
  rho_ratio_sqrt_ = std::sqrt(rho / kSeaLevelDensity);
}

double WakeCurvature::scheduled_kr(double eas) {
  const double kt = eas / kKnot;
  if (kt <= 20) return 1.5;
  if (kt >= 40) return 0.0;
  return 1.5 * (40 - kt) / 20;
}

Eigen::Matrix3d WakeCurvature::L_tilde(double X) {
  Eigen::Matrix3d L;
  const double c = 15 * kPi * X / 64;
  L << 0.5, 0, -c, 0, 2 * (1 + X * X), 0, c, 0, 2 * (1 - X * X);
  return L;
}

Eigen::Matrix3d WakeCurvature::delta_L(double kr, double kc, double ks, double X, double mu) {
  Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
  // dL1 (with its (1,2), (1,3) entries: choice 1)
  d(1, 0) += ks / 2;
  d(2, 0) += kc / 2;
  d(0, 1) += ks / 2;
  d(0, 2) += kc / 2;
  // dL2
  d(1, 0) += 0.75 * ks * X * X;
  d(2, 0) -= 0.75 * kc * X * X;
  // dL3
  d(1, 0) += 1.25 * mu * kc * X;
  d(1, 1) += -2.5 * kc * X - 1.5 * mu * ks * (1 + 1.5 * X * X);
  d(1, 2) += -2.5 * ks * X;
  d(2, 0) += 1.25 * mu * ks * X;
  d(2, 1) += -2.5 * ks * X - 1.5 * mu * kc * (1 - 1.5 * X * X);
  d(2, 2) += -0.3 * kc * X;
  return kr * d;
}

Vec3 WakeCurvature::at(int blade, int element, double r_m, double azimuth) const {
  Vec3 v = base_.at(blade, element, r_m, azimuth);
  if (azimuth != cached_psi_) {  // once per azimuth (every element of a blade shares it)
    cached_cos_ = std::cos(azimuth - s_.wind_azimuth);
    cached_sin_ = std::sin(azimuth - s_.wind_azimuth);
    cached_psi_ = azimuth;
  }
  const double rb = std::min(r_m / R_, 1.0);
  v.z() -=
      (s_.delta(0) + rb * (s_.delta(1) * cached_sin_ + s_.delta(2) * cached_cos_)) * tip_speed_;
  return v;
}

void WakeCurvature::advance(const Vec3& u, const Vec3& w, double beta1c, double beta1s,
                            const FirstHarmonicInflow& lu, double dt) {
  const double dpsi = omega_ * dt;
  // Tip-path-plane flapping rates (rad/s) by a backward difference.
  const double b1c_dot = s_.have_prev_beta ? (beta1c - s_.prev_beta1c) / dt : 0.0;
  const double b1s_dot = s_.have_prev_beta ? (beta1s - s_.prev_beta1s) / dt : 0.0;
  s_.prev_beta1c = beta1c, s_.prev_beta1s = beta1s, s_.have_prev_beta = true;
  // The disc's angular rate in O (x aft, y starboard): the frame's plus the tilt rate of the
  // plane z = beta1c x + beta1s y (about x by beta1s, about y by -beta1c); then in wind axes.
  const double wx = w.x() + b1s_dot, wy = w.y() - b1c_dot;
  s_.wind_azimuth = lu.wind_azimuth;
  const double cw = std::cos(s_.wind_azimuth), sw = std::sin(s_.wind_azimuth);
  const double wx_w = cw * wx + sw * wy, wy_w = -sw * wx + cw * wy;
  // Roll rate p is about the forward axis, -x: p - beta1s' = -wx_w; q - beta1c' = wy_w.
  const double mu = std::hypot(u.x(), u.y()) / tip_speed_, mu_z = u.z() / tip_speed_;
  const double lam = lu.lambda_mean + mu_z;
  const double lam_m = std::max(lam, 0.001);
  const double kc_qs = wy_w / omega_ / lam_m, ks_qs = -wx_w / omega_ / lam_m;
  const double vt = std::max(std::sqrt(mu * mu + lam * lam), 1e-4);
  const double v = std::max((mu * mu + lam * (lam + lu.lambda_mean)) / vt, 1e-4);
  const double blend = 1.0 - std::exp(-15 * kPi * vt / 32 * dpsi);
  s_.kappa_c += blend * (kc_qs - s_.kappa_c);
  s_.kappa_s += blend * (ks_qs - s_.kappa_s);
  s_.kr = std::isnan(fixed_kr_) ? scheduled_kr(u.norm() * rho_ratio_sqrt_) : fixed_kr_;
  // The added inflow: M ddelta/dpsi + Vm L~^-1 delta = Vm L~^-1 dL L~^-1 lambda_u, backward
  // Euler in psi.
  const Eigen::Matrix3d Linv = L_tilde(lu.skew_x).inverse();
  Eigen::Matrix3d A = Linv;
  A.row(0) *= vt;
  A.row(1) *= v;
  A.row(2) *= v;
  const Eigen::Vector3d M(128.0 / (75 * kPi), 16.0 / (45 * kPi), 16.0 / (45 * kPi));
  const Eigen::Vector3d rhs =
      M.cwiseProduct(s_.delta) / dpsi +
      A * (delta_L(s_.kr, s_.kappa_c, s_.kappa_s, lu.skew_x, mu) * (Linv * lu.lambda));
  Eigen::Matrix3d S = A;
  S.diagonal() += M / dpsi;
  s_.delta = S.partialPivLu().solve(rhs);
  cached_psi_ = std::numeric_limits<double>::quiet_NaN();
}

void WakeCurvature::set_state(const State& s) {
  s_ = s;
  cached_psi_ = std::numeric_limits<double>::quiet_NaN();  // the cache is of the old state
}

}  // namespace heliflex::rotor
