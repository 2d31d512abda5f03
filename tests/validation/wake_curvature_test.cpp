// Wake curvature (services/rotor/model/heliflex/rotor/wake_curvature.hpp), a reconstruction of
// Zhao, Prasad & Peters (2004) from the public implementations transcribed in
// docs/wake-curvature.md. Checked here:
//  * the hover limit that the sources and Keller (JAHS 41(4), 1996) state: in steady hover
//    delta lambda_1c = K_R (q - beta1c') / Omega and delta lambda_1s = K_R (p - beta1s') / Omega;
//  * source B's K_R schedule;
//  * the claim of the header that the added-inflow form is, in the steady state, exactly the
//    distorted 3-state Pitt-Peters model (solved directly here), and close to it in a transient;
//  * in the Bo 105 rotor, in hover with a steady pitch rate, the hover limit with the rotor's own
//    flapping and inflow, and the lateral flapping that the distortion adds against the
//    classical closed form of a spring-restrained flapping blade (Johnson, Helicopter Theory,
//    section 9.2 / Padfield 2007, section 3.2: beta'' + (gamma/8) beta' + nu^2 beta = forcing).
#include "heliflex/rotor/wake_curvature.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "heliflex/models.hpp"
#include "heliflex/rotor/rotor_role.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex {
namespace {

using rotor::FirstHarmonicInflow;
using rotor::Vec3;
using rotor::WakeCurvature;

class ZeroInflow final : public rotor::InducedVelocity {
 public:
  Vec3 at(int, int, double, double) const override { return Vec3::Zero(); }
};

constexpr double kR = 4.91, kOmega = 44.4, kRho = 1.225;

TEST(WakeCurvature, HoverSteadyLimitIsKrTimesTipPathPlaneRate) {
  ZeroInflow base;
  WakeCurvature wc(base, kR, kOmega, kRho);
  FirstHarmonicInflow lu;
  lu.lambda = Vec3(0.05, 0, 0);
  lu.lambda_mean = 0.05;
  const double p = 0.08, q = 0.15;               // rad/s, body roll and pitch rate
  const double b1c_dot = 0.03, b1s_dot = -0.02;  // rad/s, tip-path-plane flapping rates
  const Vec3 rates_o(-p, q, 0);                  // O: x aft, y starboard, z up
  const double dt = 0.002;
  for (int k = 0; k < 20000; ++k)  // 40 s: many times the curvature lag (about 2 revolutions)
    wc.advance(Vec3::Zero(), rates_o, b1c_dot * k * dt, b1s_dot * k * dt, lu, dt);
  EXPECT_DOUBLE_EQ(wc.kr(), 1.5);
  const double want_c = 1.5 * (q - b1c_dot) / kOmega, want_s = 1.5 * (p - b1s_dot) / kOmega;
  EXPECT_NEAR(wc.distortion()(2), want_c, 1e-3 * std::abs(want_c));
  EXPECT_NEAR(wc.distortion()(1), want_s, 1e-3 * std::abs(want_s));
  EXPECT_NEAR(wc.distortion()(0), 0.0, 1e-9);  // no mean inflow change in hover
  // The induced velocity it adds: lambda1c r cos(psi), positive down, at the tip over the tail.
  EXPECT_NEAR(wc.at(0, -1, kR, 0.0).z(), -want_c * kOmega * kR, 1e-3 * std::abs(want_c) * 218);
}

TEST(WakeCurvature, GainScheduleOfSourceB) {
  const double kt = 0.514444;
  EXPECT_DOUBLE_EQ(WakeCurvature::scheduled_kr(0), 1.5);
  EXPECT_DOUBLE_EQ(WakeCurvature::scheduled_kr(20 * kt), 1.5);
  EXPECT_DOUBLE_EQ(WakeCurvature::scheduled_kr(30 * kt), 0.75);
  EXPECT_DOUBLE_EQ(WakeCurvature::scheduled_kr(40 * kt), 0.0);
  EXPECT_DOUBLE_EQ(WakeCurvature::scheduled_kr(80 * kt), 0.0);
  // Equivalent airspeed: at half the sea-level density, 20 kt true is 14.1 kt equivalent.
  ZeroInflow base;
  WakeCurvature wc(base, kR, kOmega, kRho / 2);
  wc.advance(Vec3(-30 * kt, 0, 0), Vec3::Zero(), 0, 0, FirstHarmonicInflow{}, 0.002);
  EXPECT_NEAR(wc.kr(), 1.5 * (40 - 30 / std::sqrt(2.0)) / 20, 1e-9);
}

// The distorted 3-state Pitt-Peters model of sources A and B, with B's ordering, integrated
// directly: M dl/dpsi + Vm (L~ + dL)^-1 l = tau.
TEST(WakeCurvature, AddedInflowIsTheDistortedPittPetersModel) {
  const double mu = 0.03, lam = 0.045, X = std::tan(0.5 * std::atan2(mu, lam));
  const double vt = std::hypot(mu, lam), v = (mu * mu + lam * 2 * lam) / vt;
  const Eigen::Vector3d tau(0.005, -0.0003, 0.0002);
  const Eigen::Matrix3d Lt = WakeCurvature::L_tilde(X);
  const Eigen::Vector3d Vm(vt, v, v);
  const Eigen::Vector3d M(128.0 / (75 * std::numbers::pi), 16.0 / (45 * std::numbers::pi),
                          16.0 / (45 * std::numbers::pi));
  FirstHarmonicInflow lu;
  lu.lambda = Lt * Vm.cwiseInverse().cwiseProduct(tau);  // the undistorted steady state
  lu.lambda_mean = lam;
  lu.skew_x = X;
  ZeroInflow base;
  WakeCurvature wc(base, kR, kOmega, kRho, 1.5);
  const Vec3 u(-mu * kOmega * kR, 0, 0);  // edgewise, no climb: lambda_mean is the mass flow
  const Vec3 rates_o(-0.3, 0.4, 0);       // rad/s: kappa about 0.1-0.2
  const double dt = 0.002, dpsi = kOmega * dt;
  Eigen::Vector3d full = lu.lambda;  // the distorted model, from the undistorted steady state
  double worst_transient = 0;
  for (int k = 0; k < 6000; ++k) {
    wc.advance(u, rates_o, 0, 0, lu, dt);
    const Eigen::Matrix3d D =
        WakeCurvature::delta_L(1.5, wc.kappa_c(), wc.kappa_s(), X, mu);  // the same kappa
    const Eigen::Matrix3d A = Vm.asDiagonal() * (Lt + D).inverse();
    Eigen::Matrix3d S = A;
    S.diagonal() += M / dpsi;
    full = S.partialPivLu().solve(M.cwiseProduct(full) / dpsi + tau);
    worst_transient =
        std::max(worst_transient, (full - lu.lambda - wc.distortion()).cwiseAbs().maxCoeff());
  }
  const Eigen::Vector3d exact =
      (Lt + WakeCurvature::delta_L(1.5, wc.kappa_c(), wc.kappa_s(), X, mu)) *
          Vm.cwiseInverse().cwiseProduct(tau) -
      lu.lambda;
  const double scale = exact.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 1e-4);  // the distortion is not negligible here
  EXPECT_LT((wc.distortion() - exact).cwiseAbs().maxCoeff(), 1e-6 * scale)
      << "added " << wc.distortion().transpose() << ", exact " << exact.transpose();
  EXPECT_LT((full - lu.lambda - exact).cwiseAbs().maxCoeff(), 1e-6 * scale);
  // First order in dL: during the transient the two differ by a few per cent of the result.
  EXPECT_LT(worst_transient, 0.05 * scale) << "worst " << worst_transient << " of " << scale;
  std::printf("distortion %.5f %.5f %.5f; worst transient difference %.2f %% of it\n", exact(0),
              exact(1), exact(2), 100 * worst_transient / scale);
}

// The Bo 105 rotor alone in hover (its own inflow and flapping), the shaft pitching nose up at a
// steady rate: after the flapping and the curvature lag have settled, the distortion it carries.
struct PitchingHover {
  double delta1c = 0, delta1s = 0, kr = 0;        // means over the last revolution
  double beta1c = 0, beta1s = 0, beta1c_dot = 0;  // rad, rad/s
};
PitchingHover pitching_hover(const std::string& fidelity, double q) {
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 0, altitude_m: 0}\n"
      "fidelity: " +
          fidelity + "\nrun: {dt_s: 0.002, duration_s: 1}\n",
      "hover-pitch.yaml");
  auto model = make_rotor_model(s);
  auto& role = dynamic_cast<rotor::RotorRole&>(*model);
  RotorOutput out = model->make_output();
  ControlSample c;
  c.theta0 = 12.0 * std::numbers::pi / 180;
  AirframeSample a;
  a.rates = {0, q, 0};
  const double dt = s.dt_s, rev = 2 * std::numbers::pi / kOmega;
  const int n = static_cast<int>(std::lround(6.0 / dt)), last = static_cast<int>(rev / dt);
  // Means over the last revolution and the one before (the multiblade flapping of four blades
  // carries a 4P ripple; the rate is the change of the means).
  PitchingHover h;
  double b1c_before = 0;
  for (int k = 0; k < n; ++k) {
    model->step(c, a, k, k * dt, dt, out);
    if (k >= n - 2 * last && k < n - last) b1c_before += out.state.multiblade[1] / last;
    if (k < n - last) continue;
    if (const auto* wc = role.wake_curvature()) {
      h.delta1c += wc->distortion()(2) / last;
      h.delta1s += wc->distortion()(1) / last;
      h.kr = wc->kr();
    }
    h.beta1c += out.state.multiblade[1] / last;
    h.beta1s += out.state.multiblade[2] / last;
  }
  h.beta1c_dot = (h.beta1c - b1c_before) / (last * dt);
  return h;
}

TEST(WakeCurvature, Bo105HoverPitchRateHoverLimitAndFlapping) {
  const double q = 0.1;  // rad/s
  for (const char* inflow : {"uniform", "33"}) {
    const std::string f = std::string("{modes_per_dof: 3, elements: 20, inflow_states: ") + inflow;
    const PitchingHover off = pitching_hover(f + "}", q);
    const PitchingHover on = pitching_hover(f + ", wake_distortion: curvature}", q);
    const double want = on.kr * (q - on.beta1c_dot) / kOmega;
    const double dbc = on.beta1c - off.beta1c, dbs = on.beta1s - off.beta1s;
    std::printf(
        "%s: delta1c %.6f (K_R (q - b1c')/Omega %.6f), delta1s %.6f; beta1c %.4f -> "
        "%.4f, beta1s %.4f -> %.4f deg\n",
        inflow, on.delta1c, want, on.delta1s, off.beta1c * 180 / M_PI, on.beta1c * 180 / M_PI,
        off.beta1s * 180 / M_PI, on.beta1s * 180 / M_PI);
    EXPECT_DOUBLE_EQ(on.kr, 1.5);
    // Uniform inflow: 1 %. Peters-He: its mean inflow and the four blades' multiblade flapping
    // carry a 4P ripple through the curvature's forcing; 3 %.
    const bool uniform = std::string(inflow) == "uniform";
    EXPECT_NEAR(on.delta1c, want, (uniform ? 0.01 : 0.03) * want) << inflow;
    EXPECT_LT(std::abs(on.delta1s), 0.02 * want) << inflow;
    if (!uniform) continue;  // Peters-He's own first-harmonic states answer the change too
    // The flapping the added inflow lambda1c r cos(psi) drives, against the spring-restrained
    // blade: beta'' + (gamma/8) beta' + nu^2 beta = -(gamma/8) lambda1c cos(psi), so
    // beta1c = F (nu^2 - 1) / D, beta1s = F (gamma/8) / D, F = -(gamma/8) lambda1c,
    // D = (nu^2 - 1)^2 + (gamma/8)^2; Bo 105: gamma 5.1, nu 1.12 (bo105.md). An equivalent
    // rigid blade (no root cut-out, tip loss or elastic modes): 15 % and 15 deg.
    const double g8 = 5.1 / 8, nu2 = 1.12 * 1.12 - 1, D = nu2 * nu2 + g8 * g8;
    const double F = -g8 * on.delta1c, bc = F * nu2 / D, bs = F * g8 / D;
    std::printf("  added flapping %.4f, %.4f deg; spring-restrained blade %.4f, %.4f deg\n",
                dbc * 180 / M_PI, dbs * 180 / M_PI, bc * 180 / M_PI, bs * 180 / M_PI);
    EXPECT_NEAR(std::hypot(dbc, dbs), std::hypot(bc, bs), 0.15 * std::hypot(bc, bs));
    EXPECT_NEAR(std::atan2(dbc, dbs), std::atan2(bc, bs), 15 * M_PI / 180);
  }
}

}  // namespace
}  // namespace heliflex
