// Building blocks of every service process: logging, signals, the status heartbeat and the
// tracking of peers' status (liveliness, duplicates).
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "heliflex/dds/node.hpp"
#include "heliflex/dds/placement.hpp"

namespace heliflex::dds {

using SteadyClock = std::chrono::steady_clock;

inline double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

// Appends "what matched of needed" (e.g. "ControlInputs writer 2 of 3") to a comma-separated
// list of endpoints that matched fewer remote endpoints than needed; nothing if enough matched.
void append_unmatched(std::string& list, const char* what, int matched, int needed);

// A run id or observer name: 1 to 64 characters of A-Z a-z 0-9 - _ . : (the step inputs carry
// run_id as string<64>, idl/heliflex.idl).
bool valid_run_name(const std::string& name);
// ConfigError naming the command-line `option` unless valid_run_name(value).
void require_run_name(const std::string& value, const std::string& option);
// An observer's --name option (heliflex-monitor, heliflex-view), defaulting to `name`.
void add_observer_name_option(CLI::App& app, std::string& name);

// An observer's participant options (heliflex-monitor, heliflex-view, heliflex-bridge): a 2 s
// lease (services 5 s), so that the writers drop a stopped or killed observer 2 s after its last
// sign of life. Until then it costs every write (a matched reader that acknowledges nothing
// does, in Fast DDS 2.9.1; deploy/README.md "Observers").
DdsOptions observer_dds(DdsOptions o);

// "HOST:PORT" -> host and port (1 to 65535); otherwise ConfigError naming the command-line
// `option` and quoting `quoted` (the option's whole text) with `expected` (e.g. "expected
// ADDR:PORT, e.g. 127.0.0.1:8080") or the port's range.
void parse_host_port(const std::string& text, const std::string& option, const std::string& quoted,
                     const std::string& expected, std::string& host, int& port);

// An observer's default name: <prefix>-<host>-<pid>, the host cut to 40 characters of the
// allowed ones (heliflex-monitor: "monitor", heliflex-view: "view").
std::string default_observer_name(const std::string& prefix);

// SIGINT/SIGTERM set this flag; every loop polls it at least every 50 ms.
extern std::atomic<bool> g_stop_requested;
void install_signal_handlers();

// Shutdown watchdog: once a service has finished its work, tearing down the DDS entities must
// not keep the process alive. Arms a detached timer that ends the process with `code` if the
// teardown has not finished within `seconds` (recordings are flushed before this is armed).
// Needed: Fast DDS 2.9.1 can spin forever deleting a writer whose periodic heartbeat runs
// while a reader has not acknowledged everything, e.g. a SIGSTOPped monitor (the event thread
// loops in StatefulWriter::add_gaps_for_holes_in_history_; eProsima/Fast-DDS#4076, fixed in
// 2.10 and later): 4 of 12 service exits hung so, 2026-12-16. A normal teardown takes tens of
// ms; the shared-memory files a cut-off teardown leaves are removed at the next start
// (remove_stale_shm_files).
void arm_exit_watchdog(int code, double seconds = 1.0);

// spdlog to stderr, one line per event: "[time] [service] [level] message".
void setup_logging(const std::string& service, const std::string& level);

// Adds --cpus; with `default_priority` > 0 also --realtime (the services of the step and the
// supervisor; the observers have no real-time work): placement.hpp.
void add_placement_options(CLI::App& app, PlacementOptions& o, int default_priority);

// Adds --domain, --profile, --transport, --log-level and the placement options (--cpus; with
// realtime_priority > 0 --realtime: placement.hpp) to a CLI11 app.
struct CommonCli {
  DdsOptions dds = options_from_env();
  std::string log_level = "info";
  PlacementOptions placement = placement_from_env();
  PlacementClass placement_class = PlacementClass::kOther;
  int realtime_priority = 0;  // SCHED_FIFO priority of --realtime auto (0: no --realtime)
  void add(CLI::App& app, PlacementClass cls = PlacementClass::kOther, int realtime_priority = 0);
  // Applies the placement (apply_placement) before the DDS participant exists.
  void place() const { apply_placement(placement, placement_class, realtime_priority); }
  // Once the run's pacing is known (apply_realtime_for_run).
  void place_for_run(bool paced) const {
    apply_realtime_for_run(placement, paced, realtime_priority);
  }
};

// ServiceStatus.service of every observer (heliflex-monitor): observers are told apart by their
// instance name, any number may watch, and none is ever a duplicate.
inline constexpr const char* kObserverService = "monitor";
// An observer whose heartbeat (every 100 ms) is older than this is not counted as present: by the
// supervisor (who is there, whom the end of a good run waits for) and by the services' flush of
// their last samples at the end of a run.
inline constexpr double kObserverPresentS = 1.0;

// Publishes this service's ServiceStatus on every change and as a heartbeat every 100 ms. The
// set_* calls of the step loop only update fields under a short lock: they never wait for a DDS
// write (a write can take milliseconds, e.g. while a secure participant joins).
class StatusPublisher {
 public:
  // instance: ServiceStatus.instance; "" = host:pid:nonce (make_instance_id).
  StatusPublisher(Node& node, const std::string& service, const std::string& instance = "");
  ~StatusPublisher();
  void set_state(heliflex::ServiceState s, const std::string& message = "");
  void set_run(const std::string& run_id);
  void set_step(long long step, double t);  // no immediate publish (heartbeat carries it)
  void set_rejected(unsigned long long n);  // rejected input samples so far (heartbeat carries it)
  void set_repaired(unsigned long long n);  // step inputs recovered by re-request so far
  // A step done in compute_us of model time (the heartbeat carries the run's mean so far).
  void set_step(long long step, double t, double compute_us);
  void set_lag(double lag_ms);  // supervisor, paced runs: lateness of the last step (ms)
  // The restarts of the run this process has rolled back for or joined at (run.restart_on_fault).
  void set_restarts(long restarts);
  // A note in ServiceStatus.message while the state is not an error (the heartbeat carries it).
  void set_note(const std::string& note);
  const std::string& instance() const { return instance_; }
  // Waits at most timeout_s until every reader has the last status (before a quick exit).
  bool flush(double timeout_s) { return writer_.wait_acked(timeout_s); }
  // The same, first waiting (within the same timeout_s) until a reader of `participant` (the
  // supervisor's, say) has matched: a reader that has not matched yet is not waited for by
  // flush, and a process that exits at once would be gone before it is seen.
  bool flush_to(const eprosima::fastrtps::rtps::GuidPrefix_t& participant, double timeout_s);

 private:
  // Writes the current fields (under write_mu_, so samples leave in the order they were taken).
  void publish();
  Writer<heliflex::ServiceStatus, heliflex::ServiceStatusPubSubType> writer_;
  std::string instance_;
  heliflex::ServiceStatus status_;  // under mu_
  heliflex::ServiceStatus out_;     // under write_mu_: the copy being written
  std::mutex write_mu_;             // taken before mu_, never inside it
  std::mutex mu_;
  std::condition_variable cv_;
  bool quit_ = false;
  double compute_us_ = 0;  // under mu_: model time of the steps so far
  long long compute_steps_ = 0;
  std::thread thread_;
};

struct PeerInfo {
  std::string instance;
  std::string run_id;
  heliflex::ServiceState state = heliflex::SERVICE_STARTING;
  long long step = -1;
  std::string message;
  std::string build_id;  // git describe of the peer's build
  unsigned long long rejected_samples = 0;
  unsigned long long repaired_inputs = 0;
  double step_compute_us = 0;  // the peer's mean model time per step so far
  double lag_ms = 0;           // supervisor: lateness of the last step in paced runs
  long restarts = 0;           // the run's restarts this process has rolled back for or joined at
  SteadyClock::time_point last_seen;
  std::string duplicate_instance;  // set when a second process claims the same service name
  // Its last heartbeat (every 100 ms) is at most max_silence_s old.
  bool alive(double max_silence_s) const {
    return std::chrono::duration<double>(SteadyClock::now() - last_seen).count() <= max_silence_s;
  }
};

// Follows ServiceStatus samples of every peer.
class PeerTracker {
 public:
  explicit PeerTracker(Node& node);
  // Once set, status samples of processes serving another run (a stale process from an
  // earlier run, e.g. a host that comes back) are ignored: neither peers nor duplicates.
  void set_run(const std::string& run_id) { run_id_ = run_id; }
  // Runs that restart dead services (run.restart_on_fault): a second process claiming a taken
  // service is a duplicate only once it serves this run (a replacement starts before its
  // predecessor is declared dead, and waits for the RunConfig that names it).
  void set_replaceable(bool on) { replaceable_ = on; }
  // The service's process is dead: its instance is stale for good, and the next process that
  // claims the service is the service.
  void forget(const std::string& service);
  unsigned long long stale_samples() const { return stale_; }
  // Drains the reader; returns true if anything arrived.
  bool poll();
  // Services by name (never an observer).
  const std::map<std::string, PeerInfo>& peers() const { return peers_; }
  const PeerInfo* find(const std::string& service) const;
  // Observers (ServiceStatus.service kObserverService) by instance name: the monitors that
  // were seen, whatever their number; they never count as duplicates.
  const std::map<std::string, PeerInfo>& observers() const { return observers_; }
  // Observers whose heartbeat is at most `max_silence_s` old; with run_id and state: only those
  // serving that run in that state.
  int observers_in(double max_silence_s, const std::string& run_id = "",
                   std::optional<heliflex::ServiceState> state = std::nullopt) const;
  fdds::Condition& condition() { return reader_.condition(); }
  // Seconds since the last heartbeat of `service`; if it was never seen, seconds since
  // `never_seen_since` (the moment the caller started to expect it).
  double silence_s(const std::string& service, SteadyClock::time_point never_seen_since) const;
  // The participant of the newest process that claimed `service` for this run (a restarted
  // service's new process, once its status arrived, while find() still names the old one);
  // nullptr if none was seen.
  const eprosima::fastrtps::rtps::GuidPrefix_t* newest_participant(
      const std::string& service) const;

 private:
  Reader<heliflex::ServiceStatus, heliflex::ServiceStatusPubSubType> reader_;
  std::map<std::string, PeerInfo> peers_, observers_;
  heliflex::ServiceStatus sample_;
  std::map<std::string, eprosima::fastrtps::rtps::GuidPrefix_t> newest_participant_;
  std::string run_id_;
  std::set<std::string> stale_instances_;     // instances seen serving another run
  std::map<std::string, int> second_claims_;  // samples of an instance claiming a taken service
  unsigned long long stale_ = 0;
  bool replaceable_ = false;
};

}  // namespace heliflex::dds
