// The DDS shell of the three stepped roles (rotor, airframe, controls): receive the run config,
// build the model, match endpoints, then compute every granted step as soon as its inputs are
// there (docs/DESIGN.md §3), publishing the outputs. The model itself knows nothing of DDS.
#pragma once

#include <string>
#include <string_view>

#include "heliflex/dds/placement.hpp"
#include "heliflex/dds/topology.hpp"
#include "heliflex/run_checkpoint.hpp"

namespace CLI {
class App;
}

namespace heliflex::dds {

enum class Role { kRotor, kAirframe, kControls };

// The stepped roles, declared once, in the step's order (docs/DESIGN.md §3): the service's name
// (its identity, its ServiceStatus.service), its party in the topic table (which fixes every
// endpoint it has), its placement (the rotor and the airframe are the step's critical path,
// placement.hpp) and its part of a checkpoint. The role shell and the supervisor take the
// services of a run from here.
struct RoleInfo {
  Role role;
  const char* name;
  unsigned party;
  PlacementClass placement;
  std::string CheckpointParts::*part;
};
inline constexpr RoleInfo kRoles[] = {
    {Role::kControls, "controls", party::kControls, PlacementClass::kOther,
     &CheckpointParts::controls},
    {Role::kRotor, "rotor", party::kRotor, PlacementClass::kCriticalPath, &CheckpointParts::rotor},
    {Role::kAirframe, "airframe", party::kAirframe, PlacementClass::kCriticalPath,
     &CheckpointParts::airframe},
};
// The role of a service name, nullptr for none.
constexpr const RoleInfo* find_role(std::string_view service) {
  for (const auto& i : kRoles)
    if (service == i.name) return &i;
  return nullptr;
}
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
