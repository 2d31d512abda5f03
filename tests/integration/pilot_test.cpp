// Integration tests of live controls (issue 15) with real processes: a run flown by
// heliflex-stick's scripted pilot over PilotInput, replayed from its controls.csv in
// heliflex-sim and distributed (byte-identical), and a run whose pilot input is missing, stale
// or bad (held and counted). Domains 188-190.
#include <set>
#include <sstream>

#include "run_fixture.hpp"

namespace heliflex::test {
namespace {

class Pilot : public RunFixture {
 protected:
  // The Bo 105 near hover at a fidelity that keeps up at half real time under test load.
  std::string scenario(const std::string& controls, const std::string& pacing) {
    return "system: bo105\naircraft: bo105.yaml\n"
           "flight: {speed_kt: 0, altitude_m: 100}\n"
           "fidelity: {modes_per_dof: 3, elements: 12, modal_damping: 0.02}\n"
           "run: {dt_s: 0.002, duration_s: 1.0, " +
           pacing + "}\ncontrols: " + controls + "\n";
  }
  static constexpr const char* kHalfRealTime = "pacing: factor, real_time_factor: 0.5";
  std::unique_ptr<Process> stick(const std::vector<std::string>& args) {
    return start("stick", args);
  }
  // Column `col` (0 = step) of every data row of a CSV file.
  static std::vector<std::string> column(const std::filesystem::path& f, std::size_t col) {
    std::istringstream in(read_file(f));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> out;
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string cell;
      for (std::size_t i = 0; i <= col && std::getline(row, cell, ','); ++i) {
      }
      out.push_back(cell);
    }
    return out;
  }
};

// A live run flown by the scripted pilot (a stick ramp over the run, the SCAS switched on by its
// button), then replayed from its controls.csv: in process and distributed, every recording is
// byte-identical to the live one.
TEST_F(Pilot, LiveRunFlownByScriptReplaysByteIdentical) {
  init(188);
  const auto sc = write_scenario(
      "live.yaml", scenario("{source: live, stale_input_s: 5, scas: true, trim: {theta0_deg: 7.5, "
                            "theta0tr_deg: 8}}",
                            kHalfRealTime));
  // A ramp of every control, the SCAS engaged by the pilot's button for part of it.
  const auto script =
      write_scenario("pilot.csv",
                     "t_s,collective,longitudinal,lateral,pedals,trim_release,scas_on\n"
                     "0,0.5,0,0,0,0,0\n"
                     "1.5,0.53,0.08,-0.1,0.05,0,1\n"
                     "6,0.6,0.3,-0.4,0.2,0,1\n");
  auto pilot = stick({"--script", script.string(), "--source", "test-pilot", "--duration-s", "20",
                      "--wait-reader-s", "20"});
  FullRun r = start_all(sc, dir_ / "live");
  expect_all_exit(r, 0);
  EXPECT_EQ(report(dir_ / "live")["status"], "ok");
  pilot.reset();  // stops the stick
  EXPECT_NE(log("controls").find("flying the pilot input of 'test-pilot'"), std::string::npos);
  // The pilot's ramp reached the rotor: the lateral cyclic moves from step to step.
  const auto theta1c = column(dir_ / "live" / "controls.csv", 4);
  ASSERT_EQ(theta1c.size(), 500u);
  EXPECT_GT(std::set<std::string>(theta1c.begin(), theta1c.end()).size(), 50u);

  const std::string replay =
      "{source: replay, replay_file: " + (dir_ / "live" / "controls.csv").string() +
      ", trim: {theta0_deg: 7.5, theta0tr_deg: 8}}";
  const auto rsc = write_scenario("replay.yaml", scenario(replay, "pacing: as_fast_as_possible"));
  // heliflex-sim --replay builds the same replay from the run folder itself.
  Process sim(bin("heliflex-sim"),
              {"--replay", (dir_ / "live").string(), "--out", (dir_ / "sim").string()},
              (dir_ / "sim.log").string());
  ASSERT_TRUE(sim.wait_for(kProcessDeadline));
  ASSERT_EQ(*sim.exit_code(), 0);
  FullRun d = start_all(rsc, dir_ / "distributed");
  expect_all_exit(d, 0);
  for (const char* f : kRecordedTopics) {
    const std::string live = read_file(dir_ / "live" / f);
    EXPECT_GT(count_lines(dir_ / "live" / f), 500u) << f;
    EXPECT_EQ(live, read_file(dir_ / "sim" / f)) << f << ": replay in heliflex-sim differs";
    EXPECT_EQ(live, read_file(dir_ / "distributed" / f)) << f << ": distributed replay differs";
  }
}

// No pilot: the controls hold the trim and say so. Bad pilot samples (non-finite, outside the
// travel) are refused and counted, never flown. A pilot that stops: the last input is held and
// the status says it is stale.
TEST_F(Pilot, MissingBadAndStaleInputIsHeldAndCounted) {
  init(189);
  const auto sc = write_scenario(
      "live.yaml",
      scenario("{source: live, stale_input_s: 0.2, trim: {theta0_deg: 7.5, theta0tr_deg: 8}}",
               kHalfRealTime));
  Process probe(bin("heliflex-probe"),
                {"--domain", "189", "--inject-pilot", "bad", "--listen-s", "6"},
                (dir_ / "probe.log").string());
  FullRun r = start_all(sc, dir_ / "bad");
  expect_all_exit(r, 0);
  ASSERT_TRUE(probe.wait_for(kProcessDeadline));
  const auto rep = report(dir_ / "bad");
  unsigned long long rejected = 0;
  for (const auto& s : rep["services"])
    if (s["name"] == "controls") rejected = s["rejected_samples"];
  EXPECT_GT(rejected, 10u) << "bad pilot samples were not counted";
  EXPECT_NE(log("controls").find("rejected pilot input"), std::string::npos);
  const auto theta0 = column(dir_ / "bad" / "controls.csv", 2);
  ASSERT_EQ(theta0.size(), 500u);
  EXPECT_EQ(std::set<std::string>(theta0.begin(), theta0.end()).size(), 1u)
      << "a refused pilot sample was flown";
  EXPECT_NE(read_file(dir_ / "bad" / "service_status.csv").find("no pilot input yet"),
            std::string::npos);
  EXPECT_NE(log("monitor").find("controls=RUNNING (no pilot input yet: holding the trim)"),
            std::string::npos)
      << "the monitor's status line does not show the controls' note";

  // A pilot that stops after half a second (before or during the stepping).
  const auto script = write_scenario("pilot.csv",
                                     "t_s,collective,longitudinal,lateral,pedals\n"
                                     "0,0.55,0,0.1,0\n");
  auto pilot = stick({"--script", script.string(), "--duration-s", "0.5"});
  FullRun s = start_all(sc, dir_ / "stale");
  expect_all_exit(s, 0);
  ASSERT_TRUE(pilot->wait_for(kProcessDeadline));
  EXPECT_EQ(*pilot->exit_code(), 0);
  EXPECT_NE(read_file(dir_ / "stale" / "service_status.csv").find("pilot input stale"),
            std::string::npos);
  const auto held = column(dir_ / "stale" / "controls.csv", 2);
  ASSERT_EQ(held.size(), 500u);
  EXPECT_EQ(std::set<std::string>(held.begin(), held.end()).size(), 1u);
  EXPECT_NE(held.front(), theta0.front()) << "the pilot's last collective was not held";
}

// The SCAS closes a loop through the airframe state of the same step: distributed (the
// controls wait for it, and recover one lost on the way) and in process alike, byte for byte.
TEST_F(Pilot, ScasRunDistributedEqualsInProcess) {
  init(191);
  const auto sc = write_scenario(
      "scas.yaml",
      "system: bo105\naircraft: bo105.yaml\n"
      "flight: {speed_kt: 0, altitude_m: 100}\n"
      "fidelity: {modes_per_dof: 3, elements: 12, modal_damping: 0.02}\n"
      "run: {dt_s: 0.002, duration_s: 0.4}\n"
      "controls:\n  scas: true\n  trim: {theta0_deg: 7.5, theta0tr_deg: 8}\n"
      "  inputs: [{control: theta1s, shape: pulse, start_s: 0.1, width_s: 0.1, amplitude_deg: "
      "-1}]\n");
  FullRun r =
      start_all(sc, dir_ / "run", true, {{"controls", {"--fault-drop-input", "AirframeState@60"}}});
  expect_all_exit(r, 0);
  EXPECT_NE(log("controls").find("step input recovered by re-request: step 60"), std::string::npos);
  run_sim(sc, "sim");
  for (const char* f : kRecordedTopics) {
    EXPECT_GE(count_lines(dir_ / "sim" / f), 201u) << f;
    EXPECT_EQ(read_file(dir_ / "run" / f), read_file(dir_ / "sim" / f)) << f;
  }
  // The feedback acted: the longitudinal cyclic differs from the open-loop schedule (trim 0,
  // the pulse -1 deg) once the aircraft moves.
  const auto theta1s = column(dir_ / "sim" / "controls.csv", 3);
  EXPECT_GT(std::set<std::string>(theta1s.begin(), theta1s.end()).size(), 100u);
}

// heliflex-stick refuses bad command lines and scripts by name, and gives up without a reader.
TEST_F(Pilot, StickRefusesBadInputAndWaitsWithADeadline) {
  init(190);
  const auto bad = write_scenario("bad.csv",
                                  "t_s,collective,longitudinal,lateral,pedals\n"
                                  "0,0.5,0,2,0\n");
  auto p = stick({"--script", bad.string()});
  ASSERT_TRUE(p->wait_for(kProcessDeadline));
  EXPECT_EQ(*p->exit_code(), 2);
  EXPECT_NE(log("stick").find("line 2: lateral 2 outside [-1, 1]"), std::string::npos);
  const auto good = write_scenario("good.csv",
                                   "t_s,collective,longitudinal,lateral,pedals\n"
                                   "0,0.5,0,0,0\n");
  auto q = stick({"--script", good.string(), "--wait-reader-s", "0.5"});
  ASSERT_TRUE(q->wait_for(kProcessDeadline));
  EXPECT_EQ(*q->exit_code(), 3);
  EXPECT_NE(log("stick").find("no PilotInput reader within"), std::string::npos);
  auto r = stick({"--rate", "5000"});
  ASSERT_TRUE(r->wait_for(kProcessDeadline));
  EXPECT_EQ(*r->exit_code(), 2);
  auto l = stick({"--list"});
  ASSERT_TRUE(l->wait_for(kProcessDeadline));
  EXPECT_EQ(*l->exit_code(), 0);
  // No device on this machine: calibration prints nothing and ends; the device mode waits
  // for the device (publishing nothing) until its duration.
  auto c = stick({"--calibrate", "--duration-s", "0.3"});
  ASSERT_TRUE(c->wait_for(kProcessDeadline));
  EXPECT_EQ(*c->exit_code(), 0);
  auto d = stick({"--device", "no such stick", "--duration-s", "0.5"});
  ASSERT_TRUE(d->wait_for(kProcessDeadline));
  EXPECT_EQ(*d->exit_code(), 0);
  EXPECT_NE(log("stick").find("waiting for device 'no such stick'"), std::string::npos);
  auto m = stick({"--mapping", bad.string()});  // a CSV is not a mapping
  ASSERT_TRUE(m->wait_for(kProcessDeadline));
  EXPECT_EQ(*m->exit_code(), 2);
}

}  // namespace
}  // namespace heliflex::test
