// The model of each role for a scenario (the interfaces are in roles.hpp).
#pragma once

#include <memory>

#include "heliflex/roles.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex {

// Builds the model of each role for a scenario; throws ConfigError for a bad scenario.
std::unique_ptr<ControlsModel> make_controls_model(const Scenario& s);
std::unique_ptr<RotorModel> make_rotor_model(const Scenario& s);
std::unique_ptr<AirframeModel> make_airframe_model(const Scenario& s);

}  // namespace heliflex
