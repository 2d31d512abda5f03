// Free-flight trim of the Bo 105 at 80 kt (in process): converges from the analytic initial
// guess, and lands near the flight-test trim (Padfield 1996 Figs. 4.6-4.11, bo105.md,
// interpolated to 80 kt: theta0 13.2 deg at the root, theta1s -1.9 deg, pitch -3.0 deg, power
// 279 kW). Tolerances: theta0 3 deg, theta1s 1.5 deg, pitch 2 deg, power 30 %. They are coarser
// than the paper's agreement (its Fig. 4) because this build has uniform inflow only and the
// fuselage fits' drag (the paper notes that an extra 1.86 m^2 flat plate improves power).
#include "heliflex/trim.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "heliflex/harness.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/rotor/rotor_role.hpp"
#include "heliflex/trim_report.hpp"

namespace heliflex {
namespace {

constexpr double kDeg = 180 / std::numbers::pi;

// The Bo 105 at 80 kt with a free-flight trim; `fidelity` is the body of the fidelity map and
// `extra` further top-level YAML.
Scenario trim80(const std::string& fidelity = "modes_per_dof: 3, elements: 20, modal_damping: 0.05",
                const std::string& extra = "") {
  return parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 80, altitude_m: 100}\n"
      "fidelity: {" +
          fidelity +
          "}\nrun: {dt_s: 0.002, duration_s: 1}\n"
          "trim: {type: free_flight}\n" +
          extra,
      "trim80.yaml");
}

TEST(TrimBo105, EightyKnotsAgainstFlightTest) {
  const Scenario s = trim80();
  const TrimSolution t = trim_free_flight(s);
  for (const auto& l : t.log) std::printf("%s\n", l.c_str());
  ASSERT_TRUE(t.converged);
  EXPECT_LT(t.iterations, 10);
  // Our collective is referred to 0.75 R (zero twist there); the flight test's to the root:
  // add 0.75 x 8 deg of linear twist.
  const double theta0_root = t.controls[0] * kDeg + 6.0;
  std::printf(
      "trim 80 kt: theta0(root) %.2f theta1s %.2f theta1c %.2f theta0tr %.2f pitch %.2f "
      "roll %.2f deg, power %.0f kW\n",
      theta0_root, t.controls[1] * kDeg, t.controls[2] * kDeg, t.controls[3] * kDeg, t.pitch * kDeg,
      t.roll * kDeg, t.power_w / 1e3);
  EXPECT_NEAR(theta0_root, 13.2, 3.0);
  EXPECT_NEAR(t.controls[1] * kDeg, -1.9, 1.5);
  EXPECT_NEAR(t.pitch * kDeg, -3.0, 2.0);
  EXPECT_NEAR(t.power_w / 1e3, 279, 0.3 * 279);
}

// The trim's power budget at 80 kt balances: the main rotor's shaft power minus its induced and
// profile parts (the aerodynamic power the air absorbs) equals the power the rotor's hub force
// delivers to the aircraft, F . V (energy conservation over a periodic revolution, fus axes,
// no body rates in trim), within 2 % of the shaft power.
TEST(TrimBo105, PowerBudgetBalancesAtEightyKnots) {
  const Scenario s = trim80();
  const TrimOptions opt = trim_options(s);
  InProcessTrimEvaluator ev(s, opt);
  const TrimSolution t = trim_free_flight(s, ev, opt);
  ASSERT_TRUE(t.converged);
  const TrimPointSpec p = trim_point_of(s, t);
  const HeldEvaluation e = ev.evaluate(p);
  const double delivered = e.rotor.force.dot(p.velocity);
  const double other = e.rotor.power - e.rotor.induced_power - e.rotor.profile_power;
  std::printf(
      "80 kt power budget: shaft %.1f kW = induced %.1f + profile %.1f + other %.1f; hub force "
      ". velocity %.1f kW; tail rotor %.1f kW\n",
      e.rotor.power / 1e3, e.rotor.induced_power / 1e3, e.rotor.profile_power / 1e3, other / 1e3,
      delivered / 1e3, e.airframe.tail_rotor_power / 1e3);
  EXPECT_NEAR(other, delivered, 0.02 * e.rotor.power);
  EXPECT_NEAR(t.induced_power_w, e.rotor.induced_power, 0.01 * e.rotor.power);
  EXPECT_GT(e.rotor.induced_power, 0.0);
  EXPECT_GT(e.rotor.profile_power, 0.0);
}

// With Peters-He inflow (15 states) the 80 kt trim converges; the longitudinal inflow gradient
// moves the lateral cyclic toward the flight test's (Padfield: about +1.4 deg at 80 kt, where
// uniform inflow gives -0.7 deg): it must be positive and above the uniform-inflow value by
// at least 0.5 deg. Power within 30 % of the flight test's 279 kW.
TEST(TrimBo105, EightyKnotsWithPetersHeInflow) {
  const auto scenario = [](const char* states) {
    return trim80(std::string("modes_per_dof: 3, elements: 20, modal_damping: 0.05, "
                              "inflow_states: ") +
                  states);
  };
  const TrimSolution uni = trim_free_flight(scenario("uniform"));
  const TrimSolution ph = trim_free_flight(scenario("15"));
  ASSERT_TRUE(ph.converged);
  EXPECT_LT(ph.iterations, 20);  // measured 12 (uniform inflow: 4)
  EXPECT_GT(ph.controls[2] * kDeg, 0.0);
  EXPECT_GT(ph.controls[2] * kDeg, uni.controls[2] * kDeg + 0.5);
  EXPECT_NEAR(ph.power_w / 1e3, 279, 0.3 * 279);
  std::printf(
      "80 kt, Peters-He 15 states: theta0 %.2f theta1s %.2f theta1c %.2f deg, power %.0f kW "
      "(uniform inflow theta1c %.2f deg)\n",
      ph.controls[0] * kDeg, ph.controls[1] * kDeg, ph.controls[2] * kDeg, ph.power_w / 1e3,
      uni.controls[2] * kDeg);
}

// The paper's full fidelity (6 modes per DOF, 20 elements, 62 inflow states, Leishman-Beddoes)
// trims at 80 kt (it did not before the inflow forcing was averaged over the last step: the
// residual stalled at 0.1), with the lateral cyclic on the flight-test side (> 0).
TEST(TrimBo105, EightyKnotsFullFidelity) {
  const Scenario s = trim80(
      "modes_per_dof: 6, elements: 20, inflow_states: 62, modal_damping: 0.05, unsteady_aero: "
      "true");
  const TrimSolution t = trim_free_flight(s);
  ASSERT_TRUE(t.converged);
  EXPECT_LT(t.iterations, 15);
  EXPECT_GT(t.controls[2] * kDeg, 0.0);
  EXPECT_NEAR(t.power_w / 1e3, 279, 0.3 * 279);
  std::printf(
      "80 kt, 6 modes, 62 states, LB: theta0 %.2f theta1s %.2f theta1c %.2f deg, %.0f kW, "
      "%d iterations\n",
      t.controls[0] * kDeg, t.controls[1] * kDeg, t.controls[2] * kDeg, t.power_w / 1e3,
      t.iterations);
}

// With Leishman-Beddoes aerodynamics the 80 kt trim converges too; at 80 kt the blades stay
// attached (no dynamic stall), so the trim is close to the quasi-steady one: controls within
// 0.3 deg, attitude within 0.3 deg, power within 3 % (the unsteady increments are small there).
TEST(TrimBo105, EightyKnotsWithUnsteadyAerodynamics) {
  const auto scenario = [](bool unsteady) {
    return trim80(std::string("modes_per_dof: 3, elements: 20, modal_damping: 0.05, "
                              "unsteady_aero: ") +
                  (unsteady ? "true" : "false"));
  };
  const TrimSolution qs = trim_free_flight(scenario(false));
  const TrimSolution lb = trim_free_flight(scenario(true));
  ASSERT_TRUE(qs.converged);
  ASSERT_TRUE(lb.converged);
  EXPECT_LT(lb.iterations, 10);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(lb.controls[i] * kDeg, qs.controls[i] * kDeg, 0.3) << i;
  EXPECT_NEAR(lb.pitch * kDeg, qs.pitch * kDeg, 0.3);
  EXPECT_NEAR(lb.roll * kDeg, qs.roll * kDeg, 0.3);
  EXPECT_NEAR(lb.power_w, qs.power_w, 0.03 * qs.power_w);
  std::printf(
      "80 kt with Leishman-Beddoes: theta0 %.2f theta1s %.2f theta1c %.2f deg, power %.0f kW "
      "(quasi-steady %.2f %.2f %.2f deg, %.0f kW)\n",
      lb.controls[0] * kDeg, lb.controls[1] * kDeg, lb.controls[2] * kDeg, lb.power_w / 1e3,
      qs.controls[0] * kDeg, qs.controls[1] * kDeg, qs.controls[2] * kDeg, qs.power_w / 1e3);
}

}  // namespace
}  // namespace heliflex

namespace heliflex {
namespace {

// Against the paper's Table 1 analysis column (heliflex/table1.hpp), state derivatives.
// Yardstick: same sign and |ours - analysis| <= |analysis| (within a factor of two) for the
// derivatives named in `checked` (those the paper and the identifications agree on); the others
// are printed only.
void expect_against_table1(const Derivatives& d, std::initializer_list<std::string> checked) {
  for (const auto& e : kTable1) {  // the state derivatives of the paper's Table 1 (table1.hpp)
    if (e.control) continue;
    const double ours = derivative(d, e);
    const bool check = std::find(checked.begin(), checked.end(), e.name) != checked.end();
    std::printf("%-3s ours %9.4f  paper %9.4f%s\n", e.name, ours, e.analysis,
                check ? "" : "  (reported only)");
    if (!check) continue;
    EXPECT_GT(ours * e.analysis, 0.0) << e.name << " sign";
    EXPECT_LE(std::abs(ours - e.analysis), std::abs(e.analysis)) << e.name;
  }
}

// The flight does not depend on what was computed before it (issue 33 item 7): the same
// scenario with and without `derivatives: true` starts its flight from the same rotor state,
// clock and tail inflow, and flies the same (airframe_state.csv of 0.2 s byte-identical). A
// regression test of our own determinism, not a physics check.
TEST(TrimBo105, FlightStartsFromTheSameStateWithAndWithoutDerivatives) {
  const Scenario plain = trim80("modes_per_dof: 3, elements: 12");
  const Scenario with = trim80("modes_per_dof: 3, elements: 12", "derivatives: true\n");
  const TrimRun a = trim_for_flight(plain), b = trim_for_flight(with);
  ASSERT_TRUE(a.trim.converged && b.trim.converged);
  ASSERT_TRUE(b.derivatives.has_value());
  const auto* ra = dynamic_cast<const rotor::RotorRole*>(a.trim.rotor.get());
  const auto* rb = dynamic_cast<const rotor::RotorRole*>(b.trim.rotor.get());
  ASSERT_TRUE(ra && rb);
  EXPECT_TRUE(ra->state() == rb->state());
  EXPECT_EQ(a.trim.rotor_time_s, b.trim.rotor_time_s);
  EXPECT_EQ(a.trim.tail_inflow, b.trim.tail_inflow);
  std::string recorded[2];
  int i = 0;
  for (const TrimRun* r : {&a, &b}) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("heliflex-flight-start-" + std::to_string(i));
    std::filesystem::remove_all(dir);
    Scenario flight = r == &a ? plain : with;
    flight.n_steps = 100;
    {
      Recorder rec(dir.string());
      fly_from_trim(r == &a ? plain : with, flight, r->trim, &rec);
    }
    std::ifstream in(dir / "airframe_state.csv");
    std::stringstream text;
    text << in.rdbuf();
    recorded[i++] = text.str();
    std::filesystem::remove_all(dir);
  }
  EXPECT_GT(recorded[0].size(), 1000u);
  EXPECT_EQ(recorded[0], recorded[1]);
}

// Stability derivatives at 80 kt against Table 1, at 3 modes and uniform inflow: all but Lw
// (ours negative, paper +0.12) and Mu (small) within the yardstick.
TEST(TrimBo105, DerivativesAgainstTable1) {
  const Scenario s =
      trim80("modes_per_dof: 3, elements: 20, modal_damping: 0.05", "derivatives: true\n");
  const TrimSolution t = trim_free_flight(s);
  ASSERT_TRUE(t.converged);
  expect_against_table1(stability_derivatives(s, t),
                        {"Xu", "Yv", "Zw", "Mw", "Lv", "Mp", "Mq", "Lp", "Lq"});
}

// The same at the paper's fidelity (6 modes, 20 elements, 62 Peters-He states,
// Leishman-Beddoes, the blade file's structural damping; deploy/scenarios/default.yaml), the
// derivatives after the trim with one evaluator as heliflex-sim and the supervisor take them:
// every state derivative but Mu has the paper's sign and is within the yardstick (Lq, 6.2 /s
// against 3.16, only just), and Mu has the paper's sign (it is 5 times the paper's, inside the
// identifications' 0.0078-0.029).
// Then which part of the model sets each derivative (issue 17 item 5): the same central
// differences part by part (rotor hub loads, fuselage fits, horizontal stabiliser, fin, tail
// rotor, gravity). Asserted: the parts sum to the derivatives of the whole, each within 2 % of
// its magnitude or 0.005. The two are separate passes, each starting from the trim's own
// evaluation (history-free, issue 16), so they take the same evaluations. The table it prints is
// docs/DESIGN.md section 4's, "Where Table 1's outliers come from".
TEST(TrimBo105, DerivativesAgainstTable1FullFidelity) {
  const Scenario s =
      trim80("modes_per_dof: 6, elements: 20, inflow_states: 62, unsteady_aero: true",
             "derivatives: true\n");
  InProcessTrimEvaluator ev(s);
  const TrimRun run = trim_for_flight(s, ev);
  ASSERT_TRUE(run.trim.converged);
  ASSERT_TRUE(run.derivatives.has_value());
  expect_against_table1(*run.derivatives,
                        {"Xu", "Yv", "Zw", "Mw", "Lv", "Lw", "Mp", "Mq", "Lp", "Lq"});
  EXPECT_GT(run.derivatives->A(4, 0), 0.0) << "Mu sign";
  const DerivativeParts parts = derivative_parts(s, run.trim, ev);
  std::printf("%-9s %9s", "", "total");
  for (const char* n : kAirframePartNames) std::printf(" %11.11s", n);
  std::printf("   paper\n");
  for (const auto& e : kTable1) {
    if (e.control) continue;
    double sum = 0;
    std::string line;
    for (std::size_t k = 0; k < parts.A.size(); ++k) {
      Derivatives dk;
      dk.A = parts.A[k];
      dk.B = parts.B[k];
      const double v = derivative(dk, e);
      sum += v;
      line += fmt::format(" {:11.4f}", v);
    }
    const double total = derivative(*run.derivatives, e);
    std::printf("%-9s %9.4f%s %7.4f\n", e.name, total, line.c_str(), e.analysis);
    EXPECT_NEAR(sum, total, std::max(0.02 * std::abs(total), 0.005)) << e.name;
  }
}

}  // namespace
}  // namespace heliflex

namespace heliflex {
namespace {

// Trim sweep against the flight test (Padfield 1996, deploy/aircraft/bo105-flight-test-trim.csv)
// at its hover, 48 kt and 100 kt points. Tolerances (coarser than the paper's Fig. 4, see the
// file header): collective at the root 3 deg, longitudinal cyclic 2 deg (the flight-test value
// of the 100 kt row is at 105 kt, and the paper too under-predicts theta1s for mu >= 0.15),
// pitch 1.5 deg, power 30 %. Lateral cyclic is printed, not checked (uniform inflow has no
// lateral gradient).
TEST(TrimBo105, SweepAgainstFlightTest) {
  struct Point {
    double kt, theta0, theta1s, pitch, power;
  };
  const Point ft[] = {
      {0, 14.26, 2.0, 2.71, 393}, {48, 12.09, -0.82, 0.12, 217}, {100, 14.51, -3.17, -4.34, 352}};
  for (const Point& p : ft) {
    const Scenario s = parse_scenario(
        "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: " + std::to_string(p.kt) +
            ", altitude_m: 100}\nfidelity: {modes_per_dof: 3, elements: 20, modal_damping: 0.05}\n"
            "run: {dt_s: 0.002, duration_s: 1}\ntrim: {type: free_flight}\n",
        "sweep.yaml");
    const TrimSolution t = trim_free_flight(s);
    ASSERT_TRUE(t.converged) << p.kt;
    const double th0 = t.controls[0] * kDeg + 6.0;
    std::printf(
        "%5.0f kt: theta0 %.2f (%.2f) theta1s %.2f (%.2f) theta1c %.2f pitch %.2f (%.2f) "
        "power %.0f (%.0f)\n",
        p.kt, th0, p.theta0, t.controls[1] * kDeg, p.theta1s, t.controls[2] * kDeg, t.pitch * kDeg,
        p.pitch, t.power_w / 1e3, p.power);
    EXPECT_NEAR(th0, p.theta0, 3.0) << p.kt;
    EXPECT_NEAR(t.controls[1] * kDeg, p.theta1s, 2.0) << p.kt;
    EXPECT_NEAR(t.pitch * kDeg, p.pitch, 1.5) << p.kt;
    EXPECT_NEAR(t.power_w / 1e3, p.power, 0.3 * p.power) << p.kt;
  }
}

}  // namespace
}  // namespace heliflex

#include "heliflex/harness.hpp"

namespace heliflex {
namespace {

// The response starts from equilibrium (the paper stresses it before applying inputs): flying
// 1 s from the 80 kt trim with the trim's rotor, the body rates stay below 0.01 rad/s (measured
// 0.0043) and the
// velocity within 0.1 m/s of the trim.
// The flight scenario after a trim: it carries the trim controls (inputs are offsets from them).
// Rows of a recorded CSV file (header skipped), as numbers.
std::vector<std::vector<double>> csv_rows(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) v.push_back(std::stod(f));
    rows.push_back(std::move(v));
  }
  return rows;
}

// The flight after a trim (flight_scenario), optionally shortened to duration_s.
Scenario flight_from(const Scenario& s, const TrimSolution& t, double duration_s = -1) {
  if (duration_s <= 0) return flight_scenario(s, t);
  YAML::Node root = YAML::Clone(s.root);
  root["run"]["duration_s"] = duration_s;
  YAML::Emitter em;
  em << root;
  return flight_scenario(parse_scenario(em.c_str(), s.file), t);
}

TEST(TrimBo105, FlightFromTrimStartsInEquilibrium) {
  const Scenario s = trim80();
  const TrimSolution t = trim_free_flight(s);
  ASSERT_TRUE(t.converged);
  const Scenario flight = flight_from(s, t);
  const std::string dir =
      (std::filesystem::temp_directory_path() / "heliflex-trim-equilibrium").string();
  Recorder rec(dir);
  fly_from_trim(s, flight, t, &rec);
  rec.flush();
  double u0 = 0, w0 = 0, max_rate = 0, max_dv = 0;
  bool first = true;
  for (const auto& v : csv_rows(dir + "/airframe_state.csv")) {
    if (first) {
      u0 = v[5];
      w0 = v[7];
      first = false;
    }
    max_rate = std::max({max_rate, std::abs(v[8]), std::abs(v[9]), std::abs(v[10])});
    max_dv = std::max({max_dv, std::abs(v[5] - u0), std::abs(v[7] - w0)});
  }
  std::printf("flight from trim: max body rate %.2e rad/s, max velocity change %.2e m/s\n",
              max_rate, max_dv);
  EXPECT_LT(max_rate, 0.01);
  EXPECT_LT(max_dv, 0.1);
}

// The fuselage's accelerations in the blades (fidelity.hub_accelerations, the default) add no
// numerical oscillation to the coupled march. Fed back with the staggered coupling's one-step
// lag, the same accelerations first diverged (roll acceleration x -1.24 per step: NaN within
// 0.1 s), then, with the rigid rotor's inertia moved into the airframe's, rang at two steps
// per cycle (rms second difference of the roll acceleration 5.4 rad/s^2 in a doublet against
// 0.35 without accelerations, 6 modes; measured in session 17). With the blades advanced on
// the accelerations of their own step (ElasticRotor::deferred_advance) the roll acceleration
// of a lateral-cyclic doublet flown from the trim is no rougher than without accelerations
// (measured 0.24 against 0.35 at the main job's fidelity); asserted: at most 1.2 times. A
// regression of our own model, not a reference solution.
TEST(TrimBo105, HubAccelerationsAddNoTwoStepOscillation) {
  const std::string doublet =
      "controls: {inputs: [{control: theta1c, shape: doublet, start_s: 0.1, width_s: 0.3, "
      "amplitude_deg: 1.0}]}\n";
  auto roughness = [&](bool accelerations) {
    const Scenario s = trim80(fmt::format("modes_per_dof: 3, elements: 20, modal_damping: 0.05, "
                                          "hub_accelerations: {}",
                                          accelerations),
                              doublet);
    const TrimSolution t = trim_free_flight(s);
    EXPECT_TRUE(t.converged);
    const Scenario flight = flight_from(s, t);
    const std::string dir =
        (std::filesystem::temp_directory_path() / fmt::format("heliflex-hub-acc-{}", accelerations))
            .string();
    {
      Recorder rec(dir);
      fly_from_trim(s, flight, t, &rec);
    }
    std::vector<double> p_dot;
    for (const auto& v : csv_rows(dir + "/airframe_state.csv")) p_dot.push_back(v[21]);
    double sum = 0;
    for (std::size_t k = 2; k < p_dot.size(); ++k)
      sum += std::pow(p_dot[k] - 2 * p_dot[k - 1] + p_dot[k - 2], 2);
    std::filesystem::remove_all(dir);
    EXPECT_GT(p_dot.size(), 400u);
    return std::sqrt(sum / static_cast<double>(p_dot.size() - 2));
  };
  const double with = roughness(true), without = roughness(false);
  std::printf(
      "rms second difference of p_dot: %.3f rad/s^2 with hub accelerations, %.3f "
      "without\n",
      with, without);
  EXPECT_TRUE(std::isfinite(with));
  EXPECT_LT(with, 1.2 * without);
  EXPECT_GT(without, 0.0);
}

// The blades' modal inertia taken implicitly (RotorLoads.modal_inertia; services/rotor/README.md,
// "Coupling with the airframe"): the live fidelity (3 modes, uniform inflow) with the blade
// file's structural damping, trimmed at 80 kt and flown 24 s with the SCAS and no input, keeps
// still. Taken explicitly (the loads' instantaneous dependence on the airframe's accelerations
// through the modal accelerations fed back one step late) this flight grew a 12 Hz roll
// oscillation from about 8 s to a limit cycle of +-1.3 rad/s (measured 2026-12-22; dt 1 ms
// nearly neutral; 5 % modal damping on every mode hid it). Criterion: a trimmed aircraft holds
// its rates at the trim's (|p| under 0.02 rad/s) and they do not grow (the last 4 s no larger
// than 4-8 s). Regression of our own behaviour, not a published reference.
TEST(TrimBo105, HubAccelerationsCoupledWithoutAGrowingOscillation) {
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 80, altitude_m: 500}\n"
      "fidelity: {modes_per_dof: 3, elements: 20, inflow_states: uniform}\n"
      "run: {dt_s: 0.002, duration_s: 24}\ntrim: {type: free_flight}\ncontrols: {scas: true}\n",
      "live80.yaml");
  const TrimSolution t = trim_free_flight(s);
  ASSERT_TRUE(t.converged);
  const Scenario flight = flight_from(s, t);
  const std::string dir =
      (std::filesystem::temp_directory_path() / "heliflex-modal-inertia").string();
  {
    Recorder rec(dir);
    fly_from_trim(s, flight, t, &rec);
  }
  double early = 0, late = 0;
  for (const auto& v : csv_rows(dir + "/airframe_state.csv")) {
    if (v[1] >= 4 && v[1] < 8) early = std::max(early, std::abs(v[8]));
    if (v[1] >= 20) late = std::max(late, std::abs(v[8]));
  }
  const auto loads = csv_rows(dir + "/rotor_loads.csv");
  ASSERT_FALSE(loads.empty());
  const auto& j = loads.back();  // J11 is column 17; J44 32, J55 35, J66 37
  std::printf(
      "max |p|: %.4f rad/s at 4-8 s, %.4f at 20-24 s; modal inertia J11 %.1f kg, J33 "
      "%.1f kg, J44 %.0f, J55 %.0f, J66 %.0f kg m^2\n",
      early, late, j[17], j[28], j[32], j[35], j[37]);
  std::filesystem::remove_all(dir);
  EXPECT_LT(late, 0.02);
  EXPECT_LE(late, early + 1e-3);
  EXPECT_GT(j[32], 0.0);  // the roll block: the flap modes' participation
}

}  // namespace
}  // namespace heliflex

namespace heliflex {
namespace {

// Wind-tunnel trim (the paper's loads cases): the rotor alone at mu 0.197 and 4.5 deg shaft
// angle trimmed to a thrust coefficient and zero hub moments converges from the analytic
// collective in under 10 iterations to thrust within 0.1 % and hub moments within 0.1 % of
// T R (its tolerance), and more thrust needs more collective. Source of the case: Goulos et al.
// 2014, Figs. 5-6 (targets of our own, see deploy/scenarios/bo105-mu0197-wind-tunnel.yaml).
TEST(TrimBo105, WindTunnelToThrustAndHubMoments) {
  const auto scenario = [](double ct) {
    return parse_scenario(
        "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 83, altitude_m: 0}\n"
        "fidelity: {modes_per_dof: 3, elements: 20, modal_damping: 0.05}\n"
        "run: {dt_s: 0.002, duration_s: 0.2}\n"
        "trim: {type: wind_tunnel, advance_ratio: 0.197, shaft_angle_deg: 4.5, "
        "thrust_coefficient: " +
            std::to_string(ct) + "}\n",
        "wt.yaml");
  };
  const TrimSolution a = trim_wind_tunnel(scenario(0.0050));
  for (const auto& l : a.log) std::printf("%s\n", l.c_str());
  ASSERT_TRUE(a.converged);
  EXPECT_LT(a.iterations, 10);
  EXPECT_LT(a.residual_norm, 1e-3);
  EXPECT_EQ(a.controls[3], 0.0);
  const TrimSolution b = trim_wind_tunnel(scenario(0.0060));
  ASSERT_TRUE(b.converged);
  EXPECT_GT(b.controls[0], a.controls[0] + 0.2 / kDeg);
  std::printf(
      "wind tunnel mu 0.197: C_T 0.0050 theta0 %.2f theta1s %.2f theta1c %.2f deg, %.0f kW; "
      "C_T 0.0060 theta0 %.2f deg\n",
      a.controls[0] * kDeg, a.controls[1] * kDeg, a.controls[2] * kDeg, a.power_w / 1e3,
      b.controls[0] * kDeg);
}

}  // namespace
}  // namespace heliflex

namespace heliflex {
namespace {

// The shipped near-hover control-response scenario (Figs. 7-9 of the paper, mu 0.040, our own
// lateral-cyclic doublet: deploy/scenarios/bo105-near-hover-lateral.yaml) trims, stays in
// equilibrium until the input (body rates below 0.01 rad/s, the paper's emphasis), and answers
// on axis: the roll rate peaks above 5 deg/s and above twice the pitch rate during the doublet.
TEST(TrimBo105, NearHoverLateralManoeuvre) {
  const Scenario s = load_scenario_file(std::string(HELIFLEX_SOURCE_DIR) +
                                        "/deploy/scenarios/bo105-near-hover-lateral.yaml");
  const TrimSolution t = trim_free_flight(s);
  ASSERT_TRUE(t.converged);
  const Scenario flight = flight_from(s, t, 2.5);
  const std::string dir =
      (std::filesystem::temp_directory_path() / "heliflex-near-hover-lateral").string();
  Recorder rec(dir);
  fly_from_trim(s, flight, t, &rec);
  rec.flush();
  double before = 0, p_peak = 0, q_peak = 0;
  for (const auto& v : csv_rows(dir + "/airframe_state.csv")) {
    const double time = v[1];
    if (time < 0.5) {
      before = std::max({before, std::abs(v[8]), std::abs(v[9]), std::abs(v[10])});
    } else {
      p_peak = std::max(p_peak, std::abs(v[8]));
      q_peak = std::max(q_peak, std::abs(v[9]));
    }
  }
  std::printf("near hover: rates before the input < %.2e rad/s; peak p %.1f deg/s, q %.1f deg/s\n",
              before, p_peak * kDeg, q_peak * kDeg);
  EXPECT_LT(before, 0.01);
  EXPECT_GT(p_peak * kDeg, 5.0);
  EXPECT_GT(p_peak, 2 * q_peak);
}

}  // namespace
}  // namespace heliflex
