#include "heliflex/dds/role_service.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <string>
#include <vector>

#include "heliflex/build_id.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/errors.hpp"
#include "role_loop.hpp"

namespace heliflex::dds {

int run_role_service(Role role, int argc, char** argv, void (*extra_options)(CLI::App&)) {
  const std::string name = role_name(role);
  CLI::App app{"heliflex " + name + " service: joins a run on the DDS domain and steps the " +
               name + " model in lockstep"};
  app.set_version_flag("--version", version_line());
  if (extra_options) extra_options(app);
  CommonCli cli;
  // The rotor and the airframe are the step's critical path (placement.hpp); SCHED_FIFO 50 for
  // paced runs, above the supervisor's 40.
  cli.add(app, role_info(role).placement, 50);
  double wait_config_s = 60.0;
  app.add_option("--wait-config-s", wait_config_s,
                 "how long to wait for a run config from the supervisor (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  std::vector<std::string> drop_specs;
  app.add_option("--fault-drop-input", drop_specs,
                 "test hook: discard the step input TOPIC@STEP on arrival as if the best-effort "
                 "path had lost it (TOPIC: ControlInputs, AirframeState or RotorLoads, one this "
                 "service reads; the controls read AirframeState with controls.scas); repeatable")
      ->type_name("TOPIC@STEP");
  return program_main(app, argc, argv, name, cli.log_level, [&]() -> int {
    // The step inputs this role reads (the topic table; the SCAS edges included), e.g.
    // "ControlInputs, AirframeState".
    RunShape any;
    any.scas = true;
    const auto reads_input = [&](const std::string& t) {
      const std::string topic = "heliflex/" + t;
      return repair_of(topic) != nullptr && takes_part(topic, role_party(role), Side::kReader, any);
    };
    std::string inputs;
    for (const auto& r : kTopology)
      if (r.repair && reads_input(r.type))
        inputs += (inputs.empty() ? "" : ", ") + std::string(r.type);
    role_shell::FaultDrops drops;
    for (const std::string& spec : drop_specs) {
      const auto at = spec.find('@');
      const std::string t = spec.substr(0, at);
      const bool reads = reads_input(t);
      long long step = -1;
      if (at != std::string::npos) {
        try {
          std::size_t used = 0;
          step = std::stoll(spec.substr(at + 1), &used);
          if (used != spec.size() - at - 1) step = -1;
        } catch (const std::exception&) {
          step = -1;
        }
      }
      if (!reads || step < 0) {
        spdlog::error(
            "--fault-drop-input '{}': expected TOPIC@STEP with a step >= 0 and a topic "
            "the {} service reads ({})",
            spec, name, inputs);
        return exit_code::kConfig;
      }
      drops.drops.emplace_back(t, step);
    }
    validate(cli.dds);
    cli.place();
    int rc = exit_code::kInternal;
    {
      role_shell::RoleLoop loop(role, cli, wait_config_s, std::move(drops));
      rc = loop.run();
      arm_exit_watchdog(rc);  // the DDS teardown below may not hold the process
    }
    return rc;
  });
}

}  // namespace heliflex::dds
