// heliflex's run fixture for your own multi-process tests: start every service of a scenario on
// a DDS domain of its own, with a deadline on every wait; wait for the run; read its run folder
// and report; clean up the processes and their shared-memory files. Against an installed
// heliflex (find_package(heliflex) gives heliflex::testing); GoogleTest-friendly, but it needs
// no test framework:
//
//   heliflex::testing::Run run({.scenario = "my.yaml"});
//   ASSERT_TRUE(run.wait());
//   EXPECT_EQ(run.report().status, "ok");
//   EXPECT_EQ(run.csv("airframe_state.csv"),
//   heliflex::testing::sim(...).csv("airframe_state.csv"));
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "heliflex/testing/process.hpp"

namespace heliflex::testing {

struct RunOptions {
  std::filesystem::path scenario;  // the scenario file (required)
  std::filesystem::path out;       // the run folder; default: a new folder under the temp dir
  int domain = -1;                 // DDS domain 0..232; default: one from this process's id
  double deadline_s = 120;         // every process is gone by then (then killed)
  bool monitor = true;             // a heliflex-monitor records every topic into `out`
  std::string transport = "udp";   // udp or shm, as --transport (udp: the programs' default)
  std::filesystem::path bin_dir;   // default: the installed programs, lib/../bin of this library
  // More arguments per program ("rotor", "airframe", "controls", "monitor", "supervisor").
  std::map<std::string, std::vector<std::string>> extra_args;
};

struct Report {
  std::string status;   // "ok" or "error"
  std::string error;    // the error's reason ("" when ok)
  double ctr = 0;       // timing.ctr
  nlohmann::json json;  // the whole report.json
};

// A distributed run: the constructor starts the rotor, airframe, controls, the monitor and the
// supervisor (logs in out/logs/); the destructor stops what still runs and removes the
// shared-memory files the run's processes left.
class Run {
 public:
  explicit Run(RunOptions options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  // Waits until every process has exited (at most deadline_s from the start); true if all did
  // with exit code 0.
  bool wait();
  // A process's exit code ("supervisor", "rotor", ...); -1 while it runs.
  int exit_code(const std::string& program) const;
  Report report() const;                              // out/report.json
  std::string csv(const std::string& file) const;     // a recorded file's text
  std::string log(const std::string& program) const;  // out/logs/PROGRAM.log
  const std::filesystem::path& folder() const { return options_.out; }
  int domain() const { return options_.domain; }

 private:
  RunOptions options_;
  std::vector<std::pair<std::string, std::unique_ptr<Process>>> processes_;
};

// The same scenario in one process (heliflex-sim): the reference a distributed run must equal.
struct SimRun {
  int exit_code = -1;
  std::filesystem::path out;
  Report report() const;
  std::string csv(const std::string& file) const;
};
SimRun sim(const std::filesystem::path& scenario, const std::filesystem::path& out = {},
           double deadline_s = 120, const std::filesystem::path& bin_dir = {});

// The installed programs' folder (bin/ of install_prefix(), heliflex/data_dir.hpp), or
// HELIFLEX_BIN_DIR.
std::filesystem::path installed_bin_dir();
Report read_report(const std::filesystem::path& run_folder);
std::string read_text(const std::filesystem::path& file);

}  // namespace heliflex::testing
