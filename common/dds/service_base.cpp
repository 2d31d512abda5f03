#include "heliflex/dds/service_base.hpp"

#include <sched.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <thread>

#include "heliflex/build_id.hpp"
#include "heliflex/errors.hpp"

namespace heliflex::dds {

std::atomic<bool> g_stop_requested{false};

namespace {
extern "C" void on_signal(int) {
  g_stop_requested.store(true);
}
}  // namespace

void require_run_name(const std::string& value, const std::string& option) {
  if (!valid_run_name(value))
    throw ConfigError("(command line)", option,
                      "'" + value + "' is not allowed: 1 to 64 characters of A-Z a-z 0-9 - _ . :");
}

void add_observer_name_option(CLI::App& app, std::string& name) {
  app.add_option("--name", name,
                 "this observer's name in the run's status and report (1 to 64 characters of "
                 "A-Z a-z 0-9 - _ . :)")
      ->capture_default_str();
}

DdsOptions observer_dds(DdsOptions o) {
  o.lease_s = 2.0;
  return o;
}

void parse_host_port(const std::string& text, const std::string& option, const std::string& quoted,
                     const std::string& expected, std::string& host, int& port) {
  const auto bad = [&](const std::string& why) {
    return ConfigError("(command line)", option, "'" + quoted + "': " + why);
  };
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw bad(expected);
  host = text.substr(0, colon);
  const std::string p = text.substr(colon + 1);
  char* end = nullptr;
  const long v = std::strtol(p.c_str(), &end, 10);
  if (p.empty() || *end != '\0' || v < 1 || v > 65535) throw bad("the port must be 1 to 65535");
  port = static_cast<int>(v);
}

std::string default_observer_name(const std::string& prefix) {
  char host[65] = {0};
  gethostname(host, sizeof(host) - 1);
  std::string h(host);
  for (char& c : h)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '-';
  if (h.size() > 40) h.resize(40);
  return prefix + "-" + h + "-" + std::to_string(getpid());
}

bool valid_run_name(const std::string& n) {
  return !n.empty() && n.size() <= 64 && std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
           c == ':';
  });
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A closed terminal (or a stopped process whose process group is orphaned) gets SIGHUP: end
  // as on SIGINT, recording flushed, instead of dying with what was buffered.
  sigaction(SIGHUP, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

void arm_exit_watchdog(int code, double seconds) {
  // The log is flushed here, not in the timer: the timer may fire while the normal exit is
  // already destroying spdlog's registry, and a flush then crashed the process (exit 139
  // instead of `code`, 1 of about 20 exits with no run config, 2026-12-22). Lines logged
  // after this point are flushed as they are written (flush_on info, setup_logging).
  spdlog::default_logger()->flush();
  std::thread([code, seconds] {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    std::_Exit(code);
  }).detach();
}

void setup_logging(const std::string& service, const std::string& level) {
  auto logger = spdlog::stderr_logger_mt(service);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

void CommonCli::add(CLI::App& app, PlacementClass cls, int priority) {
  placement_class = cls;
  realtime_priority = priority;
  app.add_option("--domain", dds.domain_id, "DDS domain id (0..232; env HELIFLEX_DOMAIN_ID)")
      ->capture_default_str();
  app.add_option("--profile", dds.profile_file,
                 "Fast DDS XML profile with a participant profile 'heliflex_participant' (env "
                 "HELIFLEX_PROFILE); default: built-in local profile");
  app.add_option("--transport", dds.transport,
                 "built-in profile transport: udp (loopback) or shm (shared memory + loopback "
                 "UDP; a frozen process can stall the others, docs/DESIGN.md section 3)")
      ->capture_default_str();
  app.add_option("--security", dds.security_dir,
                 "DDS Security folder from deploy/security/make-certs.sh (env HELIFLEX_SECURITY); "
                 "default: security off");
  app.add_option("--identity", dds.identity,
                 "identity inside the security folder (default: this service's name)");
  app.add_option("--dds-log", dds.dds_log, "Fast DDS's own log lines: error, warning, info")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  add_placement_options(app, placement, priority);
}

void add_placement_options(CLI::App& app, PlacementOptions& o, int default_priority) {
  app.add_option("--cpus", o.cpus,
                 "auto: with 2 or more CPUs, the step's critical path (rotor, airframe) on the "
                 "first allowed CPU and every other heliflex process on the rest; off; or a CPU "
                 "list (0, 1,3, 2-5); env HELIFLEX_PLACEMENT=off turns the default off")
      ->capture_default_str()
      ->check([](const std::string& t) -> std::string {
        if (t == "auto" || t == "off") return "";
        try {
          parse_cpu_list(t, "--cpus");
        } catch (const ConfigError& e) {
          return e.what();
        }
        return "";
      });
  if (default_priority > 0)
    app.add_option("--realtime", o.realtime,
                   "auto: SCHED_FIFO " + std::to_string(default_priority) +
                       " and memory locked for a paced run (run.pacing real_time or factor), "
                       "normal priority as fast as possible; off (or 0); or a priority 1..98 "
                       "for every run (root or CAP_SYS_NICE; refused: one warning, the run goes "
                       "on); env HELIFLEX_PLACEMENT=off turns the default off")
        ->capture_default_str()
        ->check(realtime_option_problem);
}

StatusPublisher::StatusPublisher(Node& node, const std::string& service,
                                 const std::string& instance)
    : writer_(node, topic::kServiceStatus, QosClass::kState),
      instance_(instance.empty() ? make_instance_id() : instance) {
  writer_.track_matches();
  status_.service(service);
  status_.instance(instance_);
  status_.build_id(build_id());
  status_.state(heliflex::SERVICE_STARTING);
  status_.step(-1);
  publish();
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lk(mu_);
    while (!quit_) {
      cv_.wait_for(lk, std::chrono::milliseconds(100));
      if (quit_) break;
      lk.unlock();
      publish();
      lk.lock();
    }
  });
}

bool StatusPublisher::flush_to(const eprosima::fastrtps::rtps::GuidPrefix_t& participant,
                               double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto left = [&] {
    return timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  while (!writer_.matched_participant(participant) && left() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return writer_.matched_participant(participant) && writer_.wait_acked(std::max(0.0, left()));
}

StatusPublisher::~StatusPublisher() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void StatusPublisher::publish() {
  std::lock_guard<std::mutex> wl(write_mu_);
  {
    std::lock_guard<std::mutex> lk(mu_);
    status_.heartbeat(status_.heartbeat() + 1);
    status_.step_compute_us(compute_steps_ > 0 ? compute_us_ / static_cast<double>(compute_steps_)
                                               : 0.0);
    out_ = status_;  // string fields keep their capacity: no allocation once warm
  }
  writer_.write(out_);
}

void StatusPublisher::set_state(heliflex::ServiceState s, const std::string& message) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    status_.state(s);
    status_.message(message);
  }
  publish();
}

void StatusPublisher::set_run(const std::string& run_id) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.run_id(run_id);
}

void StatusPublisher::set_step(long long step, double t) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.step(step);
  status_.t(t);
}

void StatusPublisher::set_rejected(unsigned long long n) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.rejected_samples(n);
}

void StatusPublisher::set_repaired(unsigned long long n) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.repaired_inputs(n);
}

void StatusPublisher::set_step(long long step, double t, double compute_us) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.step(step);
  status_.t(t);
  compute_us_ += compute_us;
  ++compute_steps_;
}

void StatusPublisher::set_note(const std::string& note) {
  std::lock_guard<std::mutex> lk(mu_);
  if (status_.state() != heliflex::SERVICE_ERROR) status_.message(note);
}

void StatusPublisher::set_restarts(long restarts) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.restarts(restarts);
}

void StatusPublisher::set_lag(double lag_ms) {
  std::lock_guard<std::mutex> lk(mu_);
  status_.lag_ms(lag_ms);
}

PeerTracker::PeerTracker(Node& node) : reader_(node, topic::kServiceStatus, QosClass::kState) {}

bool PeerTracker::poll() {
  bool any = false;
  eprosima::fastrtps::rtps::GuidPrefix_t from;
  while (reader_.take(sample_, &from)) {
    any = true;
    // A process serves one run: once seen serving another, it is stale for good (its later
    // samples are ignored even if one came without a run id).
    if (stale_instances_.count(sample_.instance()) > 0) {
      ++stale_;
      continue;
    }
    if (!run_id_.empty() && !sample_.run_id().empty() && sample_.run_id() != run_id_) {
      stale_instances_.insert(sample_.instance());
      ++stale_;
      continue;
    }
    const bool observer = sample_.service() == kObserverService;
    if (!observer && !run_id_.empty() && sample_.run_id() == run_id_)
      newest_participant_[sample_.service()] = from;
    PeerInfo& p = observer ? observers_[sample_.instance()] : peers_[sample_.service()];
    // A second process claiming this service is a duplicate from its second sample on: a lone
    // sample can be a leftover in a stale process's transient-local history (KeySafe, node.hpp),
    // and a stale process's next sample names its run, which makes it stale for good above.
    const bool claims = !replaceable_ || (!run_id_.empty() && sample_.run_id() == run_id_);
    if (!p.instance.empty() && p.instance != sample_.instance() && p.duplicate_instance.empty() &&
        claims && ++second_claims_[sample_.instance()] >= 2) {
      p.duplicate_instance = sample_.instance();
      spdlog::warn("second '{}': instance {} (run '{}', state {}, step {}) beside {}",
                   sample_.service(), sample_.instance(), sample_.run_id(),
                   static_cast<int>(sample_.state()), sample_.step(), p.instance);
    }
    if (p.instance.empty()) p.instance = sample_.instance();
    if (p.instance == sample_.instance()) {
      p.run_id = sample_.run_id();
      p.state = sample_.state();
      p.step = sample_.step();
      p.message = sample_.message();
      p.build_id = sample_.build_id();
      p.rejected_samples = sample_.rejected_samples();
      p.repaired_inputs = sample_.repaired_inputs();
      p.step_compute_us = sample_.step_compute_us();
      p.lag_ms = sample_.lag_ms();
      p.restarts = sample_.restarts();
      p.last_seen = SteadyClock::now();
    }
  }
  return any;
}

void PeerTracker::forget(const std::string& service) {
  auto it = peers_.find(service);
  if (it == peers_.end()) return;
  stale_instances_.insert(it->second.instance);
  // A replacement that claimed the service meanwhile becomes it with its next sample.
  peers_.erase(it);
}

const eprosima::fastrtps::rtps::GuidPrefix_t* PeerTracker::newest_participant(
    const std::string& service) const {
  auto it = newest_participant_.find(service);
  return it == newest_participant_.end() ? nullptr : &it->second;
}

const PeerInfo* PeerTracker::find(const std::string& service) const {
  auto it = peers_.find(service);
  return it == peers_.end() ? nullptr : &it->second;
}

int PeerTracker::observers_in(double max_silence_s, const std::string& run_id,
                              std::optional<heliflex::ServiceState> state) const {
  int n = 0;
  for (const auto& [name, p] : observers_)
    if ((run_id.empty() || p.run_id == run_id) && (!state || p.state == *state) &&
        p.alive(max_silence_s))
      ++n;
  return n;
}

double PeerTracker::silence_s(const std::string& service,
                              SteadyClock::time_point never_seen_since) const {
  const PeerInfo* p = find(service);
  return std::chrono::duration<double>(SteadyClock::now() - (p ? p->last_seen : never_seen_since))
      .count();
}

void append_unmatched(std::string& list, const char* what, int matched, int needed) {
  if (matched >= needed) return;
  if (!list.empty()) list += ", ";
  list += fmt::format("{} {} of {}", what, matched, needed);
}

}  // namespace heliflex::dds
