#include "heliflex/run_checkpoint.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "heliflex/build_id.hpp"
#include "heliflex/checkpoint.hpp"
#include "heliflex/errors.hpp"

namespace heliflex {
namespace {

// The trim a flight continues from, as far as the flight's models are built from it (the
// settled tail inflow is not needed: the airframe's state, loaded after, carries it).
struct CheckpointTrim {
  bool trimmed = false;
  std::array<double, 4> controls{};  // rad
  double pitch = 0, roll = 0;
  template <class V, class S>
  static void fields(V& v, S& s) {
    v("trimmed", s.trimmed);
    v("controls", s.controls);
    v("pitch", s.pitch);
    v("roll", s.roll);
  }
};

// The first difference between two YAML nodes ("" if none), as "PATH is A there, B here":
// maps key by key, sequences item by item, scalars as numbers when both are numbers.
std::string first_difference(const YAML::Node& there, const YAML::Node& here,
                             const std::string& path) {
  auto show = [](const YAML::Node& n) -> std::string {
    if (!n || n.IsNull()) return "absent";
    if (n.IsScalar()) return n.Scalar();
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  };
  const bool a = there && !there.IsNull(), b = here && !here.IsNull();
  if (!a && !b) return "";
  if (a != b || there.Type() != here.Type())
    return fmt::format("{} is {} there, {} here", path, show(there), show(here));
  if (there.IsScalar()) {
    double x = 0, y = 0;
    const bool numbers =
        YAML::convert<double>::decode(there, x) && YAML::convert<double>::decode(here, y);
    if (numbers ? x == y : there.Scalar() == here.Scalar()) return "";
    return fmt::format("{} is {} there, {} here", path, show(there), show(here));
  }
  if (there.IsSequence()) {
    if (there.size() != here.size())
      return fmt::format("{} is {} there, {} here", path, show(there), show(here));
    for (std::size_t i = 0; i < there.size(); ++i)
      if (auto d = first_difference(there[i], here[i], fmt::format("{}[{}]", path, i)); !d.empty())
        return d;
    return "";
  }
  std::set<std::string> keys;
  for (const auto& kv : there) keys.insert(kv.first.as<std::string>());
  for (const auto& kv : here) keys.insert(kv.first.as<std::string>());
  for (const auto& k : keys) {
    if (path == "trim" && (k == "from" || k == "max_iterations")) continue;
    if (auto d = first_difference(there[k], here[k], path + "." + k); !d.empty()) return d;
  }
  return "";
}

}  // namespace

std::string trim_checkpoint_path(const std::string& run_dir) {
  return (std::filesystem::path(run_dir) / "trim.ckpt").string();
}

std::string saved_trim_path(const Scenario& s) {
  const std::filesystem::path given(s.trim_from);
  if (given.is_absolute() || std::filesystem::exists(given)) return given.string();
  const auto beside = std::filesystem::path(s.file).parent_path() / given;
  if (!s.file.empty() && std::filesystem::exists(beside)) return beside.string();
  throw ConfigError(s.file.empty() ? s.name : s.file, "trim.from",
                    "'" + s.trim_from +
                        "': no such file (as given, or in the scenario's folder); a trimmed "
                        "run writes RUN/trim.ckpt");
}

ResumedRun saved_trim_run(const Scenario& s) {
  const std::string path = saved_trim_path(s);
  const std::string where = s.file.empty() ? s.name : s.file;
  ResumedRun file = resume_run(path);
  if (file.step != 0 || !file.trim)
    throw ConfigError(where, "trim.from",
                      fmt::format("{}: not a saved trim (a checkpoint of step {}{}); a trimmed "
                                  "run writes RUN/trim.ckpt",
                                  path, file.step, file.trim ? "" : " of an untrimmed run"));
  const YAML::Node a = file.input.root, b = s.root;
  for (const char* k : {"system", "aircraft", "flight", "fidelity", "trim"})
    if (auto d = first_difference(a[k], b[k], k); !d.empty())
      throw ConfigError(where, "trim.from",
                        path + " was trimmed for another flight: " + d +
                            " (the trim holds for its own aircraft, flight, fidelity, trim and "
                            "run.dt_s)");
  if (file.input.dt_s != s.dt_s)
    throw ConfigError(where, "trim.from",
                      fmt::format("{} was trimmed for another flight: run.dt_s is {} there, {} "
                                  "here",
                                  path, file.input.dt_s, s.dt_s));
  ResumedRun run;
  run.checkpoint = path;
  run.step = 0;
  run.input = s;
  run.trim = file.trim;
  run.models = flight_models(s, &*run.trim);
  run.parts = file.parts;
  const std::string what = path + " (trim.from)";
  load_controls_part(run.parts.controls, what, *run.models.controls);
  load_rotor_part(run.parts.rotor, what, *run.models.rotor);
  load_airframe_part(run.parts.airframe, what, *run.models.airframe, run.airframe);
  return run;
}

nlohmann::json saved_trim_json(const Scenario& s, const ResumedRun& run) {
  const double d = 180.0 / 3.14159265358979323846;
  const TrimSolution& t = *run.trim;
  return {{"from", run.checkpoint},
          {"type", s.trim_type},
          {"controls_deg",
           {{"theta0", t.controls[0] * d},
            {"theta1s", t.controls[1] * d},
            {"theta1c", t.controls[2] * d},
            {"theta0tr", t.controls[3] * d}}},
          {"attitude_deg", {{"pitch", t.pitch * d}, {"roll", t.roll * d}}}};
}

FlightModels flight_models(const Scenario& input, const TrimSolution* trim) {
  FlightModels m;
  if (!trim) {
    m.flight = input;
    m.controls = make_controls_model(input);
    m.rotor = make_rotor_model(input);
    m.airframe = make_airframe_model(input);
    return m;
  }
  m.flight = flight_scenario(input, *trim);
  m.controls = make_controls_model(m.flight);
  if (trim->rotor) {
    m.rotor = trim->rotor;
    m.rotor->set_time_offset(trim->rotor_time_s);
  } else {
    m.rotor = make_rotor_model(m.flight);
  }
  m.airframe = make_trimmed_airframe(input, m.flight, *trim);
  return m;
}

std::string checkpoint_path(const std::string& run_dir, std::int64_t step) {
  return (std::filesystem::path(run_dir) / "checkpoints" / fmt::format("step-{}.ckpt", step))
      .string();
}

std::int64_t checkpoint_interval_steps(double every_s, const Scenario& s,
                                       const std::string& option) {
  if (every_s == 0) return 0;
  const double n = std::round(every_s / s.dt_s);
  if (!(every_s > 0) || n < 1 || std::abs(n * s.dt_s - every_s) > 1e-9 * every_s)
    throw ConfigError("(command line)", option,
                      fmt::format("{} s must be a positive multiple of the run's step run.dt_s = "
                                  "{} s ({})",
                                  every_s, s.dt_s, s.file));
  return static_cast<std::int64_t>(n);
}

namespace {
// A role's part: its section marker, then its model's state (and the airframe's sample).
template <class Model>
std::string part(const char* group, const Model& m, const AirframeSample* sample = nullptr) {
  StateWriter w;
  w.group(group);
  m.save_state(w);
  if (sample) w("airframe_sample", *sample);
  return w.bytes();
}
// Reads a part from `r` into its model (and the airframe's sample); returns its bytes.
template <class Model>
std::string read_part(StateReader& r, const char* group, Model& m,
                      AirframeSample* sample = nullptr) {
  const std::size_t from = r.position();
  r.group(group);
  m.load_state(r);
  if (sample) r("airframe_sample", *sample);
  return r.since(from);
}
// A part alone (as a ModelState carries it): read_part, then nothing may follow.
template <class Model>
void load_part(const std::string& bytes, const std::string& what, const char* group, Model& m,
               AirframeSample* sample = nullptr) {
  StateReader r(bytes, what);
  read_part(r, group, m, sample);
  if (!r.at_end()) r.fail("(end)", "bytes after the last field (a part of another model?)");
}
}  // namespace

std::string controls_part(const ControlsModel& m) {
  return part("controls_model", m);
}
std::string rotor_part(const RotorModel& m) {
  return part("rotor_model", m);
}
std::string airframe_part(const AirframeModel& m, const AirframeSample& sample) {
  return part("airframe_model", m, &sample);
}

std::size_t write_run_checkpoint(const std::string& path, const Scenario& input,
                                 const TrimSolution* trim, std::int64_t step,
                                 const CheckpointParts& parts) {
  StateWriter w = begin_checkpoint({build_id(), scenario_hash(input.yaml_text), step});
  w("scenario", input.yaml_text);
  w("scenario_name", input.name);
  CheckpointTrim t;
  if (trim) {
    t.trimmed = true;
    t.controls = trim->controls;
    t.pitch = trim->pitch;
    t.roll = trim->roll;
  }
  w("trim", t);
  for (const std::string* p : {&parts.controls, &parts.rotor, &parts.airframe})
    w.raw(p->data(), p->size());
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  write_checkpoint(path, w);
  return w.bytes().size();
}

std::size_t write_run_checkpoint(const std::string& path, const RunCheckpointSource& src,
                                 std::int64_t step, const AirframeSample& airframe) {
  return write_run_checkpoint(path, *src.input, src.trim, step,
                              {controls_part(*src.models->controls), rotor_part(*src.models->rotor),
                               airframe_part(*src.models->airframe, airframe)});
}

CheckpointIndex::CheckpointIndex(std::string run_dir, std::int64_t every_steps, double dt_s)
    : dir_(std::move(run_dir)), dt_s_(dt_s) {
  index_ = {{"every_steps", every_steps}, {"checkpoints", nlohmann::json::array()}};
}

void CheckpointIndex::add(std::int64_t step, const std::string& path, std::size_t bytes,
                          double write_ms) {
  index_["checkpoints"].push_back({{"step", step},
                                   {"t_s", static_cast<double>(step) * dt_s_},
                                   {"file", std::filesystem::path(path).filename().string()},
                                   {"bytes", bytes},
                                   {"write_ms", write_ms}});
  const auto file = std::filesystem::path(dir_) / "checkpoints" / "index.json";
  const auto tmp = file.string() + ".tmp";
  std::ofstream(tmp) << index_.dump(2) << "\n";
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw ConfigError(file.string(), "(file)", "cannot write: " + ec.message());
}

CheckpointWriterThread::CheckpointWriterThread(std::string run_dir, Scenario input,
                                               std::int64_t every_steps)
    : dir_(std::move(run_dir)),
      input_(std::move(input)),
      index_(dir_, every_steps, input_.dt_s),
      thread_([this] { loop(); }) {}

CheckpointWriterThread::~CheckpointWriterThread() {
  {
    std::lock_guard lk(m_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void CheckpointWriterThread::set_trim(const TrimSolution& t) {
  std::lock_guard lk(m_);
  trim_ = t;
  trim_->rotor.reset();  // only its values are written
}

void CheckpointWriterThread::submit(std::int64_t step, CheckpointParts parts) {
  {
    std::lock_guard lk(m_);
    jobs_.emplace_back(step, std::move(parts));
  }
  cv_.notify_all();
}

nlohmann::json CheckpointWriterThread::finish() {
  std::unique_lock lk(m_);
  cv_.wait(lk, [this] { return jobs_.empty() && !busy_; });
  if (error_) std::rethrow_exception(error_);
  return index_.json();
}

void CheckpointWriterThread::loop() {
  std::unique_lock lk(m_);
  while (true) {
    cv_.wait(lk, [this] { return stop_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stop_ and nothing left
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    busy_ = true;
    const std::optional<TrimSolution> trim = trim_;
    lk.unlock();
    std::exception_ptr err;
    try {
      const auto t0 = std::chrono::steady_clock::now();
      const std::string path = checkpoint_path(dir_, job.first);
      const std::size_t bytes =
          write_run_checkpoint(path, input_, trim ? &*trim : nullptr, job.first, job.second);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      index_.add(job.first, path, bytes, ms);  // finish() reads it only once this thread is idle
    } catch (...) {
      err = std::current_exception();
    }
    lk.lock();
    if (err && !error_) error_ = err;
    busy_ = false;
    cv_.notify_all();
  }
}

ResumedRun resume_run(const std::string& file) {
  CheckpointHeader h;
  StateReader r = open_checkpoint(file, h);
  ResumedRun run;
  run.checkpoint = file;
  run.step = h.step;
  std::string text, name;
  r("scenario", text);
  r("scenario_name", name);
  check_scenario_hash(r, h, scenario_hash(text));
  run.input = parse_scenario(text, name);
  CheckpointTrim t;
  r("trim", t);
  if (t.trimmed) {
    TrimSolution sol;
    sol.converged = true;
    sol.controls = t.controls;
    sol.pitch = t.pitch;
    sol.roll = t.roll;
    run.trim = sol;
  }
  run.models = flight_models(run.input, run.trim ? &*run.trim : nullptr);
  if (h.step >= run.models.flight.n_steps)
    r.fail("step", fmt::format("{} is not before the run's end (step {})", h.step,
                               run.models.flight.n_steps));
  run.parts.controls = read_part(r, "controls_model", *run.models.controls);
  run.parts.rotor = read_part(r, "rotor_model", *run.models.rotor);
  run.parts.airframe = read_part(r, "airframe_model", *run.models.airframe, &run.airframe);
  if (run.airframe.step != h.step)
    r.fail("airframe_sample.step",
           fmt::format("{}, the checkpoint is of step {}", run.airframe.step, h.step));
  if (!r.at_end()) r.fail("(end)", "bytes after the last field (not a checkpoint of this build?)");
  return run;
}

void load_controls_part(const std::string& part, const std::string& what, ControlsModel& m) {
  load_part(part, what, "controls_model", m);
}
void load_rotor_part(const std::string& part, const std::string& what, RotorModel& m) {
  load_part(part, what, "rotor_model", m);
}
void load_airframe_part(const std::string& part, const std::string& what, AirframeModel& m,
                        AirframeSample& sample) {
  load_part(part, what, "airframe_model", m, &sample);
}

}  // namespace heliflex
