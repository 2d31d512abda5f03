#include "heliflex/rotor/uniform_inflow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace heliflex::rotor {

UniformInflow::UniformInflow(double R, double omega, double rho, double lambda0)
    : radius_(R), omega_(omega), rho_(rho), tip_speed_(omega * R), lambda0_(lambda0) {}

double UniformInflow::thrust_coefficient(double T) const {
  return T / (rho_ * std::numbers::pi * radius_ * radius_ * tip_speed_ * tip_speed_);
}

void UniformInflow::advance(const Vec3& u_o, double T, double dt) {
  constexpr double kM = 128.0 / (75.0 * std::numbers::pi);
  const double mu = std::hypot(u_o.x(), u_o.y()) / tip_speed_;
  const double mu_z = u_o.z() / tip_speed_;  // climbing (hub moving up) adds inflow
  const double vt = std::sqrt(mu * mu + (lambda0_ + mu_z) * (lambda0_ + mu_z));
  lambda0_ += dt * omega_ / kM * (thrust_coefficient(T) - 2.0 * vt * lambda0_);
  if (mu > 0.01) wind_azimuth_ = std::atan2(-u_o.y(), -u_o.x());
  const double chi =
      std::min(std::atan2(mu, std::abs(lambda0_ + mu_z)), 89.0 * std::numbers::pi / 180);
  skew_x_ = std::tan(0.5 * chi);
}

FirstHarmonicInflow UniformInflow::first_harmonic() const {
  FirstHarmonicInflow f;
  f.lambda = Vec3(lambda0_, 0, 0);
  f.lambda_mean = lambda0_;
  f.skew_x = skew_x_;
  f.wind_azimuth = wind_azimuth_;
  return f;
}

}  // namespace heliflex::rotor
