#include "heliflex/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace heliflex {

LatencyStats latency_stats(std::vector<double> s) {
  LatencyStats out;
  if (s.empty()) return out;
  std::sort(s.begin(), s.end());
  auto q = [&](double p) {
    const std::size_t i =
        std::min(s.size() - 1, static_cast<std::size_t>(std::ceil(p * s.size())) - (p > 0 ? 1 : 0));
    return s[i];
  };
  out.median_us = q(0.5);
  out.p99_us = q(0.99);
  out.max_us = s.back();
  return out;
}

nlohmann::json to_json(const RunReport& r) {
  nlohmann::json j;
  j["build_id"] = r.build_id;
  j["run_id"] = r.run_id;
  j["scenario"] = r.scenario;
  j["mode"] = r.mode;
  j["status"] = r.status;
  if (r.status != "ok") {
    j["error"] = {{"service", r.error_service}, {"step", r.error_step}, {"reason", r.error_reason}};
  } else {
    j["error"] = nullptr;
  }
  j["services"] = nlohmann::json::array();
  for (const auto& s : r.services) {
    j["services"].push_back({{"name", s.name},
                             {"instance", s.instance},
                             {"state", s.state},
                             {"message", s.message},
                             {"build_id", s.build_id},
                             {"rejected_samples", s.rejected_samples},
                             {"repaired_inputs", s.repaired_inputs}});
  }
  j["observers"] = nlohmann::json::array();
  for (const auto& o : r.observers) {
    j["observers"].push_back({{"name", o.name},
                              {"state", o.state},
                              {"message", o.message},
                              {"build_id", o.build_id},
                              {"rejected_samples", o.rejected_samples},
                              {"joined_step", o.joined_step},
                              {"recorded_step", o.recorded_step}});
  }
  const LatencyStats lat = latency_stats(r.step_latency_us);
  double max_late_ms = 0;
  for (const RunReport::LateStep& l : r.late) max_late_ms = std::max(max_late_ms, l.lateness_ms);
  j["timing"] = {
      {"sim_time_s", r.sim_time_s},
      {"wall_s", r.wall_s},
      {"ctr", r.sim_time_s > 0 ? r.wall_s / r.sim_time_s : 0.0},
      {"steps", r.steps},
      {"step_latency_us", {{"median", lat.median_us}, {"p99", lat.p99_us}, {"max", lat.max_us}}},
      {"late_steps", static_cast<long long>(r.late.size())},
      {"max_lateness_ms", max_late_ms}};
  if (!r.lateness_ms.empty()) {
    // The same order statistics as the latency (the function is unit-agnostic).
    const LatencyStats late = latency_stats(r.lateness_ms);
    j["timing"]["lateness_ms"] = {
        {"p50", late.median_us}, {"p99", late.p99_us}, {"max", late.max_us}};
  }
  for (const auto& [k, v] : r.extra.items()) j[k] = v;
  return j;
}

void write_report(const RunReport& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const auto tmp = std::filesystem::path(dir) / "report.json.tmp";
  {
    std::ofstream out(tmp);
    out << to_json(r).dump(2) << "\n";
  }
  std::filesystem::rename(tmp, std::filesystem::path(dir) / "report.json");
  if (r.lateness_ms.empty()) return;
  const auto late_tmp = std::filesystem::path(dir) / "late_steps.csv.tmp";
  {
    std::ofstream out(late_tmp);
    out << "step,t[s],lateness[ms]\n";
    char line[96];
    for (const RunReport::LateStep& l : r.late) {
      std::snprintf(line, sizeof line, "%lld,%.17g,%.3f\n", l.step, l.t_s, l.lateness_ms);
      out << line;
    }
  }
  std::filesystem::rename(late_tmp, std::filesystem::path(dir) / "late_steps.csv");
}

}  // namespace heliflex
