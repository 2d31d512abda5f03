// The Bo 105 system's scenario sections, shared by the model factories and the trim.
#pragma once

#include <string>

#include "heliflex/airframe/airframe.hpp"
#include "heliflex/atmosphere.hpp"
#include "heliflex/rotor/rotor_role.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex {

// (The scenario's `aircraft` file: aircraft_file, heliflex/scenario.hpp.)
// The `fidelity` section (options this build lacks are refused by name).
rotor::RotorFidelity rotor_fidelity(const Scenario& s);
// The `flight` section's flight-path velocity (speed, climb angle, sideslip) in earth axes, m/s.
Eigen::Vector3d flight_path_velocity(const Scenario& s);
// The `flight` section as an initial airframe state.
airframe::AirframeState initial_airframe(const Scenario& s);
// (The flight's air: flight_atmosphere, heliflex/scenario.hpp.)
// The aircraft file's main rotor, and its airframe (fuselage, stabilisers, tail rotor), in the
// flight's air.
rotor::RotorInstallation rotor_installation(const Scenario& s);
airframe::AirframeParams airframe_params(const Scenario& s);

}  // namespace heliflex
