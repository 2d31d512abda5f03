// The rigid-body modes about a trim (services/models/heliflex/flight_modes.hpp) against closed
// forms and against the nonlinear equations of motion.
#include "heliflex/flight_modes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>

#include "heliflex/airframe/airframe.hpp"
#include "heliflex/trim_report.hpp"

namespace heliflex {
namespace {

// Pitch-heave alone (only Zw, Mw, Mq; level, wings-level trim at speed U): the (w, q) pair is
// exactly the roots of lambda^2 - (Zw + Mq) lambda + (Zw Mq - Mw U) = 0, the classical
// pitch-heave approximation (Padfield, Helicopter Flight Dynamics, 2nd ed., chapter 4), and
// every other eigenvalue is 0 (u, theta and the lateral states do not feed back).
FlightModes pitch_heave(double Zw, double Mw, double Mq, double U) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A(2, 2) = Zw;
  A(4, 2) = Mw;
  A(4, 4) = Mq;
  RigidBodyTrim t;
  t.velocity = {U, 0, 0};
  return rigid_body_modes(rigid_body_matrix(A, t));
}

TEST(FlightModes, PitchHeaveUnstableIsTheRealRootsOfItsCharacteristicEquation) {
  // The Bo 105's values at 80 kt (paper's Table 1 analysis: Zw -0.944, Mw 0.135, Mq -4.218).
  const double Zw = -0.944, Mw = 0.135, Mq = -4.218, U = 41.15;
  const double b = -(Zw + Mq), c = Zw * Mq - Mw * U;
  ASSERT_LT(c, 0.0);  // one root positive
  const double r1 = (-b + std::sqrt(b * b - 4 * c)) / 2, r2 = (-b - std::sqrt(b * b - 4 * c)) / 2;
  const FlightModes m = pitch_heave(Zw, Mw, Mq, U);
  ASSERT_GE(m.count, 2);
  EXPECT_NEAR(m.modes[0].eigenvalue.real(), r1, 1e-9);
  EXPECT_FALSE(m.modes[0].oscillatory);
  EXPECT_NEAR(m.modes[0].time_to_double_s, std::log(2.0) / r1, 1e-9);
  EXPECT_NEAR(m.modes[m.count - 1].eigenvalue.real(), r2, 1e-9);
  EXPECT_NEAR(m.modes[m.count - 1].time_to_half_s, std::log(2.0) / -r2, 1e-9);
  for (int i = 1; i + 1 < m.count; ++i)
    EXPECT_LT(std::abs(m.modes[static_cast<std::size_t>(i)].eigenvalue), 1e-6) << i;
}

TEST(FlightModes, PitchHeaveStableIsAComplexPairWithItsPeriodAndDamping) {
  const double Zw = -0.944, Mw = -0.2, Mq = -4.218, U = 41.15;
  const double b = -(Zw + Mq), c = Zw * Mq - Mw * U;
  ASSERT_LT(b * b - 4 * c, 0.0);
  const double re = -b / 2, im = std::sqrt(4 * c - b * b) / 2;
  const FlightModes m = pitch_heave(Zw, Mw, Mq, U);
  const FlightMode* pair = nullptr;
  for (int i = 0; i < m.count; ++i)
    if (m.modes[static_cast<std::size_t>(i)].oscillatory)
      pair = &m.modes[static_cast<std::size_t>(i)];
  ASSERT_NE(pair, nullptr);
  EXPECT_NEAR(pair->eigenvalue.real(), re, 1e-9);
  EXPECT_NEAR(pair->eigenvalue.imag(), im, 1e-9);
  EXPECT_NEAR(pair->period_s, 2 * M_PI / im, 1e-9);
  EXPECT_NEAR(pair->damping_ratio, b / (2 * std::sqrt(c)), 1e-9);  // 2 zeta omega_n = b
  // A pair is listed once: 8 eigenvalues, 7 modes.
  EXPECT_EQ(m.count, 7);
}

// With no aerodynamic derivatives (A = 0), the matrix is the Jacobian of the nonlinear rigid
// body's equations: dV/dt = g_body(phi, theta) - omega x V, the Euler-angle rates, d omega/dt
// = 0 to first order about omega = 0 (the gyroscopic terms are quadratic in omega). Gravity in
// fus axes is taken from the airframe's own rotation (airframe::from_euler), not from the
// formulas under test; the Jacobian by central differences.
TEST(FlightModes, KinematicAndGravityTermsAreTheNonlinearEquationsLinearised) {
  RigidBodyTrim t;
  t.velocity = {38.0, 1.5, -2.5};
  t.pitch = -0.12;
  t.roll = 0.2;
  const RigidBodyMatrix M = rigid_body_matrix(Eigen::Matrix<double, 6, 6>::Zero(), t);
  using X = Eigen::Matrix<double, 8, 1>;
  auto f = [&](const X& x) {
    const Eigen::Vector3d V = x.head<3>(), w = x.segment<3>(3);
    const double phi = x(6), theta = x(7);
    const Eigen::Quaterniond q = airframe::from_euler(phi, theta, 0.0);
    const Eigen::Vector3d g = q.conjugate() * Eigen::Vector3d(0, 0, t.gravity);
    X d = X::Zero();
    d.head<3>() = g - w.cross(V);
    d(6) = w(0) + (w(1) * std::sin(phi) + w(2) * std::cos(phi)) * std::tan(theta);
    d(7) = w(1) * std::cos(phi) - w(2) * std::sin(phi);
    return d;
  };
  X x0;
  x0 << t.velocity, 0, 0, 0, t.roll, t.pitch;
  const double h = 1e-6;
  for (int j = 0; j < 8; ++j) {
    X xp = x0, xm = x0;
    xp(j) += h;
    xm(j) -= h;
    const X col = (f(xp) - f(xm)) / (2 * h);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(M(i, j), col(i), 1e-6) << "row " << i << " col " << j;
  }
}

// report.json's "modes": the most unstable first, a pair once with its period.
TEST(FlightModes, ReportListsTheModesMostUnstableFirst) {
  Derivatives d;
  d.A.setZero();
  d.B.setZero();
  d.A(2, 2) = -0.944;
  d.A(4, 2) = -0.2;
  d.A(4, 4) = -4.218;
  d.A(3, 3) = -8.0;  // a roll subsidence
  d.about.velocity = {41.15, 0, 0};
  const nlohmann::json j = derivatives_json(d, 0.0);
  ASSERT_TRUE(j.contains("modes"));
  const auto& modes = j["modes"];
  ASSERT_EQ(modes.size(), 7u);
  for (std::size_t i = 1; i < modes.size(); ++i)
    EXPECT_GE(modes[i - 1]["real"].get<double>(), modes[i]["real"].get<double>());
  int pairs = 0;
  for (const auto& m : modes)
    if (m.contains("period_s")) {
      ++pairs;
      EXPECT_GT(m["imag"].get<double>(), 0.0);
      EXPECT_TRUE(m.contains("time_to_half_s"));
    }
  EXPECT_EQ(pairs, 1);
  EXPECT_NEAR(modes.back()["real"].get<double>(), -8.0, 1e-9);
}

}  // namespace
}  // namespace heliflex
