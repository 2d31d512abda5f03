#include "heliflex/messages.hpp"

#include <cmath>

namespace heliflex {

bool all_finite(const ControlSample& c) {
  return std::isfinite(c.t) && std::isfinite(c.theta0) && std::isfinite(c.theta1s) &&
         std::isfinite(c.theta1c) && std::isfinite(c.theta0tr) && all_finite(c.aux);
}
bool all_finite(const AirframeSample& a) {
  return std::isfinite(a.t) && all_finite(a.position) && all_finite(a.velocity) &&
         all_finite(a.rates) && all_finite(a.quaternion) && all_finite(a.euler) &&
         all_finite(a.velocity_dot) && all_finite(a.rates_dot);
}
bool all_finite(const RotorLoadsSample& l) {
  return std::isfinite(l.t) && all_finite(l.force_fus) && all_finite(l.moment_fus) &&
         all_finite(l.force_hub_o) && all_finite(l.moment_hub_o) && std::isfinite(l.thrust) &&
         std::isfinite(l.torque) && std::isfinite(l.power);
}

}  // namespace heliflex
