// report.json blocks and log lines of a trim and its derivatives, the same for heliflex-sim and
// the supervisor (deploy/README.md "Run folder").
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>

#include "heliflex/table1.hpp"
#include "heliflex/trim.hpp"

namespace heliflex {

// report.json "trim": converged, iterations, evaluations, residual_norm, wall_s, controls_deg,
// attitude_deg, power_kw, multiblade_deg.
nlohmann::json trim_json(const TrimSolution& t, double wall_s);
// Our value of a Table 1 derivative (per rad for the controls).
inline double derivative(const Derivatives& d, const Table1Row& r) {
  return r.control ? d.B(r.row, r.col) : d.A(r.row, r.col);
}
// A control derivative as Table 1 gives it: per % of full travel, in the table's sense of a
// positive input (table1_rad_per_percent, control_travel.hpp); the state rows as derivative().
inline double table1_value(const Derivatives& d, const Table1Row& r,
                           const std::array<double, 4>& rad_per_percent) {
  return r.control ? d.B(r.row, r.col) * rad_per_percent[static_cast<std::size_t>(r.col)]
                   : d.A(r.row, r.col);
}
// report.json "derivatives": the Table 1 names (the control rows per % of travel in Table 1's
// sense when the aircraft file has its control travel, `rad_per_percent`; per rad without it),
// units, the full A and B matrices (B per rad), wall_s, and the rigid-body modes about the trim
// ("modes", modes_json).
nlohmann::json derivatives_json(const Derivatives& d, double wall_s,
                                const std::optional<std::array<double, 4>>& rad_per_percent = {});
// The modes as report.json lists them: real, imag (1/s), damping_ratio, and period_s for a
// complex pair, time_to_half_s or time_to_double_s; most unstable first, a pair once.
nlohmann::json modes_json(const FlightModes& m);
// One log line per iteration, one for the trim, one for the derivatives.
void log_trim(const TrimSolution& t);
void log_derivatives(const Derivatives& d);
// All of it for a trimmed run of scenario `s`: logs the trim (and derivatives) and puts `trim`
// (with its `type`, and `replaced_controls_trim`: the scenario's controls.trim, which the trim's
// controls replace in the flight, in degrees) and `derivatives` into a report's extra block,
// and says in the log that the trim replaces controls.trim. The same for heliflex-sim and the
// supervisor.
void report_trim(const Scenario& s, const TrimRun& run, nlohmann::json& extra);
// report.json "atmosphere" of a Bo 105 run (nothing for other systems): altitude_m,
// temperature_k, pressure_pa, density_kg_m3, speed_of_sound_m_s, and whether the density was
// given (density_given) rather than the ISA's.
void report_atmosphere(const Scenario& s, nlohmann::json& extra);

}  // namespace heliflex
