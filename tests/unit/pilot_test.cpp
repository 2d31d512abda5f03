// Unit tests of live and replayed controls (issue 15): the aircraft's control travel, pilot
// input checks, the controls.source keys, controls.csv read back exactly, the stick script and
// the device mapping, and a device through SDL's virtual joystick.
#include <SDL2/SDL.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "heliflex/control_schedule.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/harness.hpp"
#include "heliflex/models.hpp"
#include "heliflex/pilot_controls.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/schema.hpp"
#include "heliflex/stick.hpp"
#include "heliflex/stick_device.hpp"
#include "heliflex/trim.hpp"

namespace heliflex {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
const std::string kBo105 = std::string(HELIFLEX_SOURCE_DIR) + "/deploy/aircraft/bo105.yaml";

std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("heliflex-pilot-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

ControlSample trim_controls() {
  ControlSample t;
  t.theta0 = 7 * kDeg;
  t.theta1s = -1 * kDeg;
  t.theta1c = 0.5 * kDeg;
  t.theta0tr = 3 * kDeg;
  return t;
}

TEST(ControlTravel, Bo105CentreIsTheTrimAndTheSignsAreTheRotors) {
  const ControlTravel tr = load_control_travel(kBo105);
  ASSERT_TRUE(tr.centre_on_trim);
  const ControlSample trim = trim_controls();
  PilotSample centre;
  centre.collective = 0.5;
  const ControlSample c = blade_angles(tr, trim, centre);
  EXPECT_EQ(c.theta0, trim.theta0);
  EXPECT_EQ(c.theta1s, trim.theta1s);
  EXPECT_EQ(c.theta1c, trim.theta1c);
  EXPECT_EQ(c.theta0tr, trim.theta0tr);
  // Full travel moves each angle by half its range about the trim, in the rotor's signs.
  PilotSample full = centre;
  full.collective = 1;
  full.longitudinal = 1;
  full.lateral = 1;
  full.pedals = 1;
  const ControlSample f = blade_angles(tr, trim, full);
  EXPECT_NEAR(f.theta0 - trim.theta0, 9 * kDeg, 1e-15);        // lever up: more collective
  EXPECT_NEAR(f.theta1s - trim.theta1s, -10 * kDeg, 1e-15);    // stick forward: disc forward
  EXPECT_NEAR(f.theta1c - trim.theta1c, -7 * kDeg, 1e-15);     // stick right: roll right
  EXPECT_NEAR(f.theta0tr - trim.theta0tr, -14 * kDeg, 1e-15);  // right pedal: nose right
  // Linear in between.
  PilotSample quarter = centre;
  quarter.lateral = -0.25;
  EXPECT_NEAR(blade_angles(tr, trim, quarter).theta1c - trim.theta1c, 1.75 * kDeg, 1e-15);
}

// stick_positions inverts blade_angles (both centres), and gives the travel's centre at the trim.
TEST(ControlTravel, StickPositionsInvertBladeAngles) {
  ControlTravel tr = load_control_travel(kBo105);
  const ControlSample trim = trim_controls();
  PilotSample p;
  p.collective = 0.8;
  p.longitudinal = -0.3;
  p.lateral = 0.6;
  p.pedals = -0.9;
  for (const bool centre : {true, false}) {
    tr.centre_on_trim = centre;
    const PilotSample back = stick_positions(tr, trim, blade_angles(tr, trim, p));
    EXPECT_NEAR(back.collective, p.collective, 1e-14) << centre;
    EXPECT_NEAR(back.longitudinal, p.longitudinal, 1e-14) << centre;
    EXPECT_NEAR(back.lateral, p.lateral, 1e-14) << centre;
    EXPECT_NEAR(back.pedals, p.pedals, 1e-14) << centre;
  }
  tr.centre_on_trim = true;
  const PilotSample at_trim = stick_positions(tr, trim, trim);
  EXPECT_NEAR(at_trim.collective, 0.5, 1e-15);
  EXPECT_NEAR(at_trim.longitudinal, 0, 1e-15);
  // A travel with equal ends: its centre.
  tr.pedals = {5 * kDeg, 5 * kDeg};
  EXPECT_EQ(stick_positions(tr, trim, trim).pedals, 0);
}

TEST(ControlTravel, AbsoluteCentreAndBadSectionsAreRefusedByName) {
  const auto d = temp_dir("travel");
  const std::string abs = write(d / "a.yaml", R"(controls:
  centre: absolute
  collective_deg: {at_min: 0, at_max: 20}
  longitudinal_deg: {at_min: 8, at_max: -8}
  lateral_deg: {at_min: 6, at_max: -6}
  pedals_deg: {at_min: 18, at_max: -6}
)");
  const ControlTravel tr = load_control_travel(abs);
  PilotSample p;
  p.collective = 0.25;
  p.pedals = 0;
  const ControlSample c = blade_angles(tr, trim_controls(), p);
  EXPECT_NEAR(c.theta0, 5 * kDeg, 1e-15);
  EXPECT_NEAR(c.theta1s, 0, 1e-15);
  EXPECT_NEAR(c.theta0tr, 6 * kDeg, 1e-15);
  auto refused = [&](const std::string& text, const std::string& key) {
    const std::string f = write(d / "bad.yaml", text);
    try {
      load_control_travel(f);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), f);
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused("airframe: {}\n", "controls");
  std::string text = std::string(R"(controls:
  centre: trim
  collective_deg: {at_min: 5, at_max: 5}
  longitudinal_deg: {at_min: 8, at_max: -8}
  lateral_deg: {at_min: 6, at_max: -6}
  pedals_deg: {at_min: 18, at_max: -6}
)");
  refused(text, "controls.collective_deg");
  refused(R"(controls:
  centre: trim
  collective_deg: {at_min: 0, at_max: 40}
  longitudinal_deg: {at_min: 8, at_max: -8}
  lateral_deg: {at_min: 6, at_max: -6}
  pedals_deg: {at_min: 18, at_max: -6}
)",
          "controls.collective_deg.at_max");
  refused("controls: {centre: middle}\n", "controls.centre");
}

TEST(PilotInput, OutOfTravelAndNonFiniteValuesAreNamedNeverClamped) {
  PilotSample p;
  p.collective = 0.5;
  EXPECT_EQ(pilot_sample_problem(p), "");
  p.collective = 1.0;
  p.longitudinal = -1.0;
  EXPECT_EQ(pilot_sample_problem(p), "");
  p.lateral = 1.5;
  EXPECT_EQ(pilot_sample_problem(p), "lateral 1.5 outside [-1, 1]");
  p.lateral = 0;
  p.collective = -0.01;
  EXPECT_EQ(pilot_sample_problem(p), "collective -0.01 outside [0, 1]");
  p.collective = 0.5;
  p.pedals = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pilot_sample_problem(p), "pedals nan outside [-1, 1]");
}

Scenario bo105_with(const std::string& controls, const std::string& run) {
  return parse_scenario("system: bo105\naircraft: " + kBo105 + "\nflight: {speed_kt: 0}\nrun: " +
                            run + "\ncontrols: " + controls + "\n",
                        "s.yaml");
}

TEST(ControlSourceKeys, LiveNeedsPacingAndAnAircraftReplayAFile) {
  const std::string paced = "{dt_s: 0.002, duration_s: 0.1, pacing: real_time}";
  EXPECT_EQ(bo105_with("{source: live}", paced).controls_source, ControlSource::kLive);
  auto refused = [](auto f, const std::string& key) {
    try {
      f();
      ADD_FAILURE() << "accepted; expected a refusal of " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  refused([] { bo105_with("{source: live}", "{dt_s: 0.002, duration_s: 0.1}"); },
          "controls.source");
  refused(
      [] {
        parse_scenario(
            "system: verification_two_mass\nrun: {dt_s: 0.001, duration_s: 0.1, pacing: "
            "real_time}\ncontrols: {source: live}\n",
            "s.yaml");
      },
      "controls.source");
  refused(
      [&] {
        bo105_with(
            "{source: live, inputs: [{control: theta0, shape: step, start_s: 0, "
            "amplitude_deg: 1}]}",
            paced);
      },
      "controls.inputs");
  refused([&] { bo105_with("{source: schedule, stale_input_s: 1}", paced); },
          "controls.stale_input_s");
  refused([&] { bo105_with("{source: live, stale_input_s: 0}", paced); }, "controls.stale_input_s");
  refused([&] { bo105_with("{source: replay}", paced); }, "controls.replay_file");
  refused([&] { bo105_with("{source: live, replay_file: x.csv}", paced); }, "controls.replay_file");
  refused([&] { bo105_with("{source: stick}", paced); }, "controls.source");
}

TEST(LiveControls, HoldTheTrimUntilAPilotInputThenFlyTheNewest) {
  const Scenario s = bo105_with(
      "{source: live, trim: {theta0_deg: 7, theta1s_deg: -1, theta1c_deg: 0.5, theta0tr_deg: 3}}",
      "{dt_s: 0.002, duration_s: 0.1, pacing: real_time}");
  auto m = make_controls_model(s);
  ASSERT_TRUE(m->live());
  const ControlSample before = m->inputs(3, 0.006);
  EXPECT_EQ(before.step, 3);
  EXPECT_EQ(before.t, 0.006);
  EXPECT_NEAR(before.theta0, 7 * kDeg, 1e-15);
  EXPECT_NEAR(before.theta0tr, 3 * kDeg, 1e-15);
  PilotSample p;
  p.collective = 0.75;
  p.lateral = -1;
  m->set_pilot(p);
  const ControlSample after = m->inputs(4, 0.008);
  EXPECT_NEAR(after.theta0, (7 + 4.5) * kDeg, 1e-14);
  EXPECT_NEAR(after.theta1c, (0.5 + 7) * kDeg, 1e-14);
  EXPECT_NEAR(after.theta1s, -1 * kDeg, 1e-15);
  EXPECT_EQ(m->inputs(5, 0.010).theta0, after.theta0);  // held until the next input
}

TEST(ReplayControls, ARecordedControlsCsvIsReadBackBitForBit) {
  const auto d = temp_dir("replay");
  std::vector<ControlSample> flown;
  {
    Recorder rec(d.string());
    for (int k = 0; k < 50; ++k) {
      ControlSample c;
      c.step = k;
      c.t = k * 0.002;
      c.theta0 = 0.1 + 1e-3 * std::sin(0.37 * k) / 3.0;  // digits that need all 17
      c.theta1s = -std::exp(-0.1 * k) / 7.0;
      c.theta1c = 1.0 / (k + 3.0);
      c.theta0tr = std::numbers::pi / (k + 11.0);
      c.aux[2] = 1e-300 * k;
      rec.record(c);
      flown.push_back(c);
    }
  }
  const std::vector<ControlSample> back = read_controls_csv((d / "controls.csv").string());
  ASSERT_EQ(back.size(), flown.size());
  for (std::size_t k = 0; k < flown.size(); ++k) {
    EXPECT_EQ(back[k].step, flown[k].step);
    EXPECT_EQ(back[k].t, flown[k].t);
    EXPECT_EQ(back[k].theta0, flown[k].theta0);
    EXPECT_EQ(back[k].theta1s, flown[k].theta1s);
    EXPECT_EQ(back[k].theta1c, flown[k].theta1c);
    EXPECT_EQ(back[k].theta0tr, flown[k].theta0tr);
    EXPECT_EQ(back[k].aux, flown[k].aux);
  }
  // As a controls model: the steps of a run of the same dt, exactly; another dt or a longer
  // run is refused naming the file.
  const std::string csv = (d / "controls.csv").string();
  auto replay = [&](const std::string& run) {
    return make_controls_model(bo105_with("{source: replay, replay_file: " + csv + "}", run));
  };
  auto m = replay("{dt_s: 0.002, duration_s: 0.1}");
  EXPECT_EQ(m->inputs(17, 0.034).theta1c, flown[17].theta1c);
  for (const char* run : {"{dt_s: 0.001, duration_s: 0.04}", "{dt_s: 0.002, duration_s: 0.2}"}) {
    try {
      replay(run);
      ADD_FAILURE() << "accepted " << run;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "controls.replay_file");
      EXPECT_NE(std::string(e.what()).find(csv), std::string::npos) << e.what();
    }
  }
  // Damaged files: a line and what is wrong.
  auto bad = [&](const std::string& text, const std::string& where) {
    const std::string f = write(d / "bad.csv", text);
    try {
      read_controls_csv(f);
      ADD_FAILURE() << "accepted " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), f);
      EXPECT_EQ(e.key(), where) << e.what();
    }
  };
  const std::string header =
      "step,t[s],theta0[rad],theta1s[rad],theta1c[rad],theta0tr[rad],aux0[N],aux1[N],aux2[N],"
      "aux3[N]\n";
  bad("step,t\n0,0\n", "line 1");
  bad(header + "0,0,1,2,3,4,0,0,0,0\n2,0.004,1,2,3,4,0,0,0,0\n", "line 3");
  bad(header + "0,0,1,2,3,nan,0,0,0,0\n", "line 2");
  bad(header + "0,0,1,2,3,4,0,0,0\n", "line 2");
  bad(header + "0,0,1,2,3,4,0,0,0,0,5\n", "line 2");
  EXPECT_THROW(read_controls_csv((d / "none.csv").string()), ConfigError);
}

TEST(StickScript, InterpolatesInTimeAndRefusesBadRowsByLine) {
  const auto d = temp_dir("script");
  const std::string f = write(d / "s.csv",
                              "t_s,collective,longitudinal,lateral,pedals,trim_release,scas_on\n"
                              "0,0.5,0,0,0,0,0\n"
                              "# a comment\n"
                              "1,0.7,0.2,-0.4,0.1,1,1\n");
  const auto rows = stick::load_script(f);
  ASSERT_EQ(rows.size(), 2u);
  const PilotSample mid = stick::script_at(rows, 0.5);
  EXPECT_NEAR(mid.collective, 0.6, 1e-15);
  EXPECT_NEAR(mid.longitudinal, 0.1, 1e-15);
  EXPECT_NEAR(mid.lateral, -0.2, 1e-15);
  EXPECT_FALSE(mid.scas_on);  // buttons as the row before
  EXPECT_TRUE(stick::script_at(rows, 5.0).scas_on);
  EXPECT_EQ(stick::script_at(rows, 5.0).collective, 0.7);  // held after the end
  auto bad = [&](const std::string& body, const std::string& where) {
    const std::string b = write(d / "b.csv", "t_s,collective,longitudinal,lateral,pedals\n" + body);
    try {
      stick::load_script(b);
      ADD_FAILURE() << "accepted " << body;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), where) << e.what();
    }
  };
  bad("0,1.5,0,0,0\n", "line 2");               // collective outside its travel
  bad("0.1,0.5,0,0,0\n", "line 2");             // does not start at 0
  bad("0,0.5,0,0,0\n0,0.5,0,0,0\n", "line 3");  // t does not increase
  bad("0,0.5,0,0\n", "line 2");                 // 4 columns
  bad("0,0.5,0,0,0,2,0\n", "line 2");           // a button of 2
  bad("0,0.5,x,0,0\n", "line 2");
  bad("", "(file)");
}

TEST(StickMapping, InversionDeadBandExpoAndTheScasToggle) {
  stick::AxisMap a;
  a.dead_band = 0.1;
  EXPECT_EQ(stick::shape_axis(a, 0.05), 0.0);
  EXPECT_EQ(stick::shape_axis(a, -0.1), 0.0);
  EXPECT_NEAR(stick::shape_axis(a, 0.55), 0.5, 1e-15);
  EXPECT_NEAR(stick::shape_axis(a, -1.0), -1.0, 1e-15);
  a.invert = true;
  EXPECT_NEAR(stick::shape_axis(a, -1.0), 1.0, 1e-15);
  a = stick::AxisMap{};
  a.expo = 0.5;
  EXPECT_NEAR(stick::shape_axis(a, 0.5), 0.5 * 0.5 + 0.5 * 0.125, 1e-15);
  EXPECT_NEAR(stick::shape_axis(a, 1.0), 1.0, 1e-15);

  const auto m =
      stick::load_mapping(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/sticks/default.yaml");
  stick::StickState st(m);
  std::vector<double> axes{0.0, -1.0, 1.0, -1.0};  // left stick up, right stick right and up
  std::vector<std::uint8_t> buttons{0, 0};
  PilotSample p = st.update(axes, buttons);
  EXPECT_EQ(p.sequence, 1u);
  EXPECT_NEAR(p.collective, 1.0, 1e-15);
  EXPECT_NEAR(p.lateral, 1.0, 1e-15);
  EXPECT_NEAR(p.longitudinal, 1.0, 1e-15);
  EXPECT_EQ(p.pedals, 0.0);
  EXPECT_FALSE(p.scas_on);
  buttons[1] = 1;
  EXPECT_TRUE(st.update(axes, buttons).scas_on);  // pressed: on
  EXPECT_TRUE(st.update(axes, buttons).scas_on);  // held: stays on
  buttons[1] = 0;
  EXPECT_TRUE(st.update(axes, buttons).scas_on);
  buttons[1] = 1;
  EXPECT_FALSE(st.update(axes, buttons).scas_on);  // pressed again: off
  // A device with fewer axes than the mapping names: the missing ones read as centred.
  std::vector<double> two{0.0, 0.0};
  const PilotSample q = st.update(two, buttons);
  EXPECT_EQ(q.lateral, 0.0);
  EXPECT_EQ(q.collective, 0.5);
  EXPECT_EQ(pilot_sample_problem(q), "");
  EXPECT_THROW(
      stick::load_mapping(write(temp_dir("map") / "m.yaml", "collective: {axis: 1, expo: 2}\n")),
      ConfigError);
}

// No key of the stick mapping's schema is dead: the default mapping has every one, and the
// parser looks each up (the other schemas: Schema.EveryKeyIsReadByAParser in unit_tests).
TEST(StickMapping, EveryKeyIsRead) {
  stick::load_mapping(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/sticks/default.yaml");
  const std::set<std::string> read = stick_mapping_schema().read_keys();
  for (const auto& k : stick_mapping_schema().keys())
    EXPECT_TRUE(read.count(k.path)) << k.path << " is never read by load_mapping";
}

TEST(Scas, IncrementsOpposeTheRatesWithinTheirAuthority) {
  const ScasParams p = load_scas(kBo105);
  ControlSample c = trim_controls();
  add_scas(p, {0.01, 0.02, -0.01}, c);  // rad/s: rolling and pitching up, yawing left
  EXPECT_NEAR(c.theta1s - trim_controls().theta1s, -0.15 * 0.02, 1e-15);   // forward cyclic
  EXPECT_NEAR(c.theta1c - trim_controls().theta1c, 0.05 * 0.01, 1e-15);    // left cyclic
  EXPECT_NEAR(c.theta0tr - trim_controls().theta0tr, -0.2 * 0.01, 1e-15);  // right pedal
  ControlSample big = trim_controls();
  add_scas(p, {10, 10, 10}, big);  // far past the authority
  EXPECT_NEAR(big.theta1s - trim_controls().theta1s, -2 * kDeg, 1e-15);
  EXPECT_NEAR(big.theta1c - trim_controls().theta1c, 1.5 * kDeg, 1e-15);
  EXPECT_NEAR(big.theta0tr - trim_controls().theta0tr, 4 * kDeg, 1e-15);
}

// Our own model's behaviour (a regression test, no outside reference): the Bo 105 trimmed at
// 80 kt after a 0.5 s forward-cyclic pulse of 1 deg. Without augmentation the pitch rate keeps
// growing (the unaugmented aircraft is unstable in pitch at this speed, as the derivatives in
// report.json say); with the rate-damping SCAS it is back near zero within about 1 s.
TEST(Scas, RateDampingHoldsThePitchAt80ktAfterAPulse) {
  std::map<bool, std::vector<double>> q;
  for (const bool scas : {false, true}) {
    const Scenario s0 = parse_scenario(
        "system: bo105\naircraft: " + kBo105 +
            "\nflight: {speed_kt: 80, altitude_m: 500}\n"
            "fidelity: {modes_per_dof: 3, elements: 12, inflow_states: uniform, modal_damping: "
            "0.02}\ntrim: {type: free_flight}\nrun: {dt_s: 0.002, duration_s: 4.0}\n"
            "controls:\n  scas: " +
            std::string(scas ? "true" : "false") +
            "\n  inputs:\n    - {control: theta1s, shape: pulse, start_s: 0.5, width_s: 0.5, "
            "amplitude_deg: -1.0}\n",
        "scas.yaml");
    const TrimRun run = trim_for_flight(s0);
    ASSERT_TRUE(run.trim.converged);
    const Scenario s = flight_scenario(s0, run.trim);
    const auto d = temp_dir(scas ? "scas-on" : "scas-off");
    {
      Recorder rec(d.string());
      fly_from_trim(s0, s, run.trim, &rec);
    }
    std::ifstream in(d / "airframe_state.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string cell;
      for (int i = 0; i <= 9; ++i) std::getline(row, cell, ',');  // column 9: q
      q[scas].push_back(std::stod(cell) / kDeg);
    }
    ASSERT_EQ(q[scas].size(), 2001u);
  }
  auto peak = [](const std::vector<double>& v, double from_s, double to_s) {
    double m = 0;
    for (auto k = static_cast<std::size_t>(from_s / 0.002);
         k < static_cast<std::size_t>(to_s / 0.002); ++k)
      m = std::max(m, std::abs(v[k]));
    return m;
  };
  // deg/s: during the pulse both pitch down; afterwards only the augmented one settles.
  EXPECT_GT(peak(q[false], 0.5, 1.0), 3.0);
  EXPECT_GT(peak(q[true], 0.5, 1.0), 3.0);
  EXPECT_GT(peak(q[false], 3.0, 4.0), 10.0);
  EXPECT_LT(peak(q[true], 2.0, 4.0), 1.0);
  EXPECT_LT(peak(q[true], 1.0, 2.0), 0.5 * peak(q[false], 1.0, 2.0));
}

// Every documented file under deploy/ loads: each scenario (and its controls model, the aircraft
// file's travel and SCAS included), each stick mapping and each stick script.
TEST(DeployFiles, EveryScenarioMappingAndScriptLoads) {
  const std::filesystem::path deploy = std::filesystem::path(HELIFLEX_SOURCE_DIR) / "deploy";
  int scenarios = 0, mappings = 0, scripts = 0;
  for (const auto& e : std::filesystem::directory_iterator(deploy / "scenarios")) {
    SCOPED_TRACE(e.path().string());
    const Scenario s = load_scenario_file(e.path().string());
    EXPECT_NE(make_controls_model(s), nullptr);
    ++scenarios;
  }
  for (const auto& e : std::filesystem::directory_iterator(deploy / "sticks")) {
    SCOPED_TRACE(e.path().string());
    if (e.path().extension() == ".yaml") {
      stick::load_mapping(e.path().string());
      ++mappings;
    } else if (e.path().extension() == ".csv") {
      EXPECT_GT(stick::load_script(e.path().string()).size(), 1u);
      ++scripts;
    }
  }
  EXPECT_GE(scenarios, 8);
  EXPECT_GE(mappings, 1);
  EXPECT_GE(scripts, 1);
}

// A device through SDL's virtual joystick, driven by the test: opened by name, its axes read
// and mapped, unplugged (the device is lost) and plugged in again (opened again).
TEST(StickDevice, VirtualJoystickIsReadMappedAndHotPlugged) {
  stick::Devices devices;
  const int index = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_GAMECONTROLLER, 4, 2, 0);
  ASSERT_GE(index, 0) << SDL_GetError();
  devices.want("Virtual");
  std::string changed;
  ASSERT_TRUE(devices.poll(changed)) << "virtual joystick not opened";
  EXPECT_FALSE(changed.empty());
  bool listed = false;
  for (const auto& d : devices.list()) listed = listed || (d.axes == 4 && d.buttons == 2);
  EXPECT_TRUE(listed);
  SDL_Joystick* j = SDL_JoystickFromPlayerIndex(-1);
  for (int i = 0; i < SDL_NumJoysticks() && !j; ++i)
    if (SDL_JoystickIsVirtual(i)) j = SDL_JoystickOpen(i);  // the test's own handle
  ASSERT_NE(j, nullptr);
  ASSERT_EQ(SDL_JoystickSetVirtualAxis(j, 1, -32768), 0);  // left stick full up: lever up
  ASSERT_EQ(SDL_JoystickSetVirtualAxis(j, 2, 16384), 0);   // right stick half right
  ASSERT_EQ(SDL_JoystickSetVirtualAxis(j, 3, 0), 0);
  ASSERT_EQ(SDL_JoystickSetVirtualButton(j, 1, 1), 0);  // SCAS toggle pressed
  devices.poll(changed);
  std::vector<double> axes;
  std::vector<std::uint8_t> buttons;
  devices.read(axes, buttons);
  ASSERT_EQ(axes.size(), 4u);
  ASSERT_EQ(buttons.size(), 2u);
  stick::StickState st(
      stick::load_mapping(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/sticks/default.yaml"));
  const PilotSample p = st.update(axes, buttons);
  EXPECT_NEAR(p.collective, 1.0, 1e-12);
  // 16384/32767 past the 0.03 dead band, with expo 0.3.
  const double x = (16384.0 / 32767.0 - 0.03) / 0.97;
  EXPECT_NEAR(p.lateral, 0.7 * x + 0.3 * x * x * x, 1e-12);
  EXPECT_TRUE(p.scas_on);
  SDL_JoystickClose(j);
  ASSERT_EQ(SDL_JoystickDetachVirtual(index), 0);
  EXPECT_FALSE(devices.poll(changed)) << "the unplugged device is still open";
  EXPECT_FALSE(changed.empty());
  ASSERT_GE(SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_GAMECONTROLLER, 4, 2, 0), 0);
  EXPECT_TRUE(devices.poll(changed)) << "plugged in again, not opened";
}

}  // namespace
}  // namespace heliflex
