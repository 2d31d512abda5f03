#include "heliflex/testing/run.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "heliflex/data_dir.hpp"

namespace heliflex::testing {
namespace {

std::filesystem::path new_folder(const std::string& what) {
  static int count = 0;
  const auto p =
      std::filesystem::temp_directory_path() /
      ("heliflex-" + what + "-" + std::to_string(::getpid()) + "-" + std::to_string(count++));
  std::filesystem::remove_all(p);
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::filesystem::path installed_bin_dir() {
  if (const char* d = std::getenv("HELIFLEX_BIN_DIR"); d && *d) return d;
  return install_prefix() / "bin";
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Report read_report(const std::filesystem::path& run_folder) {
  Report r;
  const std::string text = read_text(run_folder / "report.json");
  if (text.empty()) {
    r.status = "missing";
    r.error = (run_folder / "report.json").string() + " not written";
    return r;
  }
  r.json = nlohmann::json::parse(text, nullptr, false);
  if (r.json.is_discarded()) {
    r.status = "unreadable";
    r.error = (run_folder / "report.json").string() + " is not JSON";
    return r;
  }
  r.status = r.json.is_object() ? r.json.value("status", "") : "";
  if (r.json.contains("error") && r.json["error"].is_object())
    r.error = r.json["error"].value("reason", "");
  if (r.json.contains("timing") && r.json["timing"].is_object())
    r.ctr = r.json["timing"].value("ctr", 0.0);
  return r;
}

Run::Run(RunOptions o) : options_(std::move(o)) {
  if (options_.scenario.empty()) throw std::invalid_argument("RunOptions.scenario is required");
  if (options_.out.empty()) options_.out = new_folder("run");
  if (options_.domain < 0) options_.domain = 100 + static_cast<int>(::getpid() % 100);
  if (options_.domain > 232) throw std::invalid_argument("RunOptions.domain must be 0..232");
  if (options_.bin_dir.empty()) options_.bin_dir = installed_bin_dir();
  std::filesystem::create_directories(options_.out / "logs");
  const std::string domain = std::to_string(options_.domain);
  auto start = [this, &domain](const std::string& program, std::vector<std::string> args) {
    std::vector<std::string> all{"--domain", domain};
    if (program != "monitor") all.insert(all.end(), {"--transport", options_.transport});
    all.insert(all.end(), args.begin(), args.end());
    if (const auto it = options_.extra_args.find(program); it != options_.extra_args.end())
      all.insert(all.end(), it->second.begin(), it->second.end());
    const auto exe = options_.bin_dir / ("heliflex-" + program);
    processes_.emplace_back(
        program, std::make_unique<Process>(exe.string(), all,
                                           (options_.out / "logs" / (program + ".log")).string()));
  };
  const std::string wait = std::to_string(static_cast<int>(options_.deadline_s));
  for (const char* s : {"rotor", "airframe", "controls"}) start(s, {"--wait-config-s", wait});
  if (options_.monitor) start("monitor", {"--out", options_.out.string(), "--wait-s", wait});
  std::vector<std::string> sup{"--scenario", options_.scenario.string(), "--out",
                               options_.out.string()};
  if (options_.monitor) sup.push_back("--require-monitor");
  start("supervisor", sup);
}

bool Run::wait() {
  const auto t0 = std::chrono::steady_clock::now();
  bool ok = true;
  for (auto& [name, p] : processes_) {
    const double left = std::max(0.0, options_.deadline_s - seconds_since(t0));
    if (!p->wait_for(left)) {
      ok = false;
      continue;
    }
    ok = ok && p->exit_code() == 0;
  }
  return ok;
}

int Run::exit_code(const std::string& program) const {
  for (const auto& [name, p] : processes_)
    if (name == program) return p->exit_code().value_or(-1);
  throw std::invalid_argument("no program " + program + " in this run");
}

Report Run::report() const {
  return read_report(options_.out);
}
std::string Run::csv(const std::string& file) const {
  return read_text(options_.out / file);
}
std::string Run::log(const std::string& program) const {
  return read_text(options_.out / "logs" / (program + ".log"));
}

Run::~Run() {
  processes_.clear();  // each Process stops its own (SIGTERM, then SIGKILL)
  remove_stale_shm(options_.domain);
}

Report SimRun::report() const {
  return read_report(out);
}
std::string SimRun::csv(const std::string& file) const {
  return read_text(out / file);
}

SimRun sim(const std::filesystem::path& scenario, const std::filesystem::path& out,
           double deadline_s, const std::filesystem::path& bin_dir) {
  SimRun r;
  r.out = out.empty() ? new_folder("sim") : out;
  std::filesystem::create_directories(r.out);
  const auto exe = (bin_dir.empty() ? installed_bin_dir() : bin_dir) / "heliflex-sim";
  Process p(exe.string(), {"--scenario", scenario.string(), "--out", r.out.string()},
            (r.out / "sim.log").string());
  if (p.wait_for(deadline_s)) r.exit_code = *p.exit_code();
  return r;
}

}  // namespace heliflex::testing
