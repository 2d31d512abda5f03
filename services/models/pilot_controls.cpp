#include "heliflex/pilot_controls.hpp"

#include <algorithm>
#include <numbers>

#include "heliflex/errors.hpp"
#include "heliflex/schema.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

void add_scas(const ScasParams& s, const Vec3& rates, ControlSample& c) {
  auto limit = [](const ScasAxis& a, double v) { return std::clamp(v, -a.authority, a.authority); };
  c.theta1s += limit(s.pitch, -s.pitch.gain_s * rates[1]);
  c.theta1c += limit(s.roll, s.roll.gain_s * rates[0]);
  c.theta0tr += limit(s.yaw, s.yaw.gain_s * rates[2]);
}

ScasParams load_scas(const std::string& aircraft_file) {
  const YamlFields top(load_yaml_file(aircraft_file), aircraft_file, aircraft_schema());
  const auto c = top.optional_child("controls");
  if (!c || !c->has("scas"))
    throw ConfigError(aircraft_file, "controls.scas",
                      "missing: controls.scas in a scenario needs the aircraft's SCAS gains "
                      "(pitch, roll, yaw: gain_deg_per_deg_s, authority_deg)");
  const YamlFields f = c->child("scas");
  f.only_keys();
  auto axis = [&f](const char* key) {
    const YamlFields a = f.child(key);
    a.only_keys();
    return ScasAxis{a.number("gain_deg_per_deg_s"), a.number("authority_deg") * kDeg};
  };
  return ScasParams{axis("pitch"), axis("roll"), axis("yaw")};
}

}  // namespace heliflex
