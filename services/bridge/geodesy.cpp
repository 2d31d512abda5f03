#include "heliflex/geodesy.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace heliflex::geo {

double prime_vertical_radius(double latitude) {
  const double s = std::sin(latitude);
  return kWgs84A / std::sqrt(1 - kWgs84E2 * s * s);
}

double meridian_radius(double latitude) {
  const double s = std::sin(latitude);
  const double w = 1 - kWgs84E2 * s * s;
  return kWgs84A * (1 - kWgs84E2) / (w * std::sqrt(w));
}

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g) {
  const double n = prime_vertical_radius(g.latitude);
  const double cl = std::cos(g.latitude), sl = std::sin(g.latitude);
  return {(n + g.height) * cl * std::cos(g.longitude), (n + g.height) * cl * std::sin(g.longitude),
          (n * (1 - kWgs84E2) + g.height) * sl};
}

Geodetic geodetic_from_ecef(const Eigen::Vector3d& e) {
  Geodetic g;
  const double p = std::hypot(e.x(), e.y());
  g.longitude = std::atan2(e.y(), e.x());
  if (p < 1e-9) {  // on the polar axis
    g.latitude = std::copysign(std::numbers::pi / 2, e.z());
    g.height = std::abs(e.z()) - kWgs84A * (1 - kWgs84F);
    return g;
  }
  // phi = atan(z / (p (1 - e2 N / (N + h)))), iterated from h = 0.
  double lat = std::atan2(e.z(), p * (1 - kWgs84E2));
  double h = 0;
  for (int i = 0; i < 20; ++i) {
    const double n = prime_vertical_radius(lat);
    const double cl = std::cos(lat);
    h = std::abs(cl) > 1e-6 ? p / cl - n : std::abs(e.z()) - n * (1 - kWgs84E2);
    const double next = std::atan2(e.z(), p * (1 - kWgs84E2 * n / (n + h)));
    const bool done = std::abs(next - lat) < 1e-14;
    lat = next;
    if (done) break;
  }
  g.latitude = lat;
  const double n = prime_vertical_radius(lat);
  g.height =
      std::abs(std::cos(lat)) > 1e-6 ? p / std::cos(lat) - n : std::abs(e.z()) - n * (1 - kWgs84E2);
  return g;
}

Eigen::Matrix3d ned_to_ecef(double latitude, double longitude) {
  const double sl = std::sin(latitude), cl = std::cos(latitude);
  const double so = std::sin(longitude), co = std::cos(longitude);
  Eigen::Matrix3d r;
  r.col(0) << -sl * co, -sl * so, cl;   // north
  r.col(1) << -so, co, 0;               // east
  r.col(2) << -cl * co, -cl * so, -sl;  // down
  return r;
}

Euler321 euler321(const Eigen::Matrix3d& r) {
  Euler321 e;
  e.theta = -std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  e.phi = std::atan2(r(2, 1), r(2, 2));
  e.psi = std::atan2(r(1, 0), r(0, 0));
  return e;
}

GlobePose globe_pose(const Origin& o, const Eigen::Vector3d& x, const Eigen::Quaterniond& q,
                     const Eigen::Vector3d& v) {
  // The run's earth axes to true north-east-down: a turn by the heading about down.
  const Eigen::Matrix3d run_to_true =
      Eigen::AngleAxisd(o.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ned = run_to_true * x;
  GlobePose pose;
  pose.position.height = o.elevation - x.z();
  pose.position.latitude =
      o.latitude + ned.x() / (meridian_radius(o.latitude) + pose.position.height);
  pose.position.longitude =
      o.longitude +
      ned.y() / ((prime_vertical_radius(o.latitude) + pose.position.height) * std::cos(o.latitude));
  pose.position.longitude = std::remainder(pose.position.longitude, 2 * std::numbers::pi);
  pose.body_to_ned = run_to_true * q.normalized().toRotationMatrix();
  pose.velocity_ned = run_to_true * v;
  return pose;
}

}  // namespace heliflex::geo
