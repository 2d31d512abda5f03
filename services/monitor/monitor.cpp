// The monitor's logic (heliflex/monitor.hpp): joins a run as an observer, records every topic
// and prints the status line.
#include "heliflex/monitor.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>
#include <thread>

#include "heliflex/build_id.hpp"
#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/dds/topics.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/record_cli.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex::dds {
namespace {

// What the monitor keeps for one recorded topic (the topic list, heliflex/dds/topics.hpp): the
// reader of its recording batches (heliflex/batch/<Idl>), the batch being taken, the rows of one
// of its steps and the last step recorded.
template <class Topic>
struct Recording {
  Reader<typename Topic::batch_type, typename Topic::batch_pubsub_type> reader;
  typename Topic::batch_type msg;
  std::vector<typename Topic::sample_type> rows;
  long long last = -1;
};
using Recordings = PerDataTopic<Recording>;

class Monitor {
 public:
  Monitor(const CommonCli& cli, std::string name, std::string out_dir, double wait_s,
          bool best_effort, const RecordRates& rates, RecordFormat format)
      : rates_(rates),
        format_(format),
        name_(std::move(name)),
        out_dir_(std::move(out_dir)),
        out_given_(!out_dir_.empty()),
        wait_s_(wait_s),
        best_effort_(best_effort),
        node_(observer_dds(cli.dds), "heliflex-monitor"),
        status_(node_, kObserverService, name_),
        peers_(node_),
        config_r_(node_, topic::kRunConfig, QosClass::kState),
        summary_r_(node_, topic::kRunSummary, QosClass::kState),
        trim_point_r_(node_, topic::kTrimPoint, QosClass::kTrim),
        trim_eval_r_(node_, topic::kTrimEvaluation, QosClass::kTrim),
        trim_result_r_(node_, topic::kTrimResult, QosClass::kState) {
    for_each_recording([&](auto& r, const auto& topic) {
      r.reader = {node_, topic.batch_topic, QosClass::kBatch, best_effort_};
    });
    for (fdds::Condition* c :
         {&peers_.condition(), &config_r_.condition(), &summary_r_.condition(),
          &trim_point_r_.condition(), &trim_eval_r_.condition(), &trim_result_r_.condition()})
      ws_.attach_condition(*c);
    for_each_recording([&](auto& r, const auto&) { ws_.attach_condition(r.reader.condition()); });
  }

  ~Monitor() {
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;

  int run() {
    const auto start = SteadyClock::now();
    while (!g_stop_requested) {
      fdds::ConditionSeq active;
      if (rec_) {
        // Recording: drain every 10 ms instead of waking on every sample. Measured: the
        // monitor spent half its CPU in wake-ups and futexes (kernel 37 %, syscall 12 %), and its
        // CPU is taken from the lockstep on a 2-core machine. The batch readers keep 32 batches
        // of 32 steps (a second at 1000 steps/s), so nothing is lost.
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      } else {
        ws_.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000));
      }
      if (!rec_) {
        eprosima::fastrtps::rtps::GuidPrefix_t supervisor;
        if (config_r_.take(config_, &supervisor)) {
          if (!open_run()) {
            status_.set_state(heliflex::SERVICE_ERROR, "run folder taken");
            // Seen by the supervisor (report.observers) before we go: its reader may match
            // this writer only after the config came (at most 2 s).
            if (!status_.flush_to(supervisor, 2.0))
              spdlog::warn("the supervisor did not take this monitor's status within 2 s");
            return exit_code::kConfig;
          }
        } else if (seconds_since(start) > wait_s_) {
          spdlog::error("no run config within {} s", wait_s_);
          return exit_code::kPeerFault;
        }
        drain_status(false);
        continue;
      }
      drain_all();
      if (!ready_) {
        const std::string unmatched = unmatched_readers();
        if (!unmatched.empty()) all_matched_since_ = SteadyClock::time_point{};
        if (unmatched.empty() && all_matched_since_ == SteadyClock::time_point{})
          all_matched_since_ = SteadyClock::now();
        // READY 250 ms after every reader matched: the writers' side of the match can come a
        // little later, and the services count matched readers, which an outside reader also
        // adds to (seen: a monitor that lost steps 0-6 beside a foreign reliable reader).
        if (unmatched.empty() && seconds_since(all_matched_since_) >= 0.25) {
          ready_ = true;
          status_.set_state(heliflex::SERVICE_READY);
        } else if (!warned_unmatched_ && seconds_since(config_time_) > 5.0) {
          // Fast DDS 2.9.1 with security now and then never matches one participant's
          // endpoints with a participant that joins a run late (deploy/README.md "Security").
          warned_unmatched_ = true;
          spdlog::warn(
              "endpoints not matched 5 s after the run config: {}; a topic without a writer is "
              "not recorded (with security, restarting the monitor makes a new handshake)",
              unmatched);
        }
      }
      print_status_line(false);
      rec_->maybe_flush();
      if (summary_) {
        // Drain what is still in flight, then finish: after a good run until every stepped
        // topic holds the run's last step (a sample still being repaired can arrive after
        // the summary), at most 2 s; after a failed run until no batch came for 100 ms, at
        // most 1 s (each service sends the batch it began when it fails or is aborted; a
        // fault ends everything within 2 s, docs/DESIGN.md §3).
        const bool ok = summary_->status() == "ok";
        const auto until = SteadyClock::now() + std::chrono::milliseconds(ok ? 2000 : 1000);
        // The run's last step: a resumed run's steps count from RunConfig.first_step.
        const long long last = config_.first_step() + summary_->steps() - 1;
        auto quiet_since = SteadyClock::now();
        while (SteadyClock::now() < until) {
          if (drain_all()) quiet_since = SteadyClock::now();
          if (ok && recorded_to(last).empty()) break;
          if (!ok && seconds_since(quiet_since) >= 0.1) break;
          ws_.wait(active, eprosima::fastrtps::Duration_t(0, 20'000'000));
        }
        if (const std::string missing = recorded_to(last); ok && !missing.empty())
          spdlog::warn("recording incomplete after the run (last step {}): last steps {}", last,
                       missing);
        write_summary();
        print_status_line(true);
        rec_->flush();
        const std::string lost = lost_samples();
        if (!lost.empty())
          spdlog::warn("samples lost (this monitor fell too far behind the writers): {}", lost);
        status_.set_state(heliflex::SERVICE_DONE, lost.empty() ? "" : "lost samples: " + lost);
        spdlog::info("recorded run {} in {}", config_.run_id(), rec_->dir());
        return summary_->status() == "ok" ? exit_code::kOk : exit_code::kPeerFault;
      }
      // The supervisor is lost after deadlines.liveliness_s + 1 s without its heartbeat (a
      // secure run under load delayed it past 1 s while the run went on), or after
      // liveliness_s once a service of the run says so too (a killed supervisor: the services
      // report "supervisor lost" after liveliness_s; the monitor then ends with them).
      bool service_failed = false;
      for (const auto& [name, p] : peers_.peers())
        if (name != "supervisor" && p.run_id == run_id_ && p.state == heliflex::SERVICE_ERROR)
          service_failed = true;
      if (peers_.silence_s("supervisor", config_time_) >
          liveliness_s_ + (service_failed ? 0.0 : 1.0)) {
        rec_->flush();
        spdlog::error("supervisor lost; recording of {} flushed to {}", config_.run_id(),
                      rec_->dir());
        status_.set_state(heliflex::SERVICE_ERROR, "supervisor lost");
        return exit_code::kPeerFault;
      }
    }
    if (rec_) rec_->flush();
    status_.set_state(heliflex::SERVICE_ERROR, "stopped by signal");
    return exit_code::kSignal;
  }

 private:
  // Calls f(recording, topic entry) for every recorded topic, in the list's order.
  template <class F>
  void for_each_recording(F&& f) {
    for_each_per_topic(recordings_, f);
  }
  template <class F>
  void for_each_recording(F&& f) const {
    for_each_per_topic(recordings_, f);
  }

  // The topics not yet recorded to the run's last step `last` (a topic written past it, the
  // airframe's state, to its own last), e.g. "airframe_state 1999, rotor_loads 1998"; "" when
  // all are. A topic the model writes only when it computes it (blade loads) counts once begun.
  std::string recorded_to(long long last) const {
    std::string out;
    for_each_recording([&](const auto& r, const auto& t) {
      const long long due = last + t.recorded.steps_past_last;
      if (r.last < due && !(t.recorded.optional && r.last < 0))
        out += fmt::format("{}{} {}", out.empty() ? "" : ", ", t.recorded.file, r.last);
    });
    return out;
  }

  // Readers without a writer matched, e.g. "batch AirframeState reader 0 of 1"; "" when all have
  // one.
  std::string unmatched_readers() const {
    std::string out;
    for_each_recording([&out](const auto& r, const auto& t) {
      append_unmatched(out, endpoint_label(t.batch_topic, Side::kReader).c_str(),
                       r.reader.matched(),
                       required_matches(t.batch_topic, party::kMonitor, Side::kReader, RunShape{}));
    });
    return out;
  }

  // Takes the run folder (false: another monitor records into it) and starts recording.
  bool open_run() {
    run_id_ = config_.run_id();
    peers_.set_run(run_id_);
    config_time_ = SteadyClock::now();
    if (out_dir_.empty()) out_dir_ = "out/" + run_id_;
    if (!lock_folder(out_dir_)) {
      const std::string holder = read_lock_holder(out_dir_);
      if (out_given_) {
        spdlog::error(
            "--out {}: another monitor records into this folder ({}); give each "
            "monitor its own --out",
            out_dir_, holder);
        return false;
      }
      // The default folder is taken (a second monitor on this host): a folder of our own in it.
      const std::string mine = (std::filesystem::path(out_dir_) / name_).string();
      spdlog::info("run folder {} is recorded by {}; recording to {}", out_dir_, holder, mine);
      out_dir_ = mine;
      if (!lock_folder(out_dir_)) {
        spdlog::error("--out {}: another monitor records into this folder ({})", out_dir_,
                      read_lock_holder(out_dir_));
        return false;
      }
    }
    rec_.emplace(out_dir_, rates_, format_);
    std::ofstream(std::filesystem::path(out_dir_) / "scenario.yaml") << config_.scenario_yaml();
    try {
      liveliness_s_ =
          parse_scenario(config_.scenario_yaml(), config_.scenario_name()).deadlines.liveliness_s;
    } catch (const ConfigError& e) {
      spdlog::warn("scenario of run {} does not parse here: {}", run_id_, e.what());
    }
    n_steps_ = config_.n_steps();
    status_.set_run(run_id_);
    status_.set_state(heliflex::SERVICE_CONFIGURING);
    spdlog::info("{} recording run {} ({}) to {}", name_, run_id_, config_.scenario_name(),
                 out_dir_);
    return true;
  }

  // An exclusive lock on <dir>/.monitor.lock, held until this process ends (the kernel drops it
  // when a killed monitor's descriptor closes); the file names the holder.
  bool lock_folder(const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    const std::string path = (std::filesystem::path(dir) / ".monitor.lock").string();
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw ConfigError(path, "--out", std::string("cannot open: ") + strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return false;
    }
    const std::string who = fmt::format("{} pid {}\n", name_, getpid());
    if (::ftruncate(fd, 0) != 0 || ::write(fd, who.data(), who.size()) < 0)
      spdlog::warn("cannot write {}", path);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = fd;
    return true;
  }
  static std::string read_lock_holder(const std::string& dir) {
    std::ifstream in(std::filesystem::path(dir) / ".monitor.lock");
    std::string line;
    std::getline(in, line);
    return line.empty() ? "unknown" : line;
  }

  void drain_status(bool record) {
    while (true) {
      // PeerTracker keeps the latest state; the recorder gets every sample it saw.
      if (!peers_.poll()) break;
    }
    if (record) {
      const auto record_changes = [this](const std::string& service, const std::string& key,
                                         const PeerInfo& p) {
        auto& last = last_recorded_[key];
        if (last.first != p.state || last.second != p.step) {
          rec_->status(service, p.instance, state_name(p.state), p.step, 0.0, 0, p.message);
          last = {p.state, p.step};
        }
      };
      for (const auto& [name, p] : peers_.peers()) record_changes(name, name, p);
      // Observers (this one too), by instance name; their step is the last one they recorded.
      for (const auto& [name, p] : peers_.observers())
        record_changes(kObserverService, "observer:" + name, p);
    }
  }

  // Records a sample only if it belongs to the run, its step is in the run and its values are
  // finite; anything else is counted (ServiceStatus.rejected_samples) and dropped.
  bool keep(std::string_view run_id, long long step, bool finite) {
    if (run_id == run_id_ && step >= 0 && step <= n_steps_ && finite) return true;
    ++rejected_;
    status_.set_rejected(rejected_);
    if (rejected_ <= 3) spdlog::warn("rejected sample (run '{}', step {})", run_id, step);
    return false;
  }

  // A step recorded already (each writer delivers its steps in order): after a restart
  // (run.restart_on_fault) every service computes again, bit for bit, the steps since the
  // checkpoint it rolled back to; they are in the recording once.
  bool first_time(long long step, long long last_recorded) {
    if (step > last_recorded) return true;
    if (repeated_++ == 0)
      spdlog::info(
          "step {} again (a restart rolled the run back): the steps recorded already "
          "are not recorded twice",
          step);
    return false;
  }

  // Records what has come; true if any batch came.
  bool drain_all() {
    drain_status(true);
    bool any = false;
    for_each_recording([this, &any](auto& r, const auto&) {
      while (r.reader.take(r.msg)) {
        any = true;
        for (const auto& step : r.msg.steps()) {
          // A blade-loads sample whose moment sequences do not match Nb x S converts to no rows.
          const bool ok = rows_from_idl(step, r.rows) &&
                          std::all_of(r.rows.begin(), r.rows.end(),
                                      [](const auto& row) { return fields_finite(row); });
          if (keep(step.run_id().c_str(), step.step(), ok) && first_time(step.step(), r.last)) {
            for (const auto& row : r.rows) rec_->record(row);
            r.last = std::max<long long>(r.last, step.step());
          }
        }
      }
    });
    drain_trim();
    // ServiceStatus.step of an observer: the last step of which every stepped topic is
    // recorded (the services stop flushing to it once it has the run's last step).
    long long recorded = std::numeric_limits<long long>::max();
    for_each_recording([&recorded](const auto& r, const auto& t) {
      if (!t.recorded.optional) recorded = std::min(recorded, r.last - t.recorded.steps_past_last);
    });
    status_.set_step(recorded, 0.0);
    heliflex::RunSummary s;
    while (summary_r_.take(s))
      if (s.run_id() == run_id_) summary_ = s;
    return any;
  }

  // The trim's exchange (docs/DESIGN.md §4): trim_points.csv, trim_evaluations.csv (both from
  // when this monitor joined: VOLATILE) and trim_result.csv (TRANSIENT_LOCAL: late joiners too).
  void drain_trim() {
    std::string line;
    heliflex::TrimPoint p;
    while (trim_point_r_.take(p)) {
      if (!keep(p.run_id(), 0, all_finite(p))) continue;
      open_once(trim_points_, "trim_points.csv",
                "eval_id,theta0[rad],theta1s[rad],theta1c[rad],theta0tr[rad],u[m/s],v[m/s],"
                "w[m/s],p[rad/s],q[rad/s],r[rad/s],phi[rad],theta[rad],psi[rad],start_from");
      line = std::to_string(p.eval_id());
      append_csv_all(line, p.controls());
      append_csv_all(line, p.velocity());
      append_csv_all(line, p.rates());
      append_csv_all(line, p.euler());
      line += "," + std::to_string(p.start_from());
      trim_points_->row(line);
    }
    heliflex::TrimEvaluation e;
    while (trim_eval_r_.take(e)) {
      if (!keep(e.run_id(), 0, all_finite(e))) continue;
      open_once(trim_evals_, "trim_evaluations.csv",
                "eval_id,service,revolutions,periodic,Fx[N],Fy[N],Fz[N],Mx[Nm],My[Nm],Mz[Nm],"
                "beta0[rad],beta1c[rad],beta1s[rad],zeta0[rad],zeta1c[rad],zeta1s[rad],power[W],"
                "res_u[m/s2],res_v[m/s2],res_w[m/s2],res_p[rad/s2],res_q[rad/s2],res_r[rad/s2],"
                "acc_u[m/s2],acc_v[m/s2],acc_w[m/s2],acc_p[rad/s2],acc_q[rad/s2],acc_r[rad/s2],"
                "hub_Fx_O[N],hub_Fy_O[N],hub_Fz_O[N],hub_Mx_O[Nm],hub_My_O[Nm],hub_Mz_O[Nm],"
                "induced_power[W],profile_power[W]");
      line = fmt::format("{},{},{},{}", e.eval_id(), e.service(), e.revolutions(),
                         e.periodic() ? 1 : 0);
      append_csv_all(line, e.force_fus());
      append_csv_all(line, e.moment_fus());
      append_csv_all(line, e.multiblade());
      append_csv(line, e.power());
      append_csv_all(line, e.residual());
      append_csv_all(line, e.acceleration());
      append_csv_all(line, e.hub_force_o());
      append_csv_all(line, e.hub_moment_o());
      append_csv(line, e.induced_power());
      append_csv(line, e.profile_power());
      trim_evals_->row(line);
    }
    heliflex::TrimResult r;
    while (trim_result_r_.take(r)) {
      if (!keep(r.run_id(), 0, std::isfinite(r.residual_norm()))) continue;
      CsvFile f(trim_file_path("trim_result.csv"));
      f.header(
          "converged,iterations,residual_norm,theta0[rad],theta1s[rad],theta1c[rad],"
          "theta0tr[rad],phi[rad],theta[rad],psi[rad],power[W]");
      line = fmt::format("{},{}", r.converged() ? 1 : 0, r.iterations());
      append_csv(line, r.residual_norm());
      append_csv_all(line, r.controls());
      append_csv_all(line, r.euler());
      append_csv(line, r.power());
      f.row(line);
      spdlog::info("run {} trim {} in {} iterations", run_id_,
                   r.converged() ? "converged" : "did not converge", r.iterations());
    }
    if (trim_points_) trim_points_->flush();
    if (trim_evals_) trim_evals_->flush();
  }
  std::string trim_file_path(const char* name) const {
    return (std::filesystem::path(out_dir_) / name).string();
  }
  // Opens a trim file in the run folder with its header on its first row.
  void open_once(std::optional<CsvFile>& f, const char* name, const char* header) {
    if (f) return;
    f.emplace(trim_file_path(name));
    f->header(header);
  }

  void print_status_line(bool force) {
    const auto now = SteadyClock::now();
    if (!force && now - last_line_ < std::chrono::seconds(1)) return;
    last_line_ = now;
    std::string services;
    // A running service's note (the live controls: "pilot input stale: ...") beside its state.
    for (const auto& [name, p] : peers_.peers())
      services += fmt::format(" {}={}{}", name, state_name(p.state),
                              p.message.empty() ? "" : " (" + p.message + ")");
    // Paced runs: the supervisor's lateness of the last step, shown as the real-time margin.
    std::string margin;
    if (const PeerInfo* sup = peers_.find("supervisor"); sup && sup->lag_ms != 0)
      margin = fmt::format(" real-time margin {:+.2f} ms", -sup->lag_ms);
    const std::string lost = lost_samples();
    spdlog::info("run {} step {}/{}{}{} observers {}{}", run_id_,
                 std::get<recorded_index<ControlSample>>(recordings_).last + 1, n_steps_, margin,
                 services, peers_.observers_in(1.0, run_id_), lost.empty() ? "" : " lost " + lost);
  }

  // Batches of the stepped topics that this monitor's readers will never get (a reliable reader:
  // the writer's 32-batch history moved past them before a repair got through; a best-effort
  // reader: any gap), e.g. "RotorState 2 batches"; "" when none.
  std::string lost_samples() const {
    std::string out;
    for_each_recording([&out](const auto& r, const auto& t) {
      if (const long long n = r.reader.lost(); n > 0)
        out += fmt::format("{}{} {} batches", out.empty() ? "" : ", ", t.recorded.idl, n);
    });
    return out;
  }

  void write_summary() {
    std::ofstream out(std::filesystem::path(out_dir_) / "run_summary.csv");
    out << "status,error_service,error_step,reason,steps,sim_time[s],wall[s]\n";
    std::string reason = summary_->reason();
    for (char& ch : reason)
      if (ch == ',' || ch == '\n') ch = ';';
    out << summary_->status() << "," << summary_->error_service() << "," << summary_->error_step()
        << "," << reason << "," << summary_->steps() << "," << summary_->sim_time_s() << ","
        << summary_->wall_s() << "\n";
  }

  RecordRates rates_;
  RecordFormat format_;
  std::string name_;
  std::string out_dir_;
  bool out_given_;  // --out given: a folder taken by another monitor is an error
  int lock_fd_ = -1;
  double wait_s_;
  bool best_effort_;
  Node node_;
  StatusPublisher status_;
  PeerTracker peers_;
  Reader<heliflex::RunConfig, heliflex::RunConfigPubSubType> config_r_;
  Reader<heliflex::RunSummary, heliflex::RunSummaryPubSubType> summary_r_;
  Recordings recordings_;  // by the topic list's order
  fdds::WaitSet ws_;
  heliflex::RunConfig config_;
  std::string run_id_;
  std::optional<Recorder> rec_;
  std::optional<heliflex::RunSummary> summary_;
  bool ready_ = false;
  SteadyClock::time_point all_matched_since_{};  // every reader matched since (else epoch)
  bool warned_unmatched_ = false;                // the not-matched warning is given once
  SteadyClock::time_point config_time_{};
  double liveliness_s_ = 1.0;
  unsigned long long repeated_ = 0;  // samples of steps recorded already (first_time)
  long long n_steps_ = 0;
  unsigned long long rejected_ = 0;
  std::map<std::string, std::pair<heliflex::ServiceState, long long>> last_recorded_;
  SteadyClock::time_point last_line_{};
  Reader<heliflex::TrimPoint, heliflex::TrimPointPubSubType> trim_point_r_;
  Reader<heliflex::TrimEvaluation, heliflex::TrimEvaluationPubSubType> trim_eval_r_;
  Reader<heliflex::TrimResult, heliflex::TrimResultPubSubType> trim_result_r_;
  std::optional<CsvFile> trim_points_, trim_evals_;
};

}  // namespace

// monitor-<host>-<pid>, the host cut and cleaned to the allowed characters.
std::string default_monitor_name() {
  return default_observer_name("monitor");
}

int run_monitor(const CommonCli& cli, const MonitorOptions& o) {
  int rc = exit_code::kInternal;
  {
    Monitor m(cli, o.name, o.out_dir, o.wait_s, o.best_effort, o.rates, o.format);
    rc = m.run();
    arm_exit_watchdog(rc);  // the recording is flushed; DDS teardown must not hold it
  }
  return rc;
}

}  // namespace heliflex::dds
