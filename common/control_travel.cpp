#include "heliflex/control_travel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "heliflex/control_schedule.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/schema.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ControlAxis read_axis(const YamlFields& c, const char* key) {
  const YamlFields a = c.child(key);
  a.only_keys();
  ControlAxis x{a.number("at_min") * kDeg, a.number("at_max") * kDeg};
  if (x.at_min == x.at_max)
    throw ConfigError(c.file(), c.path(key), "at_min and at_max must differ (no travel)");
  return x;
}

// The angle at position x of a travel from lo to hi.
double along(const ControlAxis& a, double x, double lo, double hi) {
  return a.at_min + (a.at_max - a.at_min) * (x - lo) / (hi - lo);
}

// The position on a travel from lo to hi at which the angle is `angle`; the centre if the
// travel's ends are equal.
double position_of(const ControlAxis& a, double angle, double lo, double hi) {
  if (a.at_max == a.at_min) return 0.5 * (lo + hi);
  return lo + (hi - lo) * (angle - a.at_min) / (a.at_max - a.at_min);
}

}  // namespace

ControlTravel load_control_travel(const std::string& aircraft_file) {
  if (auto t = find_control_travel(aircraft_file)) return *t;
  throw ConfigError(aircraft_file, "controls",
                    "missing: live controls need the aircraft's control travel (centre, "
                    "collective_deg, longitudinal_deg, lateral_deg, pedals_deg)");
}

std::optional<ControlTravel> find_control_travel(const std::string& aircraft_file) {
  const YamlFields top(load_yaml_file(aircraft_file), aircraft_file, aircraft_schema());
  const auto section = top.optional_child("controls");
  if (!section) return std::nullopt;
  const YamlFields& c = *section;
  c.only_keys();
  ControlTravel t;
  t.centre_on_trim = c.choice("centre") == "trim";
  t.collective = read_axis(c, "collective_deg");
  t.longitudinal = read_axis(c, "longitudinal_deg");
  t.lateral = read_axis(c, "lateral_deg");
  t.pedals = read_axis(c, "pedals_deg");
  return t;
}

std::array<double, 4> table1_rad_per_percent(const ControlTravel& t) {
  // The file gives each angle at the travel's ends: collective at lever down (min) and up (max),
  // longitudinal at stick aft (min) and forward (max), lateral at left (min) and right (max),
  // pedals at left (min) and right (max).
  return {(t.collective.at_max - t.collective.at_min) / 100.0,
          (t.longitudinal.at_min - t.longitudinal.at_max) / 100.0,
          (t.lateral.at_max - t.lateral.at_min) / 100.0,
          (t.pedals.at_max - t.pedals.at_min) / 100.0};
}

std::string pilot_sample_problem(const PilotSample& p) {
  auto out_of = [](const char* name, double v, double lo, double hi) -> std::string {
    if (std::isfinite(v) && v >= lo && v <= hi) return "";
    return fmt::format("{} {} outside [{}, {}]", name, v, lo, hi);
  };
  for (const std::string& s :
       {out_of("collective", p.collective, 0, 1), out_of("longitudinal", p.longitudinal, -1, 1),
        out_of("lateral", p.lateral, -1, 1), out_of("pedals", p.pedals, -1, 1)})
    if (!s.empty()) return s;
  return "";
}

ControlSample blade_angles(const ControlTravel& t, const ControlSample& trim,
                           const PilotSample& p) {
  ControlSample c = trim;
  if (t.centre_on_trim) {
    c.theta0 += along(t.collective, p.collective, 0, 1) - along(t.collective, 0.5, 0, 1);
    c.theta1s += along(t.longitudinal, p.longitudinal, -1, 1) - along(t.longitudinal, 0, -1, 1);
    c.theta1c += along(t.lateral, p.lateral, -1, 1) - along(t.lateral, 0, -1, 1);
    c.theta0tr += along(t.pedals, p.pedals, -1, 1) - along(t.pedals, 0, -1, 1);
  } else {
    c.theta0 = along(t.collective, p.collective, 0, 1);
    c.theta1s = along(t.longitudinal, p.longitudinal, -1, 1);
    c.theta1c = along(t.lateral, p.lateral, -1, 1);
    c.theta0tr = along(t.pedals, p.pedals, -1, 1);
  }
  return c;
}

PilotSample stick_positions(const ControlTravel& t, const ControlSample& trim,
                            const ControlSample& c) {
  PilotSample p;
  if (t.centre_on_trim) {
    // blade_angles adds (angle at x) - (angle at the centre) to the trim.
    p.collective =
        position_of(t.collective, c.theta0 - trim.theta0 + along(t.collective, 0.5, 0, 1), 0, 1);
    p.longitudinal = position_of(t.longitudinal,
                                 c.theta1s - trim.theta1s + along(t.longitudinal, 0, -1, 1), -1, 1);
    p.lateral =
        position_of(t.lateral, c.theta1c - trim.theta1c + along(t.lateral, 0, -1, 1), -1, 1);
    p.pedals = position_of(t.pedals, c.theta0tr - trim.theta0tr + along(t.pedals, 0, -1, 1), -1, 1);
  } else {
    p.collective = position_of(t.collective, c.theta0, 0, 1);
    p.longitudinal = position_of(t.longitudinal, c.theta1s, -1, 1);
    p.lateral = position_of(t.lateral, c.theta1c, -1, 1);
    p.pedals = position_of(t.pedals, c.theta0tr, -1, 1);
  }
  return p;
}

ControlReference control_reference(const Scenario& s) {
  ControlReference ref;
  try {
    const YamlFields top(s.root, s.file, scenario_schema());
    ControlSchedule sched;
    if (const auto c = top.optional_child("controls")) sched = parse_control_schedule(*c);
    ref.trim = sched.trim;
    ref.travel = load_control_travel(aircraft_file(s));
  } catch (const std::exception& e) {
    ref.problem = e.what();
  }
  return ref;
}

}  // namespace heliflex
