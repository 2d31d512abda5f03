#include "heliflex/stick.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "heliflex/control_travel.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex::stick {

std::vector<ScriptRow> load_script(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "(file)", "cannot be read (a stick script, CSV)");
  std::string line;
  std::getline(in, line);  // header
  std::vector<ScriptRow> rows;
  long long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const std::string where = "line " + std::to_string(n);
    std::vector<double> v;
    if (!parse_csv_numbers(line, v))
      throw ConfigError(file, where, "expected finite numbers separated by commas");
    if (v.size() != 5 && v.size() != 7)
      throw ConfigError(file, where,
                        fmt::format("{} columns; expected 5 (t_s, collective, longitudinal, "
                                    "lateral, pedals) or 7 (and trim_release, scas_on)",
                                    v.size()));
    ScriptRow r;
    r.t_s = v[0];
    r.p.collective = v[1];
    r.p.longitudinal = v[2];
    r.p.lateral = v[3];
    r.p.pedals = v[4];
    if (v.size() == 7) {
      for (int i : {5, 6})
        if (v[i] != 0 && v[i] != 1)
          throw ConfigError(file, where, "buttons (columns 6 and 7) must be 0 or 1");
      r.p.trim_release = v[5] == 1;
      r.p.scas_on = v[6] == 1;
    }
    if (const std::string problem = pilot_sample_problem(r.p); !problem.empty())
      throw ConfigError(file, where, problem);
    if (rows.empty() ? r.t_s != 0 : r.t_s <= rows.back().t_s)
      throw ConfigError(
          file, where,
          rows.empty() ? "the first row must be at t_s 0" : "t_s must increase from row to row");
    rows.push_back(r);
  }
  if (rows.empty()) throw ConfigError(file, "(file)", "no rows after the header");
  return rows;
}

PilotSample script_at(const std::vector<ScriptRow>& rows, double t) {
  if (t <= rows.front().t_s) return rows.front().p;
  if (t >= rows.back().t_s) return rows.back().p;
  std::size_t i = 1;
  while (rows[i].t_s < t) ++i;
  const ScriptRow& a = rows[i - 1];
  const ScriptRow& b = rows[i];
  const double f = (t - a.t_s) / (b.t_s - a.t_s);
  PilotSample p = a.p;  // buttons as the row before
  p.collective = a.p.collective + f * (b.p.collective - a.p.collective);
  p.longitudinal = a.p.longitudinal + f * (b.p.longitudinal - a.p.longitudinal);
  p.lateral = a.p.lateral + f * (b.p.lateral - a.p.lateral);
  p.pedals = a.p.pedals + f * (b.p.pedals - a.p.pedals);
  return p;
}

namespace {
AxisMap read_axis(const YamlFields& top, const char* key) {
  AxisMap a;
  const auto f = top.optional_child(key);
  if (!f) return a;
  f->only_keys();
  a.axis = static_cast<int>(f->integer("axis"));
  a.invert = f->boolean("invert");
  a.dead_band = f->number("dead_band");
  a.expo = f->number("expo");
  return a;
}
}  // namespace

StickMapping load_mapping(const std::string& file) {
  const YAML::Node doc = load_yaml_file(file);
  if (!doc.IsMap())
    throw ConfigError(file, "(document)",
                      "must be a YAML map of collective, longitudinal, lateral, pedals, buttons");
  const YamlFields top(doc, file, stick_mapping_schema());
  top.only_keys();
  StickMapping m;
  m.collective = read_axis(top, "collective");
  m.longitudinal = read_axis(top, "longitudinal");
  m.lateral = read_axis(top, "lateral");
  m.pedals = read_axis(top, "pedals");
  if (const auto b = top.optional_child("buttons")) {
    b->only_keys();
    m.trim_release_button = static_cast<int>(b->integer("trim_release"));
    m.scas_button = static_cast<int>(b->integer("scas_toggle"));
    m.scas_initially_on = b->boolean("scas_initially_on");
  }
  return m;
}

double shape_axis(const AxisMap& a, double raw) {
  double x = a.invert ? -raw : raw;
  const double m = std::abs(x);
  x = m <= a.dead_band ? 0.0 : std::copysign((m - a.dead_band) / (1 - a.dead_band), x);
  return (1 - a.expo) * x + a.expo * x * x * x;
}

PilotSample StickState::update(std::span<const double> axes,
                               std::span<const std::uint8_t> buttons) {
  auto axis = [&](const AxisMap& a) {
    const bool have = a.axis >= 0 && static_cast<std::size_t>(a.axis) < axes.size();
    return shape_axis(a, have ? axes[static_cast<std::size_t>(a.axis)] : 0.0);
  };
  auto button = [&](int b) {
    return b >= 0 && static_cast<std::size_t>(b) < buttons.size() &&
           buttons[static_cast<std::size_t>(b)] != 0;
  };
  PilotSample p;
  p.sequence = ++sequence_;
  p.collective = 0.5 * (axis(m_.collective) + 1.0);
  p.longitudinal = axis(m_.longitudinal);
  p.lateral = axis(m_.lateral);
  p.pedals = axis(m_.pedals);
  p.trim_release = button(m_.trim_release_button);
  const bool pressed = button(m_.scas_button);
  if (pressed && !scas_was_pressed_) scas_ = !scas_;
  scas_was_pressed_ = pressed;
  p.scas_on = scas_;
  return p;
}

}  // namespace heliflex::stick
