// heliflex-sim --checkpoint-every-s and --resume (issue 16 item 2, in process): a resumed run's
// recordings are byte-identical to the uninterrupted run's from the checkpoint's step on, and
// its own checkpoints to the uninterrupted run's; bad checkpoints and options are refused by
// name with exit 2.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "heliflex/errors.hpp"
#include "process.hpp"
#include "run_fixture.hpp"

namespace heliflex::test {
namespace {

class SimCheckpoint : public RunFixture {
 protected:
  // heliflex-sim with `args` (and --out dir_/out); its exit code, its log in dir_/out.log.
  int sim(std::vector<std::string> args, const std::string& out) {
    args.insert(args.end(), {"--out", (dir_ / out).string()});
    Process p(bin("heliflex-sim"), args, (dir_ / (out + ".log")).string());
    EXPECT_TRUE(p.wait_for(120)) << out;
    return p.exit_code().value_or(-1);
  }
  // The data rows of a recording (after its header) from step k on.
  static std::string rows_from(const std::filesystem::path& csv, long long k) {
    std::ifstream in(csv);
    std::string line, out;
    std::getline(in, line);  // header
    while (std::getline(in, line))
      if (std::stoll(line.substr(0, line.find(','))) >= k) out += line + "\n";
    return out;
  }
  static std::string header(const std::filesystem::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    return line;
  }
  // Runs `scenario` with checkpoints every `every_s`, resumes from step k (itself writing
  // checkpoints), and compares recordings and the later checkpoints.
  void expect_resume_identical(const std::string& scenario, const std::string& every_s, long long k,
                               long long later) {
    ASSERT_EQ(sim({"--scenario", scenario, "--checkpoint-every-s", every_s}, "full"), 0)
        << log("full");
    const auto ckpt = dir_ / "full" / "checkpoints" / ("step-" + std::to_string(k) + ".ckpt");
    ASSERT_TRUE(std::filesystem::exists(ckpt));
    ASSERT_EQ(sim({"--resume", ckpt.string(), "--checkpoint-every-s", every_s}, "resumed"), 0)
        << log("resumed");
    for (const char* topic : {"controls.csv", "airframe_state.csv", "rotor_loads.csv",
                              "rotor_state.csv", "blade_loads.csv"}) {
      const auto a = dir_ / "full" / topic, b = dir_ / "resumed" / topic;
      EXPECT_EQ(header(a), header(b)) << topic;
      const std::string ra = rows_from(a, k), rb = rows_from(b, k);
      EXPECT_EQ(ra, rb) << topic;
      EXPECT_EQ(rb, rows_from(b, 0)) << topic << ": the resumed run recorded steps before " << k;
      if (std::string(topic) != "blade_loads.csv" || !ra.empty()) {
        EXPECT_FALSE(rb.empty()) << topic;
      }
    }
    EXPECT_EQ(read_file(dir_ / "full" / "scenario.yaml"),
              read_file(dir_ / "resumed" / "scenario.yaml"));
    const std::string later_ckpt = "checkpoints/step-" + std::to_string(later) + ".ckpt";
    EXPECT_EQ(read_file(dir_ / "full" / later_ckpt), read_file(dir_ / "resumed" / later_ckpt));
    const auto r = report(dir_ / "resumed");
    EXPECT_EQ(r["resumed_from"]["step"], k);
    EXPECT_EQ(r["status"], "ok");
  }
  std::filesystem::path scenarios() const {
    return std::filesystem::path(HELIFLEX_SOURCE_DIR) / "deploy" / "scenarios";
  }
  void expect_distributed(const std::string& scenario, const std::string& every_s,
                          const std::vector<long long>& steps, long long resume_at) {
    const auto out = dir_ / "dist";
    FullRun run =
        start_all(scenario, out, true, {{"supervisor", {"--checkpoint-every-s", every_s}}});
    expect_all_exit(run, 0, 90);
    ASSERT_EQ(sim({"--scenario", scenario, "--checkpoint-every-s", every_s}, "sim"), 0)
        << log("sim");
    const auto index = nlohmann::json::parse(read_file(out / "checkpoints" / "index.json"));
    ASSERT_EQ(index["checkpoints"].size(), steps.size()) << index.dump();
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string name = "step-" + std::to_string(steps[i]) + ".ckpt";
      EXPECT_EQ(index["checkpoints"][i]["step"], steps[i]);
      EXPECT_EQ(index["checkpoints"][i]["file"], name);
      const std::string d = read_file(out / "checkpoints" / name);
      EXPECT_FALSE(d.empty()) << name;
      EXPECT_TRUE(d == read_file(dir_ / "sim" / "checkpoints" / name))
          << name << " differs from heliflex-sim's";
    }
    EXPECT_EQ(report(out)["checkpoints"], index);
    const auto ckpt = out / "checkpoints" / ("step-" + std::to_string(resume_at) + ".ckpt");
    ASSERT_EQ(sim({"--resume", ckpt.string()}, "resumed"), 0) << log("resumed");
    for (const char* topic : kRecordedTopics)
      EXPECT_EQ(rows_from(out / topic, resume_at), rows_from(dir_ / "resumed" / topic, 0)) << topic;

    // Resumed over DDS (the supervisor sends each service its part), checkpointing on: the
    // monitor's recording from that step on is the uninterrupted run's, and so are the later
    // checkpoints.
    const auto again = dir_ / "dist-resumed";
    FullRun r2 =
        start_all("", again, true,
                  {{"supervisor", {"--resume", ckpt.string(), "--checkpoint-every-s", every_s}}});
    expect_all_exit(r2, 0, 90);
    const auto rep = report(again);
    EXPECT_EQ(rep["resumed_from"]["step"], resume_at);
    EXPECT_EQ(rep["timing"]["steps"], report(out)["timing"]["steps"].get<long long>() - resume_at);
    for (const char* topic : {"controls.csv", "airframe_state.csv", "rotor_loads.csv",
                              "rotor_state.csv", "blade_loads.csv"}) {
      EXPECT_EQ(rows_from(again / topic, 0), rows_from(out / topic, resume_at)) << topic;
      EXPECT_EQ(header(again / topic), header(out / topic)) << topic;
    }
    for (long long k : steps) {
      if (k <= resume_at) continue;
      const std::string name = "step-" + std::to_string(k) + ".ckpt";
      EXPECT_TRUE(read_file(again / "checkpoints" / name) == read_file(out / "checkpoints" / name))
          << name << " of the resumed run differs";
    }
  }
};

TEST_F(SimCheckpoint, TwoMassResumesByteIdentical) {
  init(0);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(1.0));
  expect_resume_identical(sc.string(), "0.25", 500, 750);
}

// The main job: free-flight trim at 80 kt, derivatives, 62 Peters-He states, Leishman-Beddoes,
// 6 modes per DOF, then a lateral-cyclic doublet; resumed mid-doublet (step 500 = 1.0 s). The
// resumed run does not trim again (its models come from the checkpoint).
TEST_F(SimCheckpoint, MainJobResumesByteIdenticalWithoutTrimming) {
  init(0);
  expect_resume_identical((scenarios() / "default.yaml").string(), "0.5", 500, 1500);
  EXPECT_FALSE(report(dir_ / "resumed").contains("trim"));
  EXPECT_TRUE(report(dir_ / "full").contains("trim"));
}

// The wind-tunnel trim's flight (the rotor on the held hub) resumes as well.
TEST_F(SimCheckpoint, WindTunnelResumesByteIdentical) {
  init(0);
  expect_resume_identical((scenarios() / "bo105-mu0197-wind-tunnel.yaml").string(), "0.1", 50, 100);
}

// A distributed run's checkpoints (every service publishes its part, the supervisor writes the
// file) are byte-identical to heliflex-sim's for the same run, and heliflex-sim resumes one into
// the distributed run's recordings from its step on.
TEST_F(SimCheckpoint, DistributedTwoMassCheckpointsEqualInProcessAndResume) {
  init(206);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(1.0));
  expect_distributed(sc.string(), "0.25", {250, 500, 750}, 500);
}

// The main job over DDS: trim and derivatives coordinated by the supervisor, then the flight.
TEST_F(SimCheckpoint, DistributedMainJobCheckpointsEqualInProcessAndResume) {
  init(207);
  expect_distributed((scenarios() / "default.yaml").string(), "1.0", {500, 1000, 1500}, 1000);
}

// A resumed run's monitor waits for the run's last step (first_step + steps - 1), not for the
// number of steps run: a monitor that falls behind (here stopped for 0.25 s while the resumed
// run goes on; still taken for alive, which a monitor silent for 0.5 s is not) and gets the
// RunSummary before the last samples still records every step. Seen
// in CI (2026-12-17): the monitor took steps - 1 = 499 for the last step of a run resumed at
// 500, finished at once and lost the tail of the recording.
TEST_F(SimCheckpoint, DistributedResumedRunIsRecordedToItsLastStepBySlowMonitor) {
  init(208);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(1.0));
  ASSERT_EQ(sim({"--scenario", sc.string(), "--checkpoint-every-s", "0.5"}, "sim"), 0)
      << log("sim");
  const auto ckpt = dir_ / "sim" / "checkpoints" / "step-500.ckpt";
  const auto again = dir_ / "dist-resumed";
  FullRun r = start_all("", again, true, {{"supervisor", {"--resume", ckpt.string()}}});
  const auto t0 = std::chrono::steady_clock::now();
  while (log("supervisor").find("resuming at step 500") == std::string::npos &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  r.monitor->signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  r.monitor->signal(SIGCONT);
  expect_all_exit(r, 0, 90);
  for (const char* topic : kRecordedTopics) {
    EXPECT_EQ(rows_from(again / topic, 0), rows_from(dir_ / "sim" / topic, 500)) << topic;
  }
  EXPECT_EQ(log("monitor").find("recording incomplete"), std::string::npos) << log("monitor");
}

TEST_F(SimCheckpoint, BadOptionsAndCheckpointsAreRefusedByName) {
  init(0);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(0.2));
  // Not a multiple of dt (1 ms), or not positive.
  EXPECT_EQ(sim({"--scenario", sc.string(), "--checkpoint-every-s", "0.0015"}, "odd"),
            exit_code::kConfig);
  EXPECT_NE(log("odd").find("--checkpoint-every-s: 0.0015 s must be a positive multiple of the "
                            "run's step run.dt_s = 0.001 s"),
            std::string::npos)
      << log("odd");
  EXPECT_EQ(sim({"--scenario", sc.string(), "--checkpoint-every-s", "-1"}, "neg"),
            exit_code::kConfig);
  ASSERT_EQ(sim({"--scenario", sc.string(), "--checkpoint-every-s", "0.1"}, "full"), 0);
  const auto ckpt = dir_ / "full" / "checkpoints" / "step-100.ckpt";
  EXPECT_EQ(sim({"--resume", ckpt.string(), "--scenario", sc.string()}, "both"),
            exit_code::kConfig);

  const std::string bytes = read_file(ckpt);
  auto write = [&](const std::string& name, const std::string& b) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << b;
    return p.string();
  };
  // Truncated: named, with the field where it ends.
  EXPECT_EQ(sim({"--resume", write("cut.ckpt", bytes.substr(0, bytes.size() - 20))}, "cut"),
            exit_code::kConfig);
  EXPECT_NE(log("cut").find("cut.ckpt: "), std::string::npos) << log("cut");
  EXPECT_NE(log("cut").find("truncated"), std::string::npos) << log("cut");
  EXPECT_EQ(report(dir_ / "cut")["status"], "error");
  // The scenario inside edited (same length: only the hash can tell): refused naming both.
  std::string edited = bytes;
  const auto at = edited.find("stiffness_n_m: 400");
  ASSERT_NE(at, std::string::npos);
  edited[at + 15] = '5';
  EXPECT_EQ(sim({"--resume", write("edited.ckpt", edited)}, "edited"), exit_code::kConfig);
  EXPECT_NE(log("edited").find("scenario_hash: the checkpoint's scenario has hash"),
            std::string::npos)
      << log("edited");
  // Not a checkpoint; no such file.
  EXPECT_EQ(sim({"--resume", sc.string()}, "yaml"), exit_code::kConfig);
  EXPECT_NE(log("yaml").find("not a heliflex checkpoint"), std::string::npos) << log("yaml");
  EXPECT_EQ(sim({"--resume", (dir_ / "none.ckpt").string()}, "none"), exit_code::kConfig);
}

}  // namespace
}  // namespace heliflex::test
