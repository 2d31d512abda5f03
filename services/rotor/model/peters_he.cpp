#include "heliflex/rotor/peters_he.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace heliflex::rotor {

namespace {
double dfact(int n) {  // n!!, with 0!! = (-1)!! = 1
  double r = 1;
  for (int k = n; k > 1; k -= 2) r *= k;
  return r;
}
// cos(m psi) and sin(m psi) for m = 0 .. size-1 by the angle-addition recurrence (one sin/cos).
void harmonics(double psi, std::vector<double>& c, std::vector<double>& s) {
  const double cp = std::cos(psi), sp = std::sin(psi);
  c[0] = 1, s[0] = 0;
  for (std::size_t m = 1; m < c.size(); ++m) {
    c[m] = c[m - 1] * cp - s[m - 1] * sp;
    s[m] = s[m - 1] * cp + c[m - 1] * sp;
  }
}

}  // namespace

std::pair<int, int> PetersHeInflow::for_state_count(int states) {
  switch (states) {
    case 15:
      return {4, 4};
    case 33:
      return {4, 8};
    case 47:
      return {6, 9};
    case 62:
      return {8, 10};
    case 96:
      return {8, 14};
  }
  return {-1, -1};
}

double PetersHeInflow::H(int m, int n) {
  return dfact(n + m - 1) * dfact(n - m - 1) / (dfact(n + m) * dfact(n - m));
}

double PetersHeInflow::shape(int m, int n, double r) {
  double s = 0, rq = std::pow(r, m);
  for (int q = m; q <= n - 1; q += 2, rq *= r * r) {
    const double sign = ((q - m) / 2) % 2 ? -1.0 : 1.0;
    s += rq * sign * dfact(n + q) / (dfact(q - m) * dfact(q + m) * dfact(n - q - 1));
  }
  return std::sqrt((2 * n + 1) * H(m, n)) * s;
}

double PetersHeInflow::gamma(int r, int j, int m, int n) {
  const double hh = std::sqrt(H(m, n) * H(r, j));
  if ((r + m) % 2 == 0) {
    const double sign = ((n + j - 2 * r) / 2) % 2 ? -1.0 : 1.0;
    return sign * 2.0 * std::sqrt((2.0 * n + 1) * (2.0 * j + 1)) /
           (hh * (n + j) * (n + j + 2) * ((n - j) * (n - j) - 1.0));
  }
  if (std::abs(j - n) == 1)
    return std::numbers::pi / 2 * (r > m ? 1.0 : -1.0) /
           (hh * std::sqrt((2.0 * n + 1) * (2.0 * j + 1)));
  return 0.0;
}

int PetersHeInflow::count_states(int max_m, int Q) {
  int c = 0;
  for (int m = 0; m <= max_m; ++m)
    for (int n = m + 1; n <= Q + 1; n += 2) c += m == 0 ? 1 : 2;
  return c;
}

PetersHeInflow::PetersHeInflow(double R, double omega, double rho, int max_m, int Q,
                               std::vector<double> r, std::vector<double> w, int blades,
                               double lambda0)
    : R_(R),
      omega_(omega),
      rho_(rho),
      tip_speed_(omega * R),
      r_(std::move(r)),
      width_(std::move(w)),
      blades_(blades) {
  for (int m = 0; m <= max_m; ++m)
    for (int n = m + 1; n <= Q + 1; n += 2) {
      if (m > 0 && blades > 0 && m % blades == 0) passage_.emplace_back(cos_.size(), sin_.size());
      if (m == 1 && n == 2) {
        cos12_ = static_cast<Eigen::Index>(cos_.size());
        sin12_ = static_cast<Eigen::Index>(sin_.size());
      }
      cos_.push_back({m, n});
      if (m > 0) sin_.push_back({m, n});
    }
  passage_turn_.assign(passage_.size(), {1.0, 0.0});
  const auto nc = static_cast<Eigen::Index>(cos_.size()),
             ns = static_cast<Eigen::Index>(sin_.size());
  const auto ne = static_cast<Eigen::Index>(r_.size());
  phi_.resize(ne, nc + ns);
  for (Eigen::Index e = 0; e < ne; ++e) {
    const double rb = r_[static_cast<std::size_t>(e)] / R_;
    for (Eigen::Index i = 0; i < nc; ++i) phi_(e, i) = shape(cos_[i].m, cos_[i].n, rb);
    for (Eigen::Index i = 0; i < ns; ++i) phi_(e, nc + i) = shape(sin_[i].m, sin_[i].n, rb);
  }
  coef_.resize(nc + ns);
  load_.resize(ne);
  proj_.resize(nc + ns);
  cos_m_.assign(static_cast<std::size_t>(max_m + 1), 0.0);
  cached_cos_.assign(static_cast<std::size_t>(max_m + 1), 0.0);
  cached_sin_.assign(static_cast<std::size_t>(max_m + 1), 0.0);
  sin_m_.assign(static_cast<std::size_t>(max_m + 1), 0.0);
  s_.alpha = Eigen::VectorXd::Zero(nc);
  s_.beta = Eigen::VectorXd::Zero(ns);
  s_.alpha(0) = lambda0 / std::sqrt(3.0);
  tau_c_.resize(nc), rhs_c_.resize(nc), Mc_.resize(nc);
  tau_s_.resize(ns), rhs_s_.resize(ns), Ms_.resize(ns);
  s_.prev_tau_c = Eigen::VectorXd::Zero(nc);  // sized here so that a state has one size
  s_.prev_tau_s = Eigen::VectorXd::Zero(ns);
  for (Eigen::Index i = 0; i < nc; ++i) Mc_(i) = 2.0 / std::numbers::pi * H(cos_[i].m, cos_[i].n);
  for (Eigen::Index i = 0; i < ns; ++i) Ms_(i) = 2.0 / std::numbers::pi * H(sin_[i].m, sin_[i].n);
  Lc_.resize(nc, nc), Lc_inv_.resize(nc, nc), Ac_.resize(nc, nc);
  Ls_.resize(ns, ns), Ls_inv_.resize(ns, ns), As_.resize(ns, ns);
  lu_c_ = Eigen::PartialPivLU<Eigen::MatrixXd>(nc);
  lu_s_ = Eigen::PartialPivLU<Eigen::MatrixXd>(ns);
  build_L(0.0);
}

void PetersHeInflow::build_L(double X) {
  auto entry = [X](const PetersHeState& row, const PetersHeState& col, bool cosine) {
    const int r = row.m, m = col.m, l = std::min(r, m);
    const double g = gamma(r, row.n, m, col.n);
    if (g == 0.0) return 0.0;
    const double sgn = l % 2 ? -1.0 : 1.0;
    if (cosine && r == 0) return std::pow(X, m) * g;
    const double a = std::pow(X, std::abs(m - r)), b = sgn * std::pow(X, m + r);
    return (cosine ? a + b : a - b) * g;
  };
  for (std::size_t i = 0; i < cos_.size(); ++i)
    for (std::size_t k = 0; k < cos_.size(); ++k)
      Lc_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
          entry(cos_[i], cos_[k], true);
  for (std::size_t i = 0; i < sin_.size(); ++i)
    for (std::size_t k = 0; k < sin_.size(); ++k)
      Ls_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
          entry(sin_[i], sin_[k], false);
  Lc_inv_ = Lc_.inverse();
  if (Ls_.size() > 0) Ls_inv_ = Ls_.inverse();
  s_.X = X;
}

void PetersHeInflow::factorise(double vt, double v, double odt) {
  Ac_ = Lc_inv_;
  Ac_.row(0) *= vt;
  for (Eigen::Index i = 1; i < Ac_.rows(); ++i) Ac_.row(i) *= v;
  Ac_.diagonal() += Mc_ * odt;
  lu_c_.compute(Ac_);
  if (As_.size() > 0) {
    As_ = v * Ls_inv_;
    As_.diagonal() += Ms_ * odt;
    lu_s_.compute(As_);
  }
  s_.vt = vt, s_.v = v, s_.odt = odt;
}

void PetersHeInflow::set_state(const State& s) {
  if (s.alpha.size() != s_.alpha.size() || s.beta.size() != s_.beta.size() ||
      s.prev_tau_c.size() != s_.alpha.size() || s.prev_tau_s.size() != s_.beta.size())
    throw std::invalid_argument("PetersHeInflow::set_state: state of another model");
  s_ = s;
  // The matrices and their factorisation are functions of (X, vt, v, odt): rebuilt as they were.
  build_L(s_.X);
  if (s_.odt > 0) factorise(s_.vt, s_.v, s_.odt);
  passage_dt_ = -1;                                        // recomputed from dt
  cached_psi_ = std::numeric_limits<double>::quiet_NaN();  // of the old states
}

double PetersHeInflow::lambda0() const {
  return std::sqrt(3.0) * s_.alpha(0);
}

FirstHarmonicInflow PetersHeInflow::first_harmonic() const {
  const double k = std::sqrt(7.5);  // shape(1, 2, r) = sqrt(15/2) r
  FirstHarmonicInflow f;
  f.lambda = Vec3(lambda0(), sin12_ >= 0 ? k * s_.beta(sin12_) : 0.0,
                  cos12_ >= 0 ? k * s_.alpha(cos12_) : 0.0);
  f.lambda_mean = s_.lambda_mean < 0 ? lambda0() : s_.lambda_mean;
  f.skew_x = s_.X;
  f.wind_azimuth = s_.psi_wind;
  return f;
}

double PetersHeInflow::thrust_coefficient(double T) const {
  return T / (rho_ * std::numbers::pi * R_ * R_ * tip_speed_ * tip_speed_);
}

void PetersHeInflow::copy_states(std::vector<double>& out) const {
  out.resize(cos_.size() + sin_.size());  // allocates on the first call only
  for (Eigen::Index i = 0; i < s_.alpha.size(); ++i) out[static_cast<std::size_t>(i)] = s_.alpha(i);
  for (Eigen::Index i = 0; i < s_.beta.size(); ++i)
    out[cos_.size() + static_cast<std::size_t>(i)] = s_.beta(i);
}

double PetersHeInflow::induced(int e, double rb, double psi) const {
  const auto nc = static_cast<Eigen::Index>(cos_.size());
  if (psi != cached_psi_) {  // once per azimuth (every element of a blade shares it)
    harmonics(psi, cached_cos_, cached_sin_);
    for (Eigen::Index i = 0; i < nc; ++i)
      coef_(i) =
          s_.alpha(i) * cached_cos_[static_cast<std::size_t>(cos_[static_cast<std::size_t>(i)].m)];
    for (Eigen::Index j = 0; j < s_.beta.size(); ++j)
      coef_(nc + j) =
          s_.beta(j) * cached_sin_[static_cast<std::size_t>(sin_[static_cast<std::size_t>(j)].m)];
    cached_psi_ = psi;
  }
  if (e >= 0) return phi_.row(e).dot(coef_);
  double lam = 0;
  for (Eigen::Index i = 0; i < nc; ++i) {
    const PetersHeState& st = cos_[static_cast<std::size_t>(i)];
    lam += shape(st.m, st.n, rb) * coef_(i);
  }
  for (Eigen::Index j = 0; j < s_.beta.size(); ++j) {
    const PetersHeState& st = sin_[static_cast<std::size_t>(j)];
    lam += shape(st.m, st.n, rb) * coef_(nc + j);
  }
  return lam;
}

Vec3 PetersHeInflow::at(int, int element, double r_m, double azimuth) const {
  // The shapes are tabulated at the rotor's elements; anywhere else they are evaluated.
  const bool tabulated = element >= 0 && static_cast<std::size_t>(element) < r_.size() &&
                         r_[static_cast<std::size_t>(element)] == r_m;
  const int e = tabulated ? element : -1;
  const double rb = std::min(r_m / R_, 1.0);
  return Vec3(0, 0, -induced(e, rb, azimuth - s_.psi_wind) * tip_speed_);
}

void PetersHeInflow::advance(const Vec3& u, const std::vector<double>& thrust,
                             const std::vector<double>& azimuth, double dt) {
  // Pressure coefficients from the blade elements: per blade, the element loads projected on
  // the radial shapes (Phi^T l), then weighted by cos(m psi), sin(m psi) of that blade.
  tau_c_.setZero();
  tau_s_.setZero();
  const double scale = 1.0 / (rho_ * omega_ * omega_ * R_ * R_ * R_);
  const auto ne = static_cast<Eigen::Index>(r_.size());
  for (int b = 0; b < blades_; ++b) {
    for (Eigen::Index e = 0; e < ne; ++e)
      load_(e) = thrust[static_cast<std::size_t>(b * ne + e)] * scale *
                 width_[static_cast<std::size_t>(e)] / R_;
    proj_.noalias() = phi_.transpose() * load_;  // cosine states, then sine states
    harmonics(azimuth[static_cast<std::size_t>(b)] - s_.psi_wind, cos_m_, sin_m_);
    const Eigen::Index nc = tau_c_.size();
    Eigen::Index js = 0;
    for (Eigen::Index i = 0; i < nc; ++i) {
      const int m = cos_[static_cast<std::size_t>(i)].m;
      if (m == 0) {
        tau_c_(i) += proj_(i) / (2 * std::numbers::pi);
      } else {
        tau_c_(i) += proj_(i) * cos_m_[static_cast<std::size_t>(m)] / std::numbers::pi;
        tau_s_(js) += proj_(nc + js) * sin_m_[static_cast<std::size_t>(m)] / std::numbers::pi;
        ++js;
      }
    }
  }
  // Flow parameters.
  const double mu = std::hypot(u.x(), u.y()) / tip_speed_, mu_z = u.z() / tip_speed_;
  if (mu > 0.01) s_.psi_wind = std::atan2(-u.y(), -u.x());
  // The wake skew and the mass flow are properties of the mean wake: they follow the momentum
  // inflow through a first-order lag of one revolution, so that the per-blade-passage
  // fluctuation of lambda0 does not refactor the system every step.
  const double blend = 1.0 - std::exp(-omega_ * dt / (2 * std::numbers::pi));
  s_.lambda_mean =
      s_.lambda_mean < 0 ? lambda0() : s_.lambda_mean + blend * (lambda0() - s_.lambda_mean);
  const double lm = s_.lambda_mean, lam = lm + mu_z;
  const double vt = std::max(std::sqrt(mu * mu + lam * lam), 1e-4);
  const double v = std::max((mu * mu + lam * (lam + lm)) / vt, 1e-4);
  const double chi = std::min(std::atan2(mu, std::abs(lam)), 89.0 * std::numbers::pi / 180);
  const double X = std::tan(0.5 * chi);
  const double odt = 1.0 / (omega_ * dt);
  const bool new_L = std::abs(X - s_.X) > 1e-3;
  if (new_L) build_L(X);
  if (new_L || std::abs(vt - s_.vt) > 2e-3 * vt || std::abs(v - s_.v) > 2e-3 * v || odt != s_.odt)
    factorise(vt, v, odt);
  // The forcing is the mean of this step's and the last step's pressure coefficients (the
  // trapezoidal value half a step back): the loads and the inflow are coupled explicitly (the
  // loads of a step drive the inflow of the next), and with 6 modes per DOF and the 47/62-state
  // models that coupling kept a two-step oscillation alive, so the 80 kt rotor never settled to
  // 1P (measured: trim stalled at |r| 0.1; with the mean it converges).
  if (!s_.have_prev_tau) {
    s_.prev_tau_c = tau_c_;
    s_.prev_tau_s = tau_s_;
    s_.have_prev_tau = true;
  }
  tau_c_.swap(s_.prev_tau_c);
  tau_s_.swap(s_.prev_tau_s);
  tau_c_ = 0.5 * (tau_c_ + s_.prev_tau_c);  // tau_c_ held the last step's, prev_ this step's
  tau_s_ = 0.5 * (tau_s_ + s_.prev_tau_s);
  // Blade-passage harmonics (m a multiple of the blade count): all blades load them in phase, so
  // their forcing is a pattern turning with the rotor at m/rev. The mean above is centred 1.5
  // steps before the new time that backward Euler evaluates the forcing at, and backward
  // Euler's response to it leads by half a step: a net lag of one step, m Omega dt of phase
  // (20 and 40 degrees for m = 4 and 8 at 2 ms), enough to turn those states' inflow at the
  // blades against the blades' own loading. Measured on the Bo 105 (62 states, dt 2 ms, before
  // this): induced power 7 % below the ideal in hover and 44 % below the dt -> 0 limit at 80 kt.
  // Turning each (cos, sin) pair forward by m Omega dt advances a pattern turning at m/rev by
  // the step exactly and keeps its magnitude (extrapolating the forcing instead diverged).
  // Approximation: in forward flight the part of that forcing that is not at m/rev is turned
  // too. Harmonics below the blade count see forcing that is slow in this frame and are left.
  if (dt != passage_dt_) {
    for (std::size_t i = 0; i < passage_.size(); ++i) {
      const int m = cos_[passage_[i].first].m;
      passage_turn_[i] = {std::cos(m * omega_ * dt), std::sin(m * omega_ * dt)};
    }
    passage_dt_ = dt;
  }
  for (std::size_t i = 0; i < passage_.size(); ++i) {
    const auto ic = static_cast<Eigen::Index>(passage_[i].first);
    const auto is = static_cast<Eigen::Index>(passage_[i].second);
    const double c = passage_turn_[i].first, sn = passage_turn_[i].second;
    const double tc = tau_c_(ic), ts = tau_s_(is);
    tau_c_(ic) = tc * c - ts * sn;
    tau_s_(is) = ts * c + tc * sn;
  }
  rhs_c_ = Mc_.cwiseProduct(s_.alpha) * odt + 0.5 * tau_c_;
  s_.alpha = lu_c_.solve(rhs_c_);
  if (s_.beta.size() > 0) {
    rhs_s_ = Ms_.cwiseProduct(s_.beta) * odt + 0.5 * tau_s_;
    s_.beta = lu_s_.solve(rhs_s_);
  }
  cached_psi_ = std::numeric_limits<double>::quiet_NaN();  // the weighted states changed
}

}  // namespace heliflex::rotor
