// Pilot control inputs: trim values held, plus scripted manoeuvre inputs added on top of them
// (step, doublet, 3-2-1-1, pulse). Pure functions of time; used by heliflex-controls.
#pragma once

#include <string>
#include <vector>

#include "heliflex/messages.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {

enum class ControlChannel { kTheta0, kTheta1s, kTheta1c, kTheta0tr, kAux0, kAux1, kAux2, kAux3 };
enum class InputShape { kStep, kDoublet, k3211, kPulse };

struct ControlInput {
  ControlChannel channel = ControlChannel::kTheta0;
  InputShape shape = InputShape::kStep;
  double start_s = 0;    // s
  double width_s = 1;    // s: pulse width, half-period of a doublet, unit length of a 3-2-1-1
  double amplitude = 0;  // rad for pitch channels, N for aux channels
};

struct ControlSchedule {
  ControlSample trim;  // held values (step, t unused); live: the controls before a pilot input
  std::vector<ControlInput> inputs;  // schedule only
  ControlSource source = ControlSource::kSchedule;
  double stale_input_s = 0.5;  // live: no PilotInput for this long = stale, the last is held (s)
  std::string replay_file;     // replay: a run folder's controls.csv, as given (this host's path)
  // Rate-damping SCAS (gains in the aircraft file) engaged at the start; a live pilot's
  // scas_on button engages and disengages it. Not with replay (the recording has it in).
  bool scas = false;
};

// Shape value in [-1, 1] at time t for an input starting at start_s with unit width w.
double input_shape_value(InputShape shape, double t, double start_s, double width_s);

// Reads the `controls` section: {source: schedule | live | replay, trim: {theta0_deg,
// theta1s_deg, theta1c_deg, theta0tr_deg, aux0..aux3}, inputs: [{control, shape, start_s,
// width_s, amplitude_deg | amplitude}] (schedule), stale_input_s (live), replay_file (replay),
// scas (schedule, live)}.
// Reads no file (the replay file is read by the controls model).
ControlSchedule parse_control_schedule(const YamlFields& controls);

ControlSample evaluate_schedule(const ControlSchedule& s, std::int64_t step, double t);

}  // namespace heliflex
