// Checkpoints at the main job's fidelity (deploy/scenarios/default.yaml: 6 modes per DOF, 20
// elements, 62 Peters-He states, Leishman-Beddoes, SCAS off) and the two-mass system: the size
// of a checkpoint, the time to save the models' states (into memory), to write a checkpoint file
// (atomically, with fsync), and to read one and load it into freshly built models; beside the
// cost of one step. Prints a table (medians of repeated runs, with the minimum and maximum).
//
//   build/bin/checkpoint_bench [repeats]      (default 50)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "heliflex/build_id.hpp"
#include "heliflex/checkpoint.hpp"
#include "heliflex/harness.hpp"
#include "heliflex/models.hpp"
#include "heliflex/run_checkpoint.hpp"

using namespace heliflex;
using clk = std::chrono::steady_clock;

namespace {
struct Stats {
  double median, min, max;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}
double us_since(clk::time_point t0) {
  return std::chrono::duration<double, std::micro>(clk::now() - t0).count();
}

void bench(const char* label, const std::string& scenario_file, int repeats) {
  const Scenario s = load_scenario_file(scenario_file);
  FlightModels m = flight_models(s, nullptr);
  RotorOutput out = m.rotor->make_output();
  AirframeSample af = m.airframe->initial_state(0);
  std::vector<double> step_us;
  auto step = [&](std::int64_t k) {
    const auto t0 = clk::now();
    const double t = static_cast<double>(k) * s.dt_s;
    if (m.controls->needs_airframe()) m.controls->set_airframe(af);
    const ControlSample c = m.controls->inputs(k, t);
    m.rotor->step(c, af, k, t, s.dt_s, out);
    af = m.airframe->step(c, out.loads, k, t, s.dt_s);
    step_us.push_back(us_since(t0));
  };
  const std::int64_t k = std::min<std::int64_t>(250, s.n_steps - 1);
  for (std::int64_t i = 0; i < k; ++i) step(i);

  const std::string dir =
      (std::filesystem::temp_directory_path() / "heliflex_checkpoint_bench").string();
  std::filesystem::remove_all(dir);
  const std::string path = checkpoint_path(dir, k);
  std::vector<double> save_us, write_us, load_us;
  std::size_t bytes = 0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = clk::now();
    StateWriter w;
    m.controls->save_state(w);
    m.rotor->save_state(w);
    m.airframe->save_state(w);
    save_us.push_back(us_since(t0));
    t0 = clk::now();
    bytes = write_run_checkpoint(path, {&s, nullptr, &m}, k, af);
    write_us.push_back(us_since(t0));
    t0 = clk::now();
    const ResumedRun run = resume_run(path);  // builds the models (modes, tables) and loads
    load_us.push_back(us_since(t0));
  }
  // Loading alone, into models already built.
  std::vector<double> load_only_us;
  FlightModels fresh = flight_models(s, nullptr);
  for (int r = 0; r < repeats; ++r) {
    StateWriter w;
    m.controls->save_state(w);
    m.rotor->save_state(w);
    m.airframe->save_state(w);
    const auto t0 = clk::now();
    StateReader rd(w.bytes(), "memory");
    fresh.controls->load_state(rd);
    fresh.rotor->load_state(rd);
    fresh.airframe->load_state(rd);
    load_only_us.push_back(us_since(t0));
  }
  std::filesystem::remove_all(dir);
  const Stats st = stats(step_us), sv = stats(save_us), wr = stats(write_us), ld = stats(load_us),
              lo = stats(load_only_us);
  std::printf("%-34s %9zu | %8.1f | %8.1f (%6.1f-%7.1f) | %8.1f (%6.1f-%7.1f) | %8.1f | %9.0f\n",
              label, bytes, st.median, sv.median, sv.min, sv.max, wr.median, wr.min, wr.max,
              lo.median, ld.median);
}
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(3, std::atoi(argv[1])) : 50;
  const std::string dir = std::string(HELIFLEX_SOURCE_DIR) + "/deploy/scenarios/";
  std::printf("heliflex %s, %d repeats, checkpoint at step 250 (medians; min-max in brackets)\n",
              build_id(), repeats);
  std::printf("%-34s %9s | %8s | %25s | %25s | %8s | %9s\n", "scenario", "bytes", "step us",
              "save state us", "write file us (fsync)", "load us", "resume us");
  bench("main job (default.yaml, untrimmed)", dir + "default.yaml", repeats);
  bench("two-mass (two-mass.yaml)", dir + "two-mass.yaml", repeats);
  std::printf(
      "resume us: read the file, build the models from the scenario (modal analysis, "
      "tables), load\n");
  return 0;
}
