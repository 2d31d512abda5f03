#include "heliflex/messages.hpp"

#include <cmath>

namespace heliflex {

namespace {
template <std::size_t N>
bool finite(const std::array<double, N>& a) {
  for (double x : a)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

bool all_finite(const ControlSample& c) {
  return std::isfinite(c.t) && std::isfinite(c.theta0) && std::isfinite(c.theta1s) &&
         std::isfinite(c.theta1c) && std::isfinite(c.theta0tr) && finite(c.aux);
}
bool all_finite(const AirframeSample& a) {
  return std::isfinite(a.t) && finite(a.position) && finite(a.velocity) && finite(a.rates) &&
         finite(a.quaternion) && finite(a.euler) && finite(a.velocity_dot) && finite(a.rates_dot);
}
bool all_finite(const RotorLoadsSample& l) {
  return std::isfinite(l.t) && finite(l.force_fus) && finite(l.moment_fus) &&
         finite(l.force_hub_o) && finite(l.moment_hub_o) && std::isfinite(l.thrust) &&
         std::isfinite(l.torque) && std::isfinite(l.power);
}

}  // namespace heliflex
