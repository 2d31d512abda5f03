#include "heliflex/flight_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace heliflex {

RigidBodyMatrix rigid_body_matrix(const Eigen::Matrix<double, 6, 6>& A, const RigidBodyTrim& t) {
  enum { u, v, w, p, q, r, phi, theta };
  RigidBodyMatrix M = RigidBodyMatrix::Zero();
  M.topLeftCorner<6, 6>() = A;
  const double U = t.velocity.x(), V = t.velocity.y(), W = t.velocity.z(), g = t.gravity;
  // -omega x V
  M(u, q) += -W;
  M(u, r) += V;
  M(v, r) += -U;
  M(v, p) += W;
  M(w, p) += -V;
  M(w, q) += U;
  // gravity in fus axes: g (-sin theta, cos theta sin phi, cos theta cos phi)
  const double sth = std::sin(t.pitch), cth = std::cos(t.pitch);
  const double sph = std::sin(t.roll), cph = std::cos(t.roll);
  M(u, theta) += -g * cth;
  M(v, phi) += g * cth * cph;
  M(v, theta) += -g * sth * sph;
  M(w, phi) += -g * cth * sph;
  M(w, theta) += -g * sth * cph;
  // Euler-angle kinematics at zero trim rates
  const double tth = sth / cth;
  M(phi, p) = 1;
  M(phi, q) = sph * tth;
  M(phi, r) = cph * tth;
  M(theta, q) = cph;
  M(theta, r) = -sph;
  return M;
}

FlightModes rigid_body_modes(const RigidBodyMatrix& M) {
  const Eigen::EigenSolver<RigidBodyMatrix> es(M, false);
  FlightModes out;
  if (es.info() != Eigen::Success) return out;
  const auto& ev = es.eigenvalues();
  for (int i = 0; i < 8; ++i) {
    const std::complex<double> l = ev(i);
    if (l.imag() < 0) continue;  // its conjugate stands for the pair
    FlightMode m;
    m.eigenvalue = l;
    m.oscillatory = l.imag() > 0;
    if (m.oscillatory) m.period_s = 2 * M_PI / l.imag();
    const double mag = std::abs(l);
    m.damping_ratio = mag > 0 ? -l.real() / mag : 0;
    if (l.real() < 0) m.time_to_half_s = std::log(2.0) / -l.real();
    if (l.real() > 0) m.time_to_double_s = std::log(2.0) / l.real();
    out.modes[static_cast<std::size_t>(out.count++)] = m;
  }
  std::sort(out.modes.begin(), out.modes.begin() + out.count,
            [](const FlightMode& a, const FlightMode& b) {
              return a.eigenvalue.real() > b.eigenvalue.real();
            });
  return out;
}

}  // namespace heliflex
