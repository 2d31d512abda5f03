#include "heliflex/run_checkpoint.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "heliflex/build_id.hpp"
#include "heliflex/checkpoint.hpp"
#include "heliflex/errors.hpp"

namespace heliflex {
namespace {

// The trim a flight continues from, as far as the flight's models are built from it.
struct CheckpointTrim {
  bool trimmed = false;
  std::array<double, 4> controls{};  // rad
  double pitch = 0, roll = 0, tail_inflow = 0;
  template <class V, class S>
  static void fields(V& v, S& s) {
    v("trimmed", s.trimmed);
    v("controls", s.controls);
    v("pitch", s.pitch);
    v("roll", s.roll);
    v("tail_inflow", s.tail_inflow);
  }
};

}  // namespace

FlightModels flight_models(const Scenario& input, const TrimSolution* trim) {
  FlightModels m;
  if (!trim) {
    m.flight = input;
    m.controls = make_controls_model(input);
    m.rotor = make_rotor_model(input);
    m.airframe = make_airframe_model(input);
    return m;
  }
  m.flight = flight_scenario(input, *trim);
  m.controls = make_controls_model(m.flight);
  if (trim->rotor) {
    m.rotor = trim->rotor;
    m.rotor->set_time_offset(trim->rotor_time_s);
  } else {
    m.rotor = make_rotor_model(m.flight);
  }
  m.airframe = make_trimmed_airframe(input, m.flight, *trim);
  return m;
}

std::string checkpoint_path(const std::string& run_dir, std::int64_t step) {
  return (std::filesystem::path(run_dir) / "checkpoints" / fmt::format("step-{}.ckpt", step))
      .string();
}

std::size_t write_run_checkpoint(const std::string& path, const RunCheckpointSource& src,
                                 std::int64_t step, const AirframeSample& airframe) {
  StateWriter w = begin_checkpoint({build_id(), scenario_hash(src.input->yaml_text), step});
  w("scenario", src.input->yaml_text);
  w("scenario_name", src.input->file);
  CheckpointTrim t;
  if (src.trim) {
    t.trimmed = true;
    t.controls = src.trim->controls;
    t.pitch = src.trim->pitch;
    t.roll = src.trim->roll;
    t.tail_inflow = src.trim->tail_inflow;
  }
  w("trim", t);
  w.group("controls_model");
  src.models->controls->save_state(w);
  w.group("rotor_model");
  src.models->rotor->save_state(w);
  w.group("airframe_model");
  src.models->airframe->save_state(w);
  w("airframe_sample", airframe);
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  write_checkpoint(path, w);
  return w.bytes().size();
}

ResumedRun resume_run(const std::string& file) {
  CheckpointHeader h;
  StateReader r = open_checkpoint(file, h);
  ResumedRun run;
  run.step = h.step;
  std::string text, name;
  r("scenario", text);
  r("scenario_name", name);
  check_scenario_hash(r, h, scenario_hash(text));
  run.input = parse_scenario(text, name);
  CheckpointTrim t;
  r("trim", t);
  if (t.trimmed) {
    TrimSolution sol;
    sol.converged = true;
    sol.controls = t.controls;
    sol.pitch = t.pitch;
    sol.roll = t.roll;
    sol.tail_inflow = t.tail_inflow;
    run.trim = sol;
  }
  run.models = flight_models(run.input, run.trim ? &*run.trim : nullptr);
  if (h.step >= run.models.flight.n_steps)
    r.fail("step", fmt::format("{} is not before the run's end (step {})", h.step,
                               run.models.flight.n_steps));
  r.group("controls_model");
  run.models.controls->load_state(r);
  r.group("rotor_model");
  run.models.rotor->load_state(r);
  r.group("airframe_model");
  run.models.airframe->load_state(r);
  r("airframe_sample", run.airframe);
  if (run.airframe.step != h.step)
    r.fail("airframe_sample.step",
           fmt::format("{}, the checkpoint is of step {}", run.airframe.step, h.step));
  if (!r.at_end()) r.fail("(end)", "bytes after the last field (not a checkpoint of this build?)");
  return run;
}

}  // namespace heliflex
