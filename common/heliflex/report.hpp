// report.json of a run (deploy/README.md "Run folder"): status, error, services, timing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "heliflex/build_id.hpp"

namespace heliflex {

struct LatencyStats {
  double median_us = 0, p99_us = 0, max_us = 0;
};
// Order statistics of a sample (copied, so the caller's order is kept).
LatencyStats latency_stats(std::vector<double> samples_us);

struct ServiceEntry {
  std::string name, instance, state, message, build_id;
  unsigned long long rejected_samples = 0;  // input samples refused (foreign run, bad step, NaN)
  unsigned long long repaired_inputs = 0;   // step inputs lost and recovered by re-request
};

// An observer (heliflex-monitor) seen during the run, by its instance name.
struct ObserverEntry {
  std::string name, state, message, build_id;
  unsigned long long rejected_samples = 0;
  long long joined_step = -1;    // the run's next step when it was first seen (0: from the start)
  long long recorded_step = -1;  // last step it reported recorded (its last heartbeat)
};

struct RunReport {
  std::string build_id = heliflex::build_id();  // the program that wrote it (git describe)
  std::string run_id;
  std::string scenario;
  std::string mode;           // "distributed" or "in_process"
  std::string status = "ok";  // "ok" or "error"
  std::string error_service;  // on error
  long long error_step = -1;
  std::string error_reason;
  std::vector<ServiceEntry> services;
  std::vector<ObserverEntry> observers;
  long long steps = 0;
  double sim_time_s = 0, wall_s = 0;
  std::vector<double> step_latency_us;  // one per completed step
  // Paced modes, one per completed step: completion minus the end of its slot (ms, < 0 early).
  std::vector<double> lateness_ms;
  // Paced modes, each late step (done after its wall-clock slot) in the order completed (a step
  // computed again after a restart is listed again): written beside report.json as
  // late_steps.csv; timing.late_steps and timing.max_lateness_ms are its count and maximum.
  struct LateStep {
    long long step = 0;
    double t_s = 0;  // simulated time at the step's start
    double lateness_ms = 0;
  };
  std::vector<LateStep> late;
  nlohmann::json extra = nlohmann::json::object();  // trim, derivatives ... (later issues)
};

nlohmann::json to_json(const RunReport& r);
// Writes atomically (temp file + rename) so a reader never sees half a report. A paced run
// (lateness_ms not empty) also gets late_steps.csv: step, t[s], lateness[ms] of each late step
// (the header alone when none was late).
void write_report(const RunReport& r, const std::string& dir);

}  // namespace heliflex
