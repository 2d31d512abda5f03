// Fixture for integration tests with real processes: a private DDS domain id per test, a
// private run folder, scenario files written by the test, and helpers to read the results.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "process.hpp"

namespace heliflex::test {

constexpr double kProcessDeadline = 30.0;  // s, no test process may live longer than this

// Topics whose recordings must be identical between equivalent runs.
inline const char* kRecordedTopics[] = {"controls.csv", "airframe_state.csv", "rotor_loads.csv",
                                        "rotor_state.csv"};

struct FullRun {
  std::unique_ptr<Process> rotor, airframe, controls, monitor, supervisor;
};

inline std::string bin(const std::string& name) {
  return std::string(HELIFLEX_BIN_DIR) + "/" + name;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::size_t count_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

// A recorded CSV's rows of numbers, the header line skipped.
inline std::vector<std::vector<double>> csv_numbers(const std::filesystem::path& p) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    rows.push_back(std::move(v));
  }
  return rows;
}

// Two-mass verification scenario with test deadlines.
inline std::string two_mass_scenario(double duration_s,
                                     const std::string& pacing = "as_fast_as_possible",
                                     const std::string& extra_verification = "") {
  std::ostringstream s;
  s << "name: test\nsystem: verification_two_mass\n"
    << "run: {dt_s: 0.001, duration_s: " << duration_s << ", pacing: " << pacing
    << ", window_steps: 8}\n"
    << "deadlines: {discovery_s: 10, configure_s: 10, step_s: 1.5, liveliness_s: 1.0}\n"
    << "verification: {mass1_kg: 1.0, mass2_kg: 2.0, stiffness_n_m: 400.0, x2_m: 0.05"
    << extra_verification << "}\n"
    << "controls:\n  inputs:\n    - {control: aux0, shape: step, start_s: 0.0, amplitude: 10.0}\n";
  return s.str();
}

class RunFixture : public ::testing::Test {
 protected:
  // Removes the shared-memory files this test's killed processes left (support/process.hpp).
  void TearDown() override { remove_stale_shm(domain_); }

  // domain: unique per test so that ctest can run tests in parallel without crosstalk.
  void init(int domain, const std::string& transport = "udp") {
    domain_ = domain;
    transport_ = transport;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(HELIFLEX_TEST_TMP) /
           (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::filesystem::path write_scenario(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::vector<std::string> dds_args(const std::string& service) const {
    // Monitors always use their default (UDP), as deploy/run.sh does.
    std::vector<std::string> a{"--domain", std::to_string(domain_), "--log-level", "info"};
    if (service != "monitor" && service != "probe") a.insert(a.end(), {"--transport", transport_});
    if (!security_dir_.empty() && service != "probe")
      a.insert(a.end(), {"--security", security_dir_.string()});
    return a;
  }
  // Waits (at most 20 s) until a recorded topic file has `rows` lines: the run is under way.
  static void wait_for_rows(const std::filesystem::path& file, std::size_t rows) {
    using namespace std::chrono_literals;
    const auto t0 = std::chrono::steady_clock::now();
    while (count_lines(file) < rows && std::chrono::steady_clock::now() - t0 < 20s)
      std::this_thread::sleep_for(50ms);
  }
  // extra: more arguments for some processes, e.g. {{"rotor", {"--fault-drop-input", ...}}} (the
  // supervisor's under "supervisor").
  FullRun start_all(const std::filesystem::path& scenario, const std::filesystem::path& out,
                    bool with_monitor = true,
                    const std::map<std::string, std::vector<std::string>>& extra = {}) {
    FullRun r;
    // With security the processes start 0.75 s apart: Fast DDS 2.9.1 sometimes never finishes
    // the handshake of two participants that come up at the same moment (deploy/README.md
    // "Security").
    const auto space = [this] {
      if (!security_dir_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(750));
    };
    const auto args = [&extra](const char* service) {
      std::vector<std::string> a{"--wait-config-s", "20"};
      if (const auto it = extra.find(service); it != extra.end())
        a.insert(a.end(), it->second.begin(), it->second.end());
      return a;
    };
    r.rotor = start("rotor", args("rotor"));
    space();
    r.airframe = start("airframe", args("airframe"));
    space();
    r.controls = start("controls", args("controls"));
    space();
    if (with_monitor) {
      std::vector<std::string> m{"--out", out.string(), "--wait-s", "20"};
      if (const auto it = extra.find("monitor"); it != extra.end())
        m.insert(m.end(), it->second.begin(), it->second.end());
      r.monitor = start("monitor", m);
    }
    space();
    const auto sup = extra.find("supervisor");
    r.supervisor = start_supervisor(scenario, out, with_monitor,
                                    sup == extra.end() ? std::vector<std::string>{} : sup->second);
    return r;
  }
  void expect_all_exit(FullRun& r, int code, double deadline_s = kProcessDeadline) {
    const std::pair<const char*, Process*> all[] = {{"supervisor", r.supervisor.get()},
                                                    {"rotor", r.rotor.get()},
                                                    {"airframe", r.airframe.get()},
                                                    {"controls", r.controls.get()},
                                                    {"monitor", r.monitor.get()}};
    for (const auto& [name, p] : all) {
      if (!p) continue;
      ASSERT_TRUE(p->wait_for(deadline_s)) << name << " did not exit";
      if (*p->exit_code() != code) {
        const std::string text = log(name);
        ADD_FAILURE() << name << " exited with " << *p->exit_code() << " (expected " << code
                      << "); its log ends: "
                      << text.substr(text.size() > 1500 ? text.size() - 1500 : 0);
      }
    }
  }
  // Runs heliflex-sim on the scenario into dir_/name (the in-process reference).
  void run_sim(const std::filesystem::path& scenario, const std::string& name,
               int expected_exit_code = 0) {
    Process sim(bin("heliflex-sim"),
                {"--scenario", scenario.string(), "--out", (dir_ / name).string()},
                (dir_ / (name + ".log")).string());
    ASSERT_TRUE(sim.wait_for(kProcessDeadline));
    ASSERT_EQ(*sim.exit_code(), expected_exit_code);
  }
  std::unique_ptr<Process> start(const std::string& service, std::vector<std::string> extra = {},
                                 const std::string& log_name = "", const std::string& cwd = "") {
    auto args = dds_args(service);
    args.insert(args.end(), extra.begin(), extra.end());
    const std::string log = (dir_ / ((log_name.empty() ? service : log_name) + ".log")).string();
    return std::make_unique<Process>(bin("heliflex-" + service), args, log, cwd);
  }
  std::unique_ptr<Process> start_supervisor(const std::filesystem::path& scenario,
                                            const std::filesystem::path& out, bool require_monitor,
                                            const std::vector<std::string>& extra = {}) {
    // No scenario: the extra arguments say what to run (e.g. --resume CHECKPOINT).
    std::vector<std::string> a{"--out", out.string()};
    if (!scenario.empty()) a.insert(a.end(), {"--scenario", scenario.string()});
    if (require_monitor) a.push_back("--require-monitor");
    a.insert(a.end(), extra.begin(), extra.end());
    return start("supervisor", a);
  }
  nlohmann::json report(const std::filesystem::path& out) {
    return nlohmann::json::parse(read_file(out / "report.json"));
  }
  std::string log(const std::string& name) { return read_file(dir_ / (name + ".log")); }

  int domain_ = -1;  // set by init()
  std::string transport_ = "udp";
  std::filesystem::path security_dir_;  // non-empty: every service starts with --security
  std::filesystem::path dir_;
};

}  // namespace heliflex::test
