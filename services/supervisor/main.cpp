// heliflex-supervisor: discovers the services, distributes the run config, grants time to the
// lockstep (docs/DESIGN.md §3), detects faults, and writes the run report. The command line;
// the logic is heliflex/supervisor.hpp.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>

#include "heliflex/build_id.hpp"
#include "heliflex/config_check.hpp"
#include "heliflex/config_cli.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/report.hpp"
#include "heliflex/run_checkpoint.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/supervisor.hpp"

using namespace heliflex;
using namespace heliflex::dds;

int main(int argc, char** argv) {
  CLI::App app{"heliflex supervisor: coordinates a run of the distributed services"};
  app.set_version_flag("--version", version_line());
  heliflex::add_config_tools(app);
  CommonCli cli;
  cli.add(app, PlacementClass::kOther, 40);  // SCHED_FIFO 40 for paced runs, under the services
  std::string scenario_file, out_dir;
  bool require_monitor = false;
  std::string run_id;
  app.add_option("--run-id", run_id, "run id (default: UTC time, pid and a random number)");
  auto* scenario_opt = app.add_option("--scenario", scenario_file, "scenario YAML file");
  std::string resume_file;
  app.add_option("--resume", resume_file,
                 "a checkpoint (RUN/checkpoints/step-<k>.ckpt, of a distributed or an in-process "
                 "run): run its scenario from step k, every service from its part of it")
      ->excludes(scenario_opt);
  app.add_option("--out", out_dir, "run folder (default out/<run-id>)");
  app.add_flag("--require-monitor", require_monitor,
               "wait for a heliflex-monitor before starting (its recording is then complete); "
               "run.require_monitors: N in the scenario waits for N");
  double checkpoint_every_s = 0;
  app.add_option("--checkpoint-every-s", checkpoint_every_s,
                 "every service saves its model state every S simulated seconds (a multiple of "
                 "run.dt_s); this supervisor writes OUT/checkpoints/step-<k>.ckpt, as heliflex-sim "
                 "does, and OUT/checkpoints/index.json");
  int restart_on_fault = -1;
  app.add_option("--restart-on-fault", restart_on_fault,
                 "a service that dies is restarted (by deploy/run.sh, or by whatever started it), "
                 "every service rolls back to the last checkpoint and the run goes on, at most N "
                 "times; overrides run.restart_on_fault (needs --checkpoint-every-s)");
  bool allow_mixed_builds = false;
  app.add_flag("--allow-mixed-builds", allow_mixed_builds,
               "run services of another build than this supervisor's (their build ids are "
               "warned about and in report.json); default: such a run is refused");
  // One of the two is needed (checked as the command line is parsed: an error exits 2).
  app.final_callback([&] {
    if (scenario_file.empty() && resume_file.empty())
      throw CLI::RequiredError("--scenario or --resume");
  });
  return program_main(app, argc, argv, "supervisor", cli.log_level, [&]() -> int {
    Scenario s;
    std::int64_t checkpoint_every = 0;
    std::optional<ResumedRun> resume;
    try {
      validate(cli.dds);
      // The step inputs carry run_id as string<64> (idl/heliflex.idl).
      if (app.count("--run-id") > 0) require_run_name(run_id, "--run-id");
      if (!resume_file.empty()) {
        resume = resume_run(resume_file);  // checks the file; builds the models to read it
        s = resume->input;
      } else {
        s = load_scenario_file(scenario_file);
      }
      // Every section is checked here, before discovery, against the schema and as the models
      // read it; so is the aircraft file (its blade and aerofoil, the control travel of live
      // controls, the SCAS gains) when this host has it. The services check it all again with
      // the files their hosts have; a replay's controls.csv is the controls host's.
      check_scenario(s, false, false);
      // A saved trim (trim.from) is flown as a run resumed at step 0 of this scenario.
      if (!resume && !s.trim_from.empty()) resume = saved_trim_run(s);
      if (!resume_file.empty() && resume->step == 0)
        throw ConfigError(resume_file, "step",
                          "0: a saved trim, not a checkpoint to resume; fly from it with trim: "
                          "{type: ..., from: FILE} in a scenario");
      checkpoint_every = checkpoint_interval_steps(checkpoint_every_s, s);
      if (app.count("--restart-on-fault") > 0) {
        if (restart_on_fault < 0 || restart_on_fault > kMaxRestarts)
          throw ConfigError(
              "(command line)", "--restart-on-fault",
              fmt::format("{} is out of range: allowed 0..{}", restart_on_fault, kMaxRestarts));
        s.restart_on_fault = restart_on_fault;
      }
      if (s.restart_on_fault > 0 && checkpoint_every == 0)
        throw ConfigError(
            app.count("--restart-on-fault") > 0 ? "(command line)" : s.file,
            app.count("--restart-on-fault") > 0 ? "--restart-on-fault" : "run.restart_on_fault",
            fmt::format("{} restarts need checkpoints to restart from: give "
                        "--checkpoint-every-s S",
                        s.restart_on_fault));
      cli.place();
      cli.place_for_run(s.pacing.mode != PacingMode::kAsFastAsPossible);
    } catch (const ConfigError& e) {
      // Refused before the run: report.json says so when there is a run folder (program_main
      // logs the error and exits 2).
      if (!out_dir.empty()) {
        RunReport r;
        r.scenario = scenario_file.empty() ? resume_file : scenario_file;
        r.mode = "distributed";
        r.status = "error";
        r.error_service = "supervisor";
        r.error_reason = e.what();
        write_report(r, out_dir);
      }
      throw;
    }
    const int monitors = std::max(require_monitor ? 1 : 0, s.require_monitors);
    return run_supervisor(cli, {std::move(s), out_dir, monitors, run_id, allow_mixed_builds,
                                checkpoint_every, std::move(resume)});
  });
}
