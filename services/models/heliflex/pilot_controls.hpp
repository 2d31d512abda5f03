// The controls model's SCAS (controls.scas); the control travel the live controls fly by is
// configuration, heliflex/control_travel.hpp.
#pragma once

#include "heliflex/control_travel.hpp"
#include "heliflex/messages.hpp"

namespace heliflex {

// Rate-damping stability augmentation (the aircraft file's controls.scas): blade-angle
// increments opposing the body rates of the same step, each limited to its authority:
//   d theta1s = -K_q q,  d theta1c = +K_p p,  d theta0tr = +K_r r   (rad, K in s)
// in the rotor's signs (a nose-up rate gets forward cyclic, a roll to starboard left cyclic, a
// yaw to starboard left pedal). Gains in degrees of blade angle per degree per second.
struct ScasAxis {
  double gain_s = 0;     // s (rad of blade angle per rad/s of rate)
  double authority = 0;  // rad, |increment| at most this
};
struct ScasParams {
  ScasAxis pitch, roll, yaw;
};
// The increments for body rates (p, q, r) in rad/s, added to `c`.
void add_scas(const ScasParams& s, const Vec3& rates, ControlSample& c);
// The aircraft file's controls.scas; ConfigError naming the file (and that it is missing).
ScasParams load_scas(const std::string& aircraft_file);

}  // namespace heliflex
