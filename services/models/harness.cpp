#include "heliflex/harness.hpp"

#include <chrono>

#include "heliflex/errors.hpp"

namespace heliflex {

namespace {
[[noreturn]] void diverged(Recorder* rec, std::int64_t k, double t, const char* what) {
  if (rec) rec->flush();
  throw DivergedError(k, t, what);
}
}  // namespace

HarnessResult run_in_process(const Scenario& s, Recorder* rec) {
  auto controls = make_controls_model(s);
  auto rotor = make_rotor_model(s);
  auto airframe = make_airframe_model(s);
  return run_in_process(s, rec, *controls, *rotor, *airframe);
}

HarnessResult run_in_process(const Scenario& s, Recorder* rec, ControlsModel& controls_m,
                             RotorModel& rotor_m, AirframeModel& airframe_m,
                             const HarnessStart& start, const HarnessCheckpoints& checkpoints) {
  ControlsModel* controls = &controls_m;
  RotorModel* rotor = &rotor_m;
  AirframeModel* airframe = &airframe_m;
  RotorOutput out = rotor->make_output();
  HarnessResult res;
  res.step_wall_us.reserve(static_cast<std::size_t>(s.n_steps));

  const double t0 = 0.0;
  AirframeSample af = start.airframe ? *start.airframe : airframe->initial_state(t0);
  if (rec) rec->record(af);
  using clock = std::chrono::steady_clock;
  const auto wall_start = clock::now();
  for (std::int64_t k = start.step; k < s.n_steps; ++k) {
    if (checkpoints.every_steps > 0 && k > start.step && k % checkpoints.every_steps == 0) {
      if (rec) rec->flush();  // what is recorded up to the checkpoint is on disk with it
      checkpoints.write(k, af);
    }
    // Simulated time from the step index, never accumulated, so that every process agrees.
    const double t = t0 + static_cast<double>(k) * s.dt_s;
    const auto ts = clock::now();
    if (controls->needs_airframe()) controls->set_airframe(af);
    const ControlSample c = controls->inputs(k, t);
    rotor->step(c, af, k, t, s.dt_s, out);
    if (!all_finite(out.loads)) diverged(rec, k, t, "the rotor's loads are");
    if (const std::string p = rotor->validity_problem(); !p.empty()) {
      if (rec) rec->flush();  // recorded up to the step before
      throw rotor_left_validity(p, k, t);
    }
    af = airframe->step(c, out.loads, k, t, s.dt_s);
    if (!all_finite(af)) diverged(rec, k, t, "the airframe's state is");
    res.step_wall_us.push_back(
        std::chrono::duration<double, std::micro>(clock::now() - ts).count());
    if (rec) {
      rec->record(c);
      rec->record(out.loads);
      rec->record(out.state);
      for (const auto& b : out.blade_loads) rec->record(b);
      rec->record(af);
    }
    ++res.steps;
    if (on_ground(af.position[2], s.ground_elevation_m)) {
      if (rec) rec->flush();  // the contact step is recorded
      throw ground_contact(af.position[2], s.ground_elevation_m, af.step, af.t);
    }
  }
  res.wall_s = std::chrono::duration<double>(clock::now() - wall_start).count();
  if (rec) rec->flush();
  return res;
}

}  // namespace heliflex
