// In-process harness: the three models coupled directly in the order of models.hpp, without
// DDS. It is the reference that a distributed run must reproduce bit for bit (heliflex-sim).
#pragma once

#include <vector>

#include "heliflex/models.hpp"
#include "heliflex/recorder.hpp"

namespace heliflex {

struct HarnessResult {
  long long steps = 0;
  double wall_s = 0;
  std::vector<double> step_wall_us;  // compute time of each step
};

// Records every sample to `rec` if it is not null.
HarnessResult run_in_process(const Scenario& s, Recorder* rec);
// The same with given models (e.g. the rotor and airframe of a trim).
HarnessResult run_in_process(const Scenario& s, Recorder* rec, ControlsModel& controls,
                             RotorModel& rotor, AirframeModel& airframe);

}  // namespace heliflex
