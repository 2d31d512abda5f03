// heliflex-stick's parts that know nothing of DDS: a stick time history played as pilot input
// (--script), and the mapping of a joystick's raw axes and buttons to pilot input (the YAML file
// deploy/sticks/default.yaml: axis, inversion, dead band, expo per control).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "heliflex/messages.hpp"

namespace heliflex::stick {

// A scripted pilot: CSV rows `t_s,collective,longitudinal,lateral,pedals[,trim_release,scas_on]`
// (header line first, t strictly increasing from 0, buttons 0 or 1), linearly interpolated in
// time, held after the last row.
struct ScriptRow {
  double t_s = 0;
  PilotSample p;
};
std::vector<ScriptRow> load_script(const std::string& file);  // ConfigError naming file and line
PilotSample script_at(const std::vector<ScriptRow>& rows, double t_s);

// One control on a device axis. raw in [-1, 1] (SDL: -32768..32767 scaled), then inverted,
// then the dead band about the centre removed (|x| <= dead_band gives 0, the rest rescaled
// to reach 1 at full travel), then expo: (1 - expo) x + expo x^3. The collective takes the
// result from [-1, 1] to [0, 1].
struct AxisMap {
  int axis = -1;  // device axis index; -1 = not mapped (centre; the collective at 0.5)
  bool invert = false;
  double dead_band = 0;  // 0 .. 0.5
  double expo = 0;       // 0 .. 1
};
struct StickMapping {
  AxisMap collective, longitudinal, lateral, pedals;
  int trim_release_button = -1;  // held = trim release; -1 = none
  int scas_button = -1;          // each press toggles SCAS on/off; -1 = none
  bool scas_initially_on = false;
};
StickMapping load_mapping(const std::string& file);  // ConfigError naming file, key and range
double shape_axis(const AxisMap& a, double raw);

// Turns a device's state into pilot input. Keeps the SCAS toggle and the sequence number.
class StickState {
 public:
  explicit StickState(StickMapping m) : m_(m), scas_(m.scas_initially_on) {}
  // axes: raw values in [-1, 1]; buttons: pressed or not. Axes or buttons the mapping names
  // but the device lacks read as centred / released.
  PilotSample update(std::span<const double> axes, std::span<const std::uint8_t> buttons);

 private:
  StickMapping m_;
  bool scas_ = false;
  bool scas_was_pressed_ = false;
  std::uint64_t sequence_ = 0;
};

}  // namespace heliflex::stick
