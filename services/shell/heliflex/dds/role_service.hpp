// The DDS shell of the three stepped roles (rotor, airframe, controls): receive the run config,
// build the model, match endpoints, then compute every granted step as soon as its inputs are
// there (docs/DESIGN.md §3), publishing the outputs. The model itself knows nothing of DDS.
#pragma once

namespace CLI {
class App;
}

namespace heliflex::dds {

enum class Role { kRotor, kAirframe, kControls };
const char* role_name(Role r);

// main() of heliflex-rotor, heliflex-airframe and heliflex-controls. Returns the exit code.
// `extra_options` adds the program's own options (the configuration tools, config_cli.hpp).
int run_role_service(Role role, int argc, char** argv, void (*extra_options)(CLI::App&) = nullptr);

}  // namespace heliflex::dds
