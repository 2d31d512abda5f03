#include "heliflex/control_schedule.hpp"

#include <cmath>
#include <numbers>

#include "heliflex/errors.hpp"

namespace heliflex {

double input_shape_value(InputShape shape, double t, double start, double w) {
  const double tau = (t - start) / w;  // time since start in units of the width
  if (tau < 0) return 0.0;
  switch (shape) {
    case InputShape::kStep:
      return 1.0;
    case InputShape::kPulse:
      return tau < 1 ? 1.0 : 0.0;
    case InputShape::kDoublet:
      return tau < 1 ? 1.0 : (tau < 2 ? -1.0 : 0.0);
    case InputShape::k3211:  // +3w, -2w, +1w, -1w
      if (tau < 3) return 1.0;
      if (tau < 5) return -1.0;
      if (tau < 6) return 1.0;
      if (tau < 7) return -1.0;
      return 0.0;
  }
  return 0.0;
}

ControlSchedule parse_control_schedule(const YamlFields& c) {
  c.only_keys();
  ControlSchedule s;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const std::string source = c.choice("source");
  s.source = source == "live"     ? ControlSource::kLive
             : source == "replay" ? ControlSource::kReplay
                                  : ControlSource::kSchedule;
  if (s.source != ControlSource::kSchedule && c.has("inputs"))
    throw ConfigError(c.file(), c.path("inputs"),
                      "scheduled inputs only with source: schedule (this is " + source + ")");
  if (c.has("stale_input_s") && s.source != ControlSource::kLive)
    throw ConfigError(c.file(), c.path("stale_input_s"), "only with source: live");
  if (s.source == ControlSource::kLive) s.stale_input_s = c.number("stale_input_s");
  if (c.has("replay_file") && s.source != ControlSource::kReplay)
    throw ConfigError(c.file(), c.path("replay_file"), "only with source: replay");
  s.scas = c.boolean("scas");
  if (s.scas && s.source == ControlSource::kReplay)
    throw ConfigError(c.file(), c.path("scas"),
                      "not with source: replay (the recorded controls have the SCAS in them)");
  if (s.source == ControlSource::kReplay) {
    s.replay_file = c.text("replay_file");
    if (s.replay_file.empty())
      throw ConfigError(c.file(), c.path("replay_file"), "must name a controls.csv");
  }
  if (const auto t = c.optional_child("trim")) {
    t->only_keys();
    s.trim.theta0 = t->number("theta0_deg") * kDeg;
    s.trim.theta1s = t->number("theta1s_deg") * kDeg;
    s.trim.theta1c = t->number("theta1c_deg") * kDeg;
    s.trim.theta0tr = t->number("theta0tr_deg") * kDeg;
    for (int i = 0; i < 4; ++i) s.trim.aux[i] = t->number("aux" + std::to_string(i));
  }
  if (c.has("inputs")) {
    for (const auto& in : c.list("inputs")) {
      in.only_keys();
      ControlInput u;
      const std::string ch = in.choice("control");
      const std::string names[] = {"theta0", "theta1s", "theta1c", "theta0tr",
                                   "aux0",   "aux1",    "aux2",    "aux3"};
      for (int i = 0; i < 8; ++i)
        if (ch == names[i]) u.channel = static_cast<ControlChannel>(i);
      const std::string shape = in.choice("shape");
      u.shape = shape == "step"      ? InputShape::kStep
                : shape == "doublet" ? InputShape::kDoublet
                : shape == "3211"    ? InputShape::k3211
                                     : InputShape::kPulse;
      u.start_s = in.number("start_s");
      u.width_s = in.number("width_s");
      const bool pitch = static_cast<int>(u.channel) < 4;
      if (pitch) {
        if (in.has("amplitude")) {
          throw ConfigError(in.file(), in.path("amplitude"),
                            "pitch channels take amplitude_deg (degrees, [-20, 20])");
        }
        u.amplitude = in.number("amplitude_deg") * kDeg;
      } else {
        if (in.has("amplitude_deg")) {
          throw ConfigError(in.file(), in.path("amplitude_deg"),
                            "aux channels take amplitude (SI units, N)");
        }
        u.amplitude = in.number("amplitude");
      }
      s.inputs.push_back(u);
    }
  }
  return s;
}

ControlSample evaluate_schedule(const ControlSchedule& s, std::int64_t step, double t) {
  ControlSample c = s.trim;
  c.step = step;
  c.t = t;
  for (const auto& u : s.inputs) {
    const double v = u.amplitude * input_shape_value(u.shape, t, u.start_s, u.width_s);
    switch (u.channel) {
      case ControlChannel::kTheta0:
        c.theta0 += v;
        break;
      case ControlChannel::kTheta1s:
        c.theta1s += v;
        break;
      case ControlChannel::kTheta1c:
        c.theta1c += v;
        break;
      case ControlChannel::kTheta0tr:
        c.theta0tr += v;
        break;
      default:
        c.aux[static_cast<int>(u.channel) - 4] += v;
        break;
    }
  }
  return c;
}

}  // namespace heliflex
