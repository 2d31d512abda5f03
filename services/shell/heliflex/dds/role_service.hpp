// The DDS shell of the three stepped roles (rotor, airframe, controls): receive the run config,
// build the model, match endpoints, then compute every granted step as soon as its inputs are
// there (docs/DESIGN.md §3), publishing the outputs. The model itself knows nothing of DDS.
#pragma once

#include "heliflex/dds/placement.hpp"
#include "heliflex/dds/topology.hpp"

namespace CLI {
class App;
}

namespace heliflex::dds {

enum class Role { kRotor, kAirframe, kControls };

// The stepped roles, declared once: the service's name (its identity, its ServiceStatus.service),
// its party in the topic table (which fixes every endpoint it has), and its placement (the
// rotor and the airframe are the step's critical path, placement.hpp).
struct RoleInfo {
  Role role;
  const char* name;
  unsigned party;
  PlacementClass placement;
};
inline constexpr RoleInfo kRoles[] = {
    {Role::kRotor, "rotor", party::kRotor, PlacementClass::kCriticalPath},
    {Role::kAirframe, "airframe", party::kAirframe, PlacementClass::kCriticalPath},
    {Role::kControls, "controls", party::kControls, PlacementClass::kOther},
};
constexpr const RoleInfo& role_info(Role r) {
  for (const auto& i : kRoles)
    if (i.role == r) return i;
  return kRoles[0];  // unreachable: every Role is in kRoles
}
inline const char* role_name(Role r) {
  return role_info(r).name;
}
inline unsigned role_party(Role r) {
  return role_info(r).party;
}

// main() of heliflex-rotor, heliflex-airframe and heliflex-controls. Returns the exit code.
// `extra_options` adds the program's own options (the configuration tools, config_cli.hpp).
int run_role_service(Role role, int argc, char** argv, void (*extra_options)(CLI::App&) = nullptr);

}  // namespace heliflex::dds
