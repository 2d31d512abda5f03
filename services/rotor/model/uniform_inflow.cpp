#include "heliflex/rotor/uniform_inflow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace heliflex::rotor {

UniformInflow::UniformInflow(double R, double omega, double rho, double lambda0)
    : radius_(R), omega_(omega), rho_(rho), tip_speed_(omega * R) {
  s_.lambda0 = lambda0;
}

double UniformInflow::thrust_coefficient(double T) const {
  return T / (rho_ * std::numbers::pi * radius_ * radius_ * tip_speed_ * tip_speed_);
}

void UniformInflow::advance(const Vec3& u_o, double T, double dt) {
  constexpr double kM = 128.0 / (75.0 * std::numbers::pi);
  const double mu = std::hypot(u_o.x(), u_o.y()) / tip_speed_;
  const double mu_z = u_o.z() / tip_speed_;  // climbing (hub moving up) adds inflow
  const double vt = std::sqrt(mu * mu + (s_.lambda0 + mu_z) * (s_.lambda0 + mu_z));
  s_.lambda0 += dt * omega_ / kM * (thrust_coefficient(T) - 2.0 * vt * s_.lambda0);
  // Kept for first_harmonic(), which only the wake curvature asks for: no trigonometry here.
  s_.mu = mu, s_.mu_z = mu_z;
  if (mu > 0.01) s_.wind = {-u_o.x(), -u_o.y()};
}

FirstHarmonicInflow UniformInflow::first_harmonic() const {
  FirstHarmonicInflow f;
  f.lambda = Vec3(s_.lambda0, 0, 0);
  f.lambda_mean = s_.lambda0;
  const double chi =
      std::min(std::atan2(s_.mu, std::abs(s_.lambda0 + s_.mu_z)), 89.0 * std::numbers::pi / 180);
  f.skew_x = std::tan(0.5 * chi);
  f.wind_azimuth = std::atan2(s_.wind[1], s_.wind[0]);  // 0 before the first wind
  return f;
}

}  // namespace heliflex::rotor
