#include "heliflex/trim_report.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <numbers>
#include <string>

#include "heliflex/bo105_system.hpp"
#include "heliflex/control_schedule.hpp"
#include "heliflex/control_travel.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {
namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
}

nlohmann::json trim_json(const TrimSolution& t, double wall_s) {
  const double d = kDeg;
  return {{"converged", t.converged},
          {"iterations", t.iterations},
          {"evaluations", t.evaluations},
          {"residual_norm", t.residual_norm},
          {"wall_s", wall_s},
          {"controls_deg",
           {{"theta0", t.controls[0] * d},
            {"theta1s", t.controls[1] * d},
            {"theta1c", t.controls[2] * d},
            {"theta0tr", t.controls[3] * d}}},
          {"attitude_deg", {{"pitch", t.pitch * d}, {"roll", t.roll * d}}},
          {"power_kw", t.power_w / 1e3},  // the main rotor's, as main_rotor_power_kw
          {"main_rotor_power_kw", t.power_w / 1e3},
          // Its split (RotorPowerSplit); "other" is the rest of the shaft power: what the hub
          // force delivers to the aircraft (parasite and climb) and the blades' motion.
          {"main_rotor_induced_power_kw", t.induced_power_w / 1e3},
          {"main_rotor_profile_power_kw", t.profile_power_w / 1e3},
          {"main_rotor_other_power_kw", t.other_power_w() / 1e3},
          {"tail_rotor_power_kw", t.tail_rotor_power_w / 1e3},
          {"total_power_kw", t.total_power_w() / 1e3},
          {"multiblade_deg",
           {{"beta0", t.multiblade[0] * d},
            {"beta1c", t.multiblade[1] * d},
            {"beta1s", t.multiblade[2] * d},
            {"zeta0", t.multiblade[3] * d},
            {"zeta1c", t.multiblade[4] * d},
            {"zeta1s", t.multiblade[5] * d}}}};
}

nlohmann::json modes_json(const FlightModes& m) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < m.count; ++i) {
    const FlightMode& f = m.modes[static_cast<std::size_t>(i)];
    nlohmann::json j = {{"real", f.eigenvalue.real()},
                        {"imag", f.eigenvalue.imag()},
                        {"damping_ratio", f.damping_ratio}};
    if (f.oscillatory) j["period_s"] = f.period_s;
    if (f.time_to_half_s > 0) j["time_to_half_s"] = f.time_to_half_s;
    if (f.time_to_double_s > 0) j["time_to_double_s"] = f.time_to_double_s;
    out.push_back(j);
  }
  return out;
}

nlohmann::json derivatives_json(const Derivatives& dv, double wall_s,
                                const std::optional<std::array<double, 4>>& rad_per_percent) {
  const auto& A = dv.A;
  const auto& B = dv.B;
  nlohmann::json named;
  for (const Table1Row& r : kTable1)
    named[r.name] = rad_per_percent ? table1_value(dv, r, *rad_per_percent) : derivative(dv, r);
  nlohmann::json Aj = nlohmann::json::array(), Bj = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::json ra = nlohmann::json::array(), rb = nlohmann::json::array();
    for (int j = 0; j < 6; ++j) ra.push_back(A(i, j));
    for (int j = 0; j < 4; ++j) rb.push_back(B(i, j));
    Aj.push_back(ra);
    Bj.push_back(rb);
  }
  if (rad_per_percent) {
    named["units"] =
        "state derivatives 1/s and rad/(m s); control derivatives as Table 1: per % of full "
        "travel (the aircraft file's), positive input collective up, longitudinal stick aft, "
        "lateral stick right, right pedal (m/s^2/%, rad/s^2/%); B per rad";
    named["control_rad_per_percent"] = *rad_per_percent;
  } else {
    named["units"] =
        "state derivatives 1/s and rad/(m s); control derivatives per rad "
        "(m/s^2/rad, rad/s^2/rad): no control travel in the aircraft file";
  }
  named["A"] = Aj;
  named["A_states"] = {"u", "v", "w", "p", "q", "r"};
  named["B"] = Bj;
  named["B_controls"] = {"theta0", "theta1s", "theta1c", "theta0tr"};
  named["evaluations"] = dv.evaluations;
  named["wall_s"] = wall_s;
  named["modes"] = modes_json(rigid_body_modes(rigid_body_matrix(A, dv.about)));
  return named;
}

void log_trim(const TrimSolution& t) {
  for (const auto& l : t.log) spdlog::info("trim {}", l);
  const double d = kDeg;
  spdlog::info(
      "trim {}: theta0 {:.2f} theta1s {:.2f} theta1c {:.2f} theta0tr {:.2f} deg, pitch "
      "{:.2f} roll {:.2f} deg, power {:.0f} kW (main rotor: induced {:.0f}, profile {:.0f}, "
      "other {:.0f}; tail rotor {:.1f} kW)",
      t.converged ? "converged" : "NOT converged", t.controls[0] * d, t.controls[1] * d,
      t.controls[2] * d, t.controls[3] * d, t.pitch * d, t.roll * d, t.power_w / 1e3,
      t.induced_power_w / 1e3, t.profile_power_w / 1e3, t.other_power_w() / 1e3,
      t.tail_rotor_power_w / 1e3);
}

void log_derivatives(const Derivatives& dv) {
  std::string line = "derivatives:";
  for (const Table1Row& r : kTable1)
    if (!r.control) line += fmt::format(" {} {:.4f}", r.name, derivative(dv, r));
  spdlog::info("{}", line);
}

void report_trim(const Scenario& s, const TrimRun& run, nlohmann::json& extra) {
  log_trim(run.trim);
  extra["trim"] = trim_json(run.trim, run.trim_wall_s);
  extra["trim"]["type"] = s.trim_type;
  // The flight flies the trim's controls (flight_scenario): the scenario's controls.trim, if it
  // gave one, is replaced, and said so.
  ControlSample given;
  const auto c = YamlFields(s.root, s.file, scenario_schema()).optional_child("controls");
  if (c) given = parse_control_schedule(*c).trim;
  const double d = kDeg;
  extra["trim"]["replaced_controls_trim"] = {{"theta0_deg", given.theta0 * d},
                                             {"theta1s_deg", given.theta1s * d},
                                             {"theta1c_deg", given.theta1c * d},
                                             {"theta0tr_deg", given.theta0tr * d}};
  if (c && c->has("trim"))
    spdlog::info(
        "the trim's controls replace the scenario's controls.trim (theta0 {:.2f} theta1s {:.2f} "
        "theta1c {:.2f} theta0tr {:.2f} deg) for the flight",
        given.theta0 * d, given.theta1s * d, given.theta1c * d, given.theta0tr * d);
  if (run.derivatives) {
    log_derivatives(*run.derivatives);
    std::optional<std::array<double, 4>> per_percent;
    if (const auto travel = find_control_travel(aircraft_file(s)))
      per_percent = table1_rad_per_percent(*travel);
    extra["derivatives"] = derivatives_json(*run.derivatives, run.derivatives_wall_s, per_percent);
  }
}

void report_atmosphere(const Scenario& s, nlohmann::json& extra) {
  if (s.system != "bo105") return;
  const Atmosphere a = flight_atmosphere(s);
  const auto f = YamlFields(s.root, s.file, scenario_schema()).optional_child("flight");
  extra["atmosphere"] = {{"altitude_m", a.altitude_m},
                         {"temperature_k", a.temperature_k},
                         {"pressure_pa", a.pressure_pa},
                         {"density_kg_m3", a.density_kg_m3},
                         {"density_given", f && f->has("air_density_kg_m3")},
                         {"speed_of_sound_m_s", a.speed_of_sound_m_s}};
}

}  // namespace heliflex
