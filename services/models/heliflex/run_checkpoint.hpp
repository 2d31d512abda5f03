// A run's checkpoints as heliflex-sim writes and resumes them (heliflex/checkpoint.hpp for the
// file's header; docs/DESIGN.md §7). After the header: the scenario the run was started with
// (its text and name: a checkpoint needs no other file to resume), the trim its flight
// continues from, each model's state (controls, rotor, airframe) and the airframe sample of the
// checkpoint's step (the input of that step's rotor and controls).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "heliflex/models.hpp"
#include "heliflex/trim.hpp"

namespace heliflex {

// The models of a flight: the scenario as started, flown as it says or, after a converged trim,
// from the trim (flight_scenario; the trim's rotor when it carries one, with its clock).
struct FlightModels {
  Scenario flight;
  std::shared_ptr<ControlsModel> controls;
  std::shared_ptr<RotorModel> rotor;
  std::shared_ptr<AirframeModel> airframe;
};
FlightModels flight_models(const Scenario& input, const TrimSolution* trim);

// DIR/checkpoints/step-<k>.ckpt
std::string checkpoint_path(const std::string& run_dir, std::int64_t step);

// What heliflex-sim keeps to write checkpoints of one run.
struct RunCheckpointSource {
  const Scenario* input = nullptr;     // as started
  const TrimSolution* trim = nullptr;  // or null (untrimmed)
  const FlightModels* models = nullptr;
};
// Writes the checkpoint of step k (atomically); returns its size in bytes.
std::size_t write_run_checkpoint(const std::string& path, const RunCheckpointSource& src,
                                 std::int64_t step, const AirframeSample& airframe);

struct ResumedRun {
  std::int64_t step = 0;  // the next step to compute
  Scenario input;
  std::optional<TrimSolution> trim;  // controls, attitude and tail inflow only (no rotor)
  FlightModels models;               // with the checkpoint's states loaded
  AirframeSample airframe;           // sample of `step`
};
// Reads a checkpoint and builds the run's models in its state. ConfigError naming the file and
// the field for another format, another build, a changed scenario, another model, truncation.
ResumedRun resume_run(const std::string& checkpoint);

}  // namespace heliflex
