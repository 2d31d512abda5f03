// A run's checkpoints as heliflex-sim writes and resumes them (heliflex/checkpoint.hpp for the
// file's header; docs/DESIGN.md §7). After the header: the scenario the run was started with
// (its text and name: a checkpoint needs no other file to resume), the trim its flight
// continues from, each model's state (controls, rotor, airframe) and the airframe sample of the
// checkpoint's step (the input of that step's rotor and controls).
#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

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

// --checkpoint-every-s as a number of steps (0 for 0): ConfigError naming `option` unless a
// positive multiple of the scenario's run.dt_s.
std::int64_t checkpoint_interval_steps(double every_s, const Scenario& s,
                                       const std::string& option = "--checkpoint-every-s");

// Each role's part of a checkpoint: a section marker and the model's state, for the airframe
// also its sample of the step. heliflex-sim writes the three parts itself; a distributed run's
// services publish theirs (ModelState) and the supervisor writes the same file from them.
std::string controls_part(const ControlsModel& m);
std::string rotor_part(const RotorModel& m);
std::string airframe_part(const AirframeModel& m, const AirframeSample& sample);
struct CheckpointParts {
  std::string controls, rotor, airframe;
};
// Writes the checkpoint of step k from the scenario as started, the trim (or null) and the
// parts (atomically); returns its size in bytes.
std::size_t write_run_checkpoint(const std::string& path, const Scenario& input,
                                 const TrimSolution* trim, std::int64_t step,
                                 const CheckpointParts& parts);

// RUN/checkpoints/index.json, rewritten (atomically) after each checkpoint, so that it lists
// every checkpoint written even when the run ends in a crash: {"every_steps": N, "checkpoints":
// [{"step", "t_s", "file", "bytes", "write_ms"}]}. report.json carries the same at the end.
class CheckpointIndex {
 public:
  CheckpointIndex(std::string run_dir, std::int64_t every_steps, double dt_s);
  void add(std::int64_t step, const std::string& path, std::size_t bytes, double write_ms);
  const nlohmann::json& json() const { return index_; }

 private:
  std::string dir_;
  double dt_s_;
  nlohmann::json index_;
};

// Writes checkpoints on a thread of its own (the supervisor: a file's fsync takes 1-15 ms, which
// its loop must not wait for between grants), in the order submitted, and keeps the index.
class CheckpointWriterThread {
 public:
  CheckpointWriterThread(std::string run_dir, Scenario input, std::int64_t every_steps);
  ~CheckpointWriterThread();  // waits for what was submitted
  CheckpointWriterThread(const CheckpointWriterThread&) = delete;
  CheckpointWriterThread& operator=(const CheckpointWriterThread&) = delete;
  void set_trim(const TrimSolution& t);  // before the first submit
  void submit(std::int64_t step, CheckpointParts parts);
  // Waits until every submitted checkpoint is written; the index; throws what a write threw.
  nlohmann::json finish();

 private:
  void loop();
  std::string dir_;
  Scenario input_;
  std::optional<TrimSolution> trim_;
  CheckpointIndex index_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::pair<std::int64_t, CheckpointParts>> jobs_;
  bool stop_ = false, busy_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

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
  std::string checkpoint;  // the file
  std::int64_t step = 0;   // the next step to compute
  Scenario input;
  std::optional<TrimSolution> trim;  // controls, attitude and tail inflow only (no rotor)
  FlightModels models;               // with the checkpoint's states loaded
  AirframeSample airframe;           // sample of `step`
  CheckpointParts parts;             // each role's part as it is in the file (distributed resume)
};
// Loads a role's part (as a ModelState carries it) into its model: ConfigError naming `what`
// and the field for a part of another model. The airframe's also sets `sample` (of its step).
void load_controls_part(const std::string& part, const std::string& what, ControlsModel& m);
void load_rotor_part(const std::string& part, const std::string& what, RotorModel& m);
void load_airframe_part(const std::string& part, const std::string& what, AirframeModel& m,
                        AirframeSample& sample);
// Reads a checkpoint and builds the run's models in its state. ConfigError naming the file and
// the field for another format, another build, a changed scenario, another model, truncation.
ResumedRun resume_run(const std::string& checkpoint);

// RUN/trim.ckpt: a trimmed run's models before step 0 (a checkpoint of step 0), written by
// heliflex-sim and by the supervisor after every converged trim; `trim: {from: FILE}` flies
// from it without trimming again.
std::string trim_checkpoint_path(const std::string& run_dir);
// Whether a run of `s` from `first_step` writes one: it trims (not from a saved trim) from the
// start.
inline bool saves_trim(const Scenario& s, std::int64_t first_step) {
  return s.trim_type != "none" && s.trim_from.empty() && first_step == 0;
}
// trim: {from: FILE} of scenario `s`: FILE as given, or relative to the scenario's folder.
std::string saved_trim_path(const Scenario& s);
// The flight of scenario `s` from its saved trim (trim.from): the file's trim, and `s`'s
// models in the file's states before step 0 (step 0, the parts as in the file, input `s`).
// ConfigError naming s's file and trim.from when the file is missing, not a saved trim (a
// checkpoint of step 0 after a trim), or trimmed for another flight (naming the first of
// system, aircraft, flight, fidelity, trim (but from and max_iterations) and run.dt_s that
// differs); the file's own errors as resume_run.
ResumedRun saved_trim_run(const Scenario& s);
// report.json "trim" of such a flight: from (the file), type, controls_deg, attitude_deg.
nlohmann::json saved_trim_json(const Scenario& s, const ResumedRun& run);

}  // namespace heliflex
