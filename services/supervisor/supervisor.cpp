// The supervisor's logic (heliflex/supervisor.hpp): discovery, the run config, the trim and
// derivatives, the grant window, checkpoints and restarts, fault detection, the run report.
#include "heliflex/supervisor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <thread>

#include "heliflex/bo105_system.hpp"
#include "heliflex/build_id.hpp"
#include "heliflex/config_check.hpp"
#include "heliflex/dds/role_service.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/dds/trim_convert.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/report.hpp"
#include "heliflex/run_checkpoint.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/trim.hpp"
#include "heliflex/trim_report.hpp"

namespace heliflex::dds {
namespace {

std::string make_run_id() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t tt = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%dT%H%M%S", &tm);
  std::mt19937 rng(std::random_device{}());
  return std::string(buf) + "-" + std::to_string(getpid()) + "-" + std::to_string(rng() % 100000);
}

struct RunError {
  std::string service;
  long long step;
  std::string reason;
  int code;
  bool died = false;  // the service lost liveliness (its process is taken as dead)
};

class Supervisor {
 public:
  Supervisor(const CommonCli& cli, Scenario s, std::string out_dir, int monitors_required,
             const std::string& run_id, bool allow_mixed_builds, std::int64_t checkpoint_every,
             std::optional<ResumedRun> resume)
      : s_(std::move(s)),
        checkpoint_every_(checkpoint_every),
        resume_(std::move(resume)),
        out_dir_(std::move(out_dir)),
        monitors_required_(monitors_required),
        allow_mixed_builds_(allow_mixed_builds),
        node_(cli.dds, "heliflex-supervisor"),
        status_(node_, "supervisor"),
        peers_(node_),
        config_w_(node_, topic::kRunConfig, QosClass::kState),
        grant_w_(node_, topic::kStepGrant, QosClass::kGrant),
        summary_w_(node_, topic::kRunSummary, QosClass::kState),
        airframe_r_(node_, topic::kAirframeState, QosClass::kData, /*best_effort=*/true),
        trim_point_w_(node_, topic::kTrimPoint, QosClass::kTrim),
        trim_eval_r_(node_, topic::kTrimEvaluation, QosClass::kTrim),
        trim_result_w_(node_, topic::kTrimResult, QosClass::kState) {
    ws_.attach_condition(peers_.condition());
    ws_.attach_condition(airframe_r_.condition());
    ws_.attach_condition(trim_eval_r_.condition());
    for (const RoleInfo& r : kRoles) required_.push_back(r.name);
    report_.run_id = run_id_ = run_id.empty() ? make_run_id() : run_id;
    peers_.set_run(run_id_);
    if (out_dir_.empty()) out_dir_ = "out/" + run_id_;
    if (resume_) {
      first_step_ = resume_->step;
      if (resume_->trim) trim_ = resume_->trim;
    }
    if (resume_ || s_.restart_on_fault > 0)
      resume_w_.emplace(node_, topic::kResumeState, QosClass::kTrim);
    peers_.set_replaceable(s_.restart_on_fault > 0);
    // A trim this run makes: the services send their models before step 0 (RUN/trim.ckpt).
    saves_trim_ = saves_trim(s_, first_step_);
    from_saved_trim_ = resume_ && resume_->step == 0 && !s_.trim_from.empty();
    if (checkpoint_every_ > 0 || saves_trim_) {
      state_r_.emplace(node_, topic::kModelState, QosClass::kTrim);
      ws_.attach_condition(state_r_->condition());
    }
    if (checkpoint_every_ > 0) {
      writer_.emplace(out_dir_, s_, checkpoint_every_);
      if (trim_) writer_->set_trim(*trim_);  // a resumed run's, or a saved trim's
    }
    report_.scenario = s_.name;
    report_.mode = "distributed";
    if (s_.restart_on_fault > 0) {
      report_.extra["restart_on_fault"] = s_.restart_on_fault;
      report_.extra["restarts"] = nlohmann::json::array();
    }
    report_atmosphere(s_, report_.extra);
    status_.set_run(run_id_);
  }

  int run() {
    spdlog::info("run {}: scenario {}, {} steps of {} s, output {}", run_id_, s_.name, s_.n_steps,
                 s_.dt_s, out_dir_);
    std::optional<RunError> err = discover();
    if (!err) err = configure();
    if (!err) err = resume_ ? resume() : trim();
    if (!err) err = step();
    return finish(err);
  }

 private:
  // The supervisor's endpoints that matched fewer remote endpoints than the topic table
  // requires for this run (required_matches), e.g. "StepGrant writer 2 of 3"; "" when all did.
  std::string unmatched_endpoints() const {
    RunShape shape;
    shape.trim = s_.trim_type != "none";
    std::string out;
    const auto need = [&](const char* topic, Side side, int matched) {
      append_unmatched(out, endpoint_label(topic, side).c_str(), matched,
                       required_matches(topic, party::kSupervisor, side, shape));
    };
    need(topic::kStepGrant, Side::kWriter, grant_w_.matched());
    need(topic::kAirframeState, Side::kReader, airframe_r_.matched());
    need(topic::kTrimPoint, Side::kWriter, trim_point_w_.matched());
    need(topic::kTrimEvaluation, Side::kReader, trim_eval_r_.matched());
    need(topic::kTrimResult, Side::kWriter, trim_result_w_.matched());
    return out;
  }
  // The services that take ResumeState (all three), and whether they all matched.
  static int resume_required() {
    RunShape shape;
    shape.resume = true;
    return required_matches(topic::kResumeState, party::kSupervisor, Side::kWriter, shape);
  }
  bool resume_matched() const { return resume_w_->matched() >= resume_required(); }

  // Status of services and observers; notes the step at which each observer was first seen
  // (observers are never forgotten, so a new one shows as a longer list).
  void poll_peers() {
    peers_.poll();
    if (peers_.observers().size() == observer_joined_.size()) return;
    for (const auto& [name, p] : peers_.observers())
      observer_joined_.try_emplace(name, completed_ + 1);
  }

  void wait_once(int ms = 50) {
    fdds::ConditionSeq active;
    ws_.wait(active, eprosima::fastrtps::Duration_t(0, static_cast<unsigned>(ms) * 1'000'000u));
  }

  std::optional<RunError> check_peers(bool running) {
    for (const auto& name : required_) {
      const PeerInfo* p = peers_.find(name);
      if (!p) continue;
      if (!p->duplicate_instance.empty()) {
        return RunError{name, completed_ + 1,
                        "duplicate service '" + name + "': instances " + p->instance + " and " +
                            p->duplicate_instance,
                        exit_code::kPeerFault};
      }
      if (p->run_id == run_id_ && p->state == heliflex::SERVICE_ERROR) {
        // The flight's own end (EnvelopeError in the service) is the event itself.
        if (p->message.rfind(kEnvelopePrefix, 0) == 0)
          return RunError{name, completed_ + 1, p->message, exit_code::kEnvelope};
        return RunError{name, completed_ + 1, "service reported an error: " + p->message,
                        p->message.find("aborted") == std::string::npos ? exit_code::kPeerFault
                                                                        : exit_code::kAborted};
      }
      if (running || configured_) {
        const double silence = peers_.silence_s(name, SteadyClock::now());
        if (silence > s_.deadlines.liveliness_s) {
          return RunError{name, completed_ + 1,
                          "lost liveliness: no heartbeat for " + std::to_string(silence) + " s",
                          exit_code::kPeerFault, true};
        }
      }
    }
    return std::nullopt;
  }

  std::optional<RunError> discover() {
    const auto start = SteadyClock::now();
    while (true) {
      wait_once();
      poll_peers();
      if (g_stop_requested)
        return RunError{"supervisor", -1, "stopped by signal", exit_code::kSignal};
      if (auto e = check_peers(false)) return e;
      std::string missing;
      for (const auto& name : required_)
        if (!peers_.find(name)) missing += (missing.empty() ? "" : ", ") + name;
      const int observers = peers_.observers_in(kObserverPresentS);
      if (observers < monitors_required_)
        missing += fmt::format("{}{} of {} monitors (run.require_monitors)",
                               missing.empty() ? "" : ", ", observers, monitors_required_);
      if (missing.empty()) {
        // Wait a little longer so that a duplicate that starts at the same time is seen.
        if (seconds_since(start) > 0.3 || discovered_once_) break;
        discovered_once_ = true;
        continue;
      }
      if (seconds_since(start) > s_.deadlines.discovery_s) {
        return RunError{missing, -1,
                        "missing service(s) after " + std::to_string(s_.deadlines.discovery_s) +
                            " s of discovery: " + missing,
                        exit_code::kPeerFault};
      }
    }
    spdlog::info("discovered all services in {:.3f} s", seconds_since(start));
    return check_builds();
  }

  // Every service of the run must be this supervisor's build (bit-identical results across
  // hosts rest on it), unless --allow-mixed-builds; an observer of another build is named only.
  std::optional<RunError> check_builds() {
    const std::string mine = build_id();
    for (const auto& name : required_) {
      const PeerInfo* p = peers_.find(name);
      if (!p || p->build_id == mine) continue;
      const std::string what = "service " + name + " is build '" + p->build_id +
                               "', this supervisor build '" + mine + "'";
      if (!allow_mixed_builds_)
        return RunError{name, -1,
                        what + ": start every service from one build (or --allow-mixed-builds)",
                        exit_code::kPeerFault};
      spdlog::warn("{} (--allow-mixed-builds: results may differ from a run of one build)", what);
    }
    for (const auto& [name, p] : peers_.observers())
      if (p.build_id != mine)
        spdlog::warn("observer {} is build '{}', this supervisor build '{}'", name, p.build_id,
                     mine);
    return std::nullopt;
  }

  std::optional<RunError> configure() {
    heliflex::RunConfig& c = config_;
    c.run_id(run_id_);
    c.scenario_name(s_.name);
    c.scenario_yaml(s_.yaml_text);
    c.dt(s_.dt_s);
    c.n_steps(s_.n_steps);
    c.t0(0.0);
    c.monitors_required(monitors_required_);
    c.build_id(build_id());
    c.checkpoint_every_steps(checkpoint_every_);
    c.first_step(first_step_);
    c.restart_on_fault(s_.restart_on_fault);
    c.restarts(0);
    c.join_service("");
    c.restart_step(-1);
    config_w_.write(c);
    config_written_ = true;
    const auto start = SteadyClock::now();
    while (true) {
      wait_once();
      poll_peers();
      if (g_stop_requested)
        return RunError{"supervisor", -1, "stopped by signal", exit_code::kSignal};
      if (auto e = check_peers(false)) {
        if (e->reason.find("service reported an error") == 0) e->code = exit_code::kConfig;
        return e;
      }
      // not_ready names the services; detail adds what each says it waits for.
      std::string not_ready, detail;
      for (const auto& name : required_) {
        const PeerInfo* p = peers_.find(name);
        if (!p || p->run_id != run_id_ || p->state != heliflex::SERVICE_READY) {
          not_ready += (not_ready.empty() ? "" : ", ") + name;
          detail += (detail.empty() ? "" : ", ") + name +
                    (p && !p->message.empty() ? " (" + p->message + ")" : "");
        }
      }
      // The observers the run waits for: monitors that have the config and every reader
      // matched (state READY). Any others come and go as they like.
      if (const int ready =
              peers_.observers_in(kObserverPresentS, run_id_, heliflex::SERVICE_READY);
          ready < monitors_required_) {
        const std::string m = fmt::format("{} of {} monitors ready (run.require_monitors)", ready,
                                          monitors_required_);
        not_ready += (not_ready.empty() ? "" : ", ") + m;
        detail += (detail.empty() ? "" : ", ") + m;
      }
      // The supervisor's own endpoints, by the topic table (required_matches).
      const std::string unmatched = unmatched_endpoints();
      if (not_ready.empty() && unmatched.empty()) break;
      if (seconds_since(start) > s_.deadlines.configure_s) {
        return RunError{
            not_ready.empty() ? "supervisor" : not_ready, -1,
            "not ready within " + std::to_string(s_.deadlines.configure_s) + " s: " +
                (not_ready.empty() ? "supervisor endpoints not matched: " + unmatched : detail),
            exit_code::kPeerFault};
      }
    }
    configured_ = true;
    spdlog::info("all services ready in {:.3f} s", seconds_since(start));
    return std::nullopt;
  }

  // A fault during the trim: ends the trim and the run.
  struct TrimAbort {
    RunError error;
  };

  // One held evaluation over DDS: TrimPoint eval_id out, the rotor's and the airframe's
  // TrimEvaluation back (the airframe answers after the rotor's answer reached it). Bounded by
  // deadlines.trim_evaluation_s; faults of the services end it as during the run.
  HeldEvaluation evaluate_held(const TrimPointSpec& p) {
    ++eval_id_;
    heliflex::TrimPoint msg;
    to_idl(p, run_id_, eval_id_, msg);
    trim_point_w_.write(msg);
    const auto start = SteadyClock::now();
    std::optional<RotorHeld> rotor;
    std::optional<AirframeHeld> airframe;
    heliflex::TrimEvaluation e;
    while (!rotor || !airframe) {
      wait_once();
      poll_peers();
      while (trim_eval_r_.take(e)) {
        if (e.run_id() != run_id_ || e.eval_id() != eval_id_) continue;
        if (!all_finite(e))
          throw TrimAbort{RunError{e.service(), 0,
                                   fmt::format("trim evaluation {}: non-finite answer", eval_id_),
                                   exit_code::kPeerFault}};
        if (e.service() == "rotor") rotor = rotor_held_from_idl(e);
        if (e.service() == "airframe") airframe = airframe_held_from_idl(e);
      }
      if (g_stop_requested)
        throw TrimAbort{RunError{"supervisor", 0, "stopped by signal", exit_code::kSignal}};
      if (auto err = check_peers(false)) throw TrimAbort{*err};
      if (seconds_since(start) > s_.deadlines.trim_evaluation_s) {
        const std::string who = rotor ? "airframe" : "rotor";
        throw TrimAbort{
            RunError{who, 0,
                     fmt::format("trim evaluation {}: no answer from {} within {} s (deadlines."
                                 "trim_evaluation_s)",
                                 eval_id_, who, s_.deadlines.trim_evaluation_s),
                     exit_code::kPeerFault}};
      }
    }
    if (!rotor->periodic)
      spdlog::warn("trim evaluation {}: rotor not 1P-periodic after {} revolutions", eval_id_,
                   rotor->revolutions);
    return {*rotor, *airframe, eval_id_};
  }

  class DdsTrimEvaluator final : public TrimEvaluator {
   public:
    explicit DdsTrimEvaluator(Supervisor& s) : s_(s) {}
    HeldEvaluation evaluate(const TrimPointSpec& p) override { return s_.evaluate_held(p); }

   private:
    Supervisor& s_;
  };

  // Free-flight trim, derivatives when asked, coordinated over DDS with the same solver and the
  // same sequence of evaluations as heliflex-sim (trim_for_flight); then the TrimResult, from
  // which every service flies.
  std::optional<RunError> trim() {
    if (s_.trim_type == "none") return std::nullopt;
    const auto start = SteadyClock::now();
    spdlog::info("trim: {}, evaluations by the rotor and airframe services", s_.trim_type);
    DdsTrimEvaluator ev(*this);
    TrimRun run;
    try {
      run = trim_for_flight(s_, ev, trim_options(s_));
    } catch (const TrimAbort& a) {
      return a.error;
    } catch (const ConfigError& e) {
      return RunError{"supervisor", 0, std::string("trim: ") + e.what(), exit_code::kConfig};
    }
    const TrimSolution& t = run.trim;
    report_trim(s_, run, report_.extra);
    if (t.converged) {
      trim_ = t;
      if (writer_) writer_->set_trim(t);
    }
    heliflex::TrimResult r;
    to_idl(t, run_id_, r);
    trim_result_w_.write(r);
    if (!t.converged)
      return RunError{"supervisor", 0,
                      fmt::format("trim did not converge in {} iterations (|r| = {:.3e}; best "
                                  "iterate in report.trim)",
                                  t.iterations, t.residual_norm),
                      exit_code::kInternal};
    // No wait for acknowledgements (a stopped monitor must not hold the run): a service takes
    // grants only after it has the result (it stays in its trim phase until then), and a
    // service that never gets it is caught by the step deadline.
    spdlog::info("trim done in {:.3f} s ({} evaluations)", seconds_since(start), eval_id_);
    return std::nullopt;
  }

  // A run resumed from a checkpoint (--resume): the trim it continues from goes out as the
  // TrimResult (no evaluations: every service turns to the flight from it, as after a trim),
  // and each service's part of the checkpoint as a ResumeState, once the three readers match.
  std::optional<RunError> resume() {
    if (from_saved_trim_)
      report_.extra["trim"] = saved_trim_json(s_, *resume_);
    else
      report_.extra["resumed_from"] = {{"checkpoint", resume_->checkpoint},
                                       {"step", first_step_},
                                       {"t_s", static_cast<double>(first_step_) * s_.dt_s}};
    if (s_.trim_type != "none") {
      heliflex::TrimResult r;
      to_idl(*trim_, run_id_, r);
      trim_result_w_.write(r);
    }
    if (auto e = wait_until(
            first_step_, false, [&] { return resume_matched(); },
            [&] {
              return RunError{
                  "supervisor", first_step_,
                  fmt::format("ResumeState writer matched {} of {} services within {} "
                              "s (deadlines.configure_s)",
                              resume_w_->matched(), resume_required(), s_.deadlines.configure_s),
                  exit_code::kPeerFault};
            }))
      return e;
    send_parts(first_step_, resume_->parts);
    completed_ = af_last_ = first_step_ - 1;
    if (s_.restart_on_fault > 0) last_parts_ = {first_step_, resume_->parts};
    if (from_saved_trim_)
      spdlog::info("flying from the saved trim {} (no trim is run)", resume_->checkpoint);
    else
      spdlog::info("resuming at step {} from {}", first_step_, resume_->checkpoint);
    return std::nullopt;
  }

  // Waits until done(), at most deadlines.configure_s, looking after the peers (checked as
  // stepping if `running`) and taking model states meanwhile; a peer's fault, a signal (both at
  // `step`), or timeout() past the deadline.
  template <class Done, class Timeout>
  std::optional<RunError> wait_until(std::int64_t step, bool running, Done&& done,
                                     Timeout&& timeout) {
    const auto start = SteadyClock::now();
    while (!done()) {
      wait_once(20);
      poll_peers();
      take_model_states();
      if (g_stop_requested)
        return RunError{"supervisor", step, "stopped by signal", exit_code::kSignal};
      if (auto e = check_peers(running)) return e;
      if (seconds_since(start) > s_.deadlines.configure_s) return timeout();
    }
    return std::nullopt;
  }

  // Each service's part of the checkpoint of step k, on heliflex/ResumeState.
  void send_parts(std::int64_t k, const CheckpointParts& parts) {
    for (const RoleInfo& r : kRoles) {
      const std::string& bytes = parts.*r.part;
      heliflex::ModelState m;
      m.run_id(run_id_);
      m.service(r.name);
      m.step(k);
      m.state().assign(bytes.begin(), bytes.end());
      resume_w_->write(m);
    }
  }

  // The RunConfig again (run.restart_on_fault): who may join now ("-": nobody, the run is under
  // way; a service's name: its replacement) and the step the run rolls back to.
  void publish_config(const std::string& join, std::int64_t restart_step) {
    config_.restarts(restarts_);
    config_.join_service(join);
    config_.restart_step(restart_step);
    config_w_.write(config_);
  }

  // A service died (run.restart_on_fault, docs/DESIGN.md §7 "Restart after a fault"): its
  // replacement (started by deploy/run.sh, or by whatever started it) joins at the last
  // checkpoint, every service rolls back to that checkpoint, and the run goes on from its step.
  // Each wait is bounded by deadlines.configure_s; the fault is returned when there is nothing
  // to restart from or the replacement does not come.
  std::optional<RunError> restart(RunError fault) {
    if (!last_parts_) {
      fault.reason +=
          " (no checkpoint yet to restart from: run.restart_on_fault restarts from "
          "the last one)";
      return fault;
    }
    const std::int64_t k = last_parts_->first;
    const auto detected = SteadyClock::now();
    ++restarts_;
    spdlog::warn(
        "{} at step {}: {}; restart {} of {}: waiting for a new {} to join at the "
        "checkpoint of step {}",
        fault.service, fault.step, fault.reason, restarts_, s_.restart_on_fault, fault.service, k);
    peers_.forget(fault.service);
    publish_config(fault.service, k);
    auto restart_wait = [&](const char* what, auto&& done) {
      return wait_until(fault.step, true, done, [&] {
        return RunError{fault.service, fault.step,
                        fault.reason + fmt::format("; restart {}: {} within {} s "
                                                   "(deadlines.configure_s)",
                                                   restarts_, what, s_.deadlines.configure_s),
                        exit_code::kPeerFault};
      });
    };
    if (auto e = restart_wait("no new process joined", [&] {
          const PeerInfo* p = peers_.find(fault.service);
          return p && p->run_id == run_id_ && p->state == heliflex::SERVICE_READY &&
                 resume_matched();
        }))
      return e;
    send_parts(k, last_parts_->second);
    if (auto e = restart_wait("not every service rolled back", [&] {
          for (const auto& name : required_) {
            const PeerInfo* p = peers_.find(name);
            if (!p || p->restarts != restarts_) return false;
          }
          return true;
        }))
      return e;
    // Airframe states of the steps before the fault are not progress any more.
    while (airframe_r_.take(airframe_msg_)) {
    }
    completed_ = af_last_ = k - 1;
    parts_.clear();  // parts of a later checkpoint that had not all arrived
    publish_config("-", -1);
    const double rejoin_s = seconds_since(detected);
    // lost_s (from the last step completed before the fault until the run has completed it
    // again) is filled in by step() once the run is back there.
    report_.extra["restarts"].push_back({{"service", fault.service},
                                         {"step", fault.step},
                                         {"reason", fault.reason},
                                         {"rolled_back_to", k},
                                         {"steps_repeated", fault.step - k},
                                         {"rejoin_s", rejoin_s},
                                         {"lost_s", nullptr}});
    spdlog::info(
        "restart {}: every service is back at step {} ({:.3f} s after the fault was "
        "detected); going on",
        restarts_, k, rejoin_s);
    return std::nullopt;
  }

  void grant(std::int64_t until, heliflex::RunCommand cmd) {
    heliflex::StepGrant g;
    g.run_id(run_id_);
    g.grant_until(until);
    g.t(static_cast<double>(until) * s_.dt_s);
    g.dt(s_.dt_s);
    g.command(cmd);
    g.wall_elapsed_s(start_ == SteadyClock::time_point{} ? 0.0 : seconds_since(start_));
    grant_w_.write(g);
    last_grant_sent_ = SteadyClock::now();
  }

  // Checkpoints (docs/DESIGN.md §7): each service's part of step k arrives as a ModelState; with
  // all three the file is written, as heliflex-sim writes it, and the index updated.
  void take_model_states() {
    if (!state_r_) return;
    while (state_r_->take(state_msg_)) {
      const std::int64_t k = state_msg_.step();
      if (state_msg_.run_id() != run_id_ || k < 0 || k >= s_.n_steps ||
          (k == 0 ? !saves_trim_ : checkpoint_every_ == 0 || k % checkpoint_every_ != 0)) {
        ++rejected_states_;
        continue;
      }
      CheckpointParts& p = parts_[state_msg_.step()];
      const RoleInfo* role = find_role(state_msg_.service().to_string());
      if (!role) {
        ++rejected_states_;
        continue;
      }
      (p.*role->part).assign(state_msg_.state().begin(), state_msg_.state().end());
    }
    for (auto it = parts_.begin(); it != parts_.end();) {
      const CheckpointParts& p = it->second;
      bool complete = true;
      for (const RoleInfo& r : kRoles) complete = complete && !(p.*r.part).empty();
      if (!complete) {
        ++it;
        continue;
      }
      if (it->first == 0) {  // RUN/trim.ckpt, as heliflex-sim writes it (once, before step 0)
        if (trim_ && written_upto_ < 0) {
          write_run_checkpoint(trim_checkpoint_path(out_dir_), s_, &*trim_, 0, it->second);
          report_.extra["trim"]["file"] = "trim.ckpt";
          if (s_.restart_on_fault > 0) last_parts_ = {0, it->second};
          written_upto_ = 0;
        }
      } else if (it->first > written_upto_) {  // after a rollback, steps written come again
        written_upto_ = it->first;
        if (s_.restart_on_fault > 0) last_parts_ = {it->first, it->second};
        writer_->submit(it->first, std::move(it->second));  // written on the writer's thread
      }
      it = parts_.erase(it);
    }
  }

  // Step k is complete when airframe state k+1 arrives: it needs rotor loads(k), which need
  // controls(k). Reading only this topic keeps the supervisor off the other two. The reader is
  // best effort (the step's path): a state lost on the way is made up by the airframe's status
  // heartbeat, which carries its last completed step.
  void drain() {
    while (airframe_r_.take(airframe_msg_))
      if (airframe_msg_.run_id() == run_id_)
        af_last_ = std::max(af_last_, airframe_msg_.step() - 1);
    if (const PeerInfo* a = peers_.find("airframe"); a && a->run_id == run_id_)
      af_last_ = std::max<std::int64_t>(af_last_, a->step);
  }

  // The first service in the step order whose reported step is behind k (the heartbeat carries
  // each service's last completed step; after step_s without progress it is current).
  std::string culprit(std::int64_t k) const {
    for (const RoleInfo& r : kRoles) {
      const PeerInfo* p = peers_.find(r.name);
      if (!p || p->step < k) return r.name;
    }
    return "airframe";
  }

  // The service that spends most model time per step (its heartbeat's step_compute_us), with
  // the figures of all three: who makes a paced run fall behind.
  std::pair<std::string, std::string> slowest() const {
    std::string who = "rotor", all;
    double most = -1;
    for (const RoleInfo& r : kRoles) {
      const char* name = r.name;
      const PeerInfo* p = peers_.find(name);
      const double us = p ? p->step_compute_us : 0.0;
      all += fmt::format("{}{} {:.0f} us", all.empty() ? "" : ", ", name, us);
      if (us > most) {
        most = us;
        who = name;
      }
    }
    return {who, "model time per step: " + all};
  }

  // As fast as possible: steps are granted up to `window` ahead of the last completed one, in
  // chunks. Paced (real_time, factor): the grant runs the window ahead as well, and the
  // controls service releases each step at its wall-clock slot (slot k = [k, k + 1) dt /
  // factor from start_, which every grant carries as wall_elapsed_s), so that no step waits
  // for the supervisor. A step is late when it completes after its slot's end; behind, the
  // run catches up.
  std::optional<RunError> step() {
    const std::int64_t n = s_.n_steps;
    const double factor = s_.pacing.real_time_factor;
    const bool paced = s_.pacing.mode != PacingMode::kAsFastAsPossible;
    const double slot_s = s_.dt_s / factor;
    // Slot k begins at k slot_s after start_ (s).
    const std::int64_t first = first_step_;
    auto slot_begin_s = [slot_s, first](std::int64_t k) {
      return static_cast<double>(k - first) * slot_s;
    };
    const int window = s_.window_steps;
    std::vector<SteadyClock::time_point> release(static_cast<std::size_t>(n));
    report_.step_latency_us.reserve(static_cast<std::size_t>(n));
    if (paced) report_.lateness_ms.reserve(static_cast<std::size_t>(n));
    if (paced) report_.late.reserve(1024);
    status_.set_state(heliflex::SERVICE_RUNNING);
    start_ = SteadyClock::now();
    if (s_.restart_on_fault > 0) publish_config("-", -1);  // under way: nobody joins now
    auto last_progress = start_;
    auto last_done_time = start_;
    std::int64_t granted = first - 1;
    bool granted_any = false;
    while (completed_ < n - 1) {
      const std::int64_t target = std::min<std::int64_t>(n - 1, completed_ + window);
      // Grants go out in chunks of half a window: the controls service then publishes a burst
      // that its readers take in one wake-up, instead of one wake-up per step.
      const bool chunk_due =
          target >= n - 1 || target - granted >= std::max(1, window / 2) || !granted_any;
      if (target > granted && chunk_due) {
        const auto now = SteadyClock::now();
        for (std::int64_t k = granted + 1; k <= target; ++k)
          release[static_cast<std::size_t>(k)] =
              paced ? std::max(now, start_ + std::chrono::duration_cast<SteadyClock::duration>(
                                                 std::chrono::duration<double>(slot_begin_s(k))))
                    : now;
        granted = target;
        granted_any = true;
        grant(granted, heliflex::CMD_RUN);
      } else if (seconds_since(last_grant_sent_) > 0.2) {
        grant(granted, heliflex::CMD_RUN);  // periodic resend: late joiners, lost samples
      }
      wait_once(50);
      drain();
      take_model_states();
      poll_peers();
      const std::int64_t done = af_last_;
      if (done > completed_) {
        const auto now = SteadyClock::now();
        for (std::int64_t k = completed_ + 1; k <= done; ++k) {
          const auto from = std::max(last_done_time, release[static_cast<std::size_t>(k)]);
          report_.step_latency_us.push_back(
              std::chrono::duration<double, std::micro>(now - from).count());
          last_done_time = now;
          if (paced) {
            const double late_s = seconds_since(start_) - slot_begin_s(k + 1);
            report_.lateness_ms.push_back(late_s * 1e3);
            if (late_s > 0)
              report_.late.push_back({k, static_cast<double>(k) * s_.dt_s, late_s * 1e3});
          }
        }
        completed_ = done;
        if (catch_up_ && completed_ >= catch_up_->first - 1) {  // back where the fault was
          report_.extra["restarts"].back()["lost_s"] =
              std::chrono::duration<double>(now - catch_up_->second).count();
          catch_up_.reset();
        }
        status_.set_step(completed_, static_cast<double>(completed_) * s_.dt_s);
        if (paced) status_.set_lag(report_.lateness_ms.back());
        last_progress = now;
      }
      if (g_stop_requested) {
        return RunError{"supervisor", completed_ + 1, "stopped by signal", exit_code::kSignal};
      }
      if (auto e = check_peers(true)) {
        if (!e->died || restarts_ >= s_.restart_on_fault) return e;
        const auto before = last_progress;
        if (auto e2 = restart(*e)) return e2;
        catch_up_ = {e->step, before};
        // Every service is back at the checkpoint's step: its steps are released now again.
        const auto now = SteadyClock::now();
        for (std::int64_t k = completed_ + 1; k <= granted; ++k)
          release[static_cast<std::size_t>(k)] = now;
        last_progress = last_done_time = now;
        continue;
      }
      if (granted > completed_ && seconds_since(last_progress) > s_.deadlines.step_s) {
        const std::string who = culprit(completed_ + 1);
        return RunError{who, completed_ + 1,
                        "no progress for " + std::to_string(s_.deadlines.step_s) +
                            " s: waiting for " + who + " output of step " +
                            std::to_string(completed_ + 1),
                        exit_code::kPeerFault};
      }
      if (paced && s_.pacing.max_lag_s > 0) {
        // How far the next step is behind the end of its slot (it may not be done yet).
        const double lag_s = seconds_since(start_) - slot_begin_s(completed_ + 2);
        if (lag_s > s_.pacing.max_lag_s) {
          const auto [who, figures] = slowest();
          return RunError{who, completed_ + 1,
                          fmt::format("fell {:.3f} s behind real time (run.max_lag_s {} s) at "
                                      "step {}; slowest {}, {}",
                                      lag_s, s_.pacing.max_lag_s, completed_ + 1, who, figures),
                          exit_code::kPeerFault};
        }
      }
    }
    report_.wall_s = seconds_since(start_);
    return std::nullopt;
  }

  int finish(const std::optional<RunError>& err) {
    if (start_ != SteadyClock::time_point{} && report_.wall_s == 0)
      report_.wall_s = seconds_since(start_);
    report_.steps = completed_ + 1 - first_step_;  // steps run (from the first)
    report_.sim_time_s = static_cast<double>(report_.steps) * s_.dt_s;
    if (err) {
      report_.status = "error";
      report_.error_service = err->service;
      report_.error_step = err->step;
      report_.error_reason = err->reason;
      spdlog::error("run {} failed at step {}: {}: {}", run_id_, err->step, err->service,
                    err->reason);
      grant(completed_, heliflex::CMD_ABORT);
      status_.set_state(heliflex::SERVICE_ERROR, err->service + ": " + err->reason);
    } else {
      grant(completed_, heliflex::CMD_STOP);
      status_.set_state(heliflex::SERVICE_DONE);
    }
    // The summary goes out with the final command, so that the services' and the observers'
    // last steps overlap. Both must arrive before this process (and its writers) is gone: a
    // lost last grant left a service waiting until it called the supervisor lost (seen once
    // in CI, controls exit 3 after a good run), a lost summary leaves a monitor without
    // run_summary.csv. Each peer's final state (DONE or ERROR) is its acknowledgement; the
    // command is sent again every 100 ms until then. A peer silent for longer than `live_s`
    // (dead or hung) is not waited for, so a fault ends the run within 2 s of it
    // (docs/DESIGN.md §3). A service that has not taken the run config yet is waited for once the
    // config is out: it still has to refuse it or to take the abort.
    heliflex::RunSummary sum;
    sum.run_id(run_id_);
    sum.status(report_.status);
    sum.error_service(report_.error_service);
    sum.error_step(report_.error_step);
    sum.reason(report_.error_reason);
    sum.steps(report_.steps);
    sum.sim_time_s(report_.sim_time_s);
    sum.wall_s(report_.wall_s);
    summary_w_.write(sum);
    const double live_s = err ? 0.5 : s_.deadlines.liveliness_s;
    const heliflex::RunCommand cmd = err ? heliflex::CMD_ABORT : heliflex::CMD_STOP;
    auto done_with_run = [this](const PeerInfo& p) {
      return p.run_id == run_id_ &&
             (p.state == heliflex::SERVICE_DONE || p.state == heliflex::SERVICE_ERROR);
    };
    // Ok: a service flushes its last samples to the monitors (at most 2 s) before its DONE.
    const auto until = SteadyClock::now() + std::chrono::milliseconds(err ? 800 : 3000);
    std::string waiting_for;
    while (true) {
      wait_once(20);
      poll_peers();
      take_model_states();
      waiting_for.clear();
      for (const auto& name : required_) {
        const PeerInfo* p = peers_.find(name);
        if (p && (p->run_id == run_id_ || config_written_) && !done_with_run(*p) &&
            p->alive(live_s))
          waiting_for += (waiting_for.empty() ? "" : ", ") + name;
      }
      // An observer is waited for while it counts as present (kObserverPresentS; after a
      // fault 0.5 s, as the services): a monitor that still records the last batches on a
      // loaded machine may be a few heartbeats late (seen: reported READY at step 3902 of 3999
      // with six monitors and a build beside, when this was 0.5 s for a good run too).
      for (const auto& [name, p] : peers_.observers())
        if (p.run_id == run_id_ && !done_with_run(p) && p.alive(err ? 0.5 : kObserverPresentS))
          waiting_for += (waiting_for.empty() ? "" : ", ") + name;
      if (waiting_for.empty() || SteadyClock::now() > until) break;
      if (seconds_since(last_grant_sent_) > 0.1) grant(completed_, cmd);
    }
    if (!waiting_for.empty())
      spdlog::warn("no final state from {} after the {} command", waiting_for,
                   err ? "abort" : "stop");
    for (const auto& [name, p] : peers_.peers()) {
      report_.services.push_back({name, p.instance, state_name(p.state), p.message, p.build_id,
                                  p.rejected_samples, p.repaired_inputs});
    }
    // Every observer seen (one that never had the config is listed too: it was there).
    for (const auto& [name, p] : peers_.observers()) {
      const auto it = observer_joined_.find(name);
      report_.observers.push_back({name, state_name(p.state), p.message, p.build_id,
                                   p.rejected_samples,
                                   it == observer_joined_.end() ? -1 : it->second, p.step});
    }
    if (peers_.stale_samples() > 0)
      spdlog::warn("ignored {} status samples of processes serving other runs",
                   peers_.stale_samples());
    if (writer_) {
      try {
        report_.extra["checkpoints"] = writer_->finish();
      } catch (const std::exception& e) {
        spdlog::error("checkpoint: {}", e.what());
        report_.extra["checkpoints"] = {{"error", e.what()}};
      }
      if (!parts_.empty())
        spdlog::warn("{} checkpoints incomplete at the end (not every service's part arrived)",
                     parts_.size());
      if (rejected_states_ > 0)
        spdlog::warn("refused {} ModelState samples (another run, step or service)",
                     rejected_states_);
    }
    write_report(report_, out_dir_);
    const auto lat = latency_stats(report_.step_latency_us);
    if (configured_) spdlog::info("{} (last heartbeats)", slowest().second);
    spdlog::info(
        "run {} {}: {} steps, {:.3f} s simulated in {:.3f} s wall (CTR {:.4f}), step "
        "latency median {:.1f} us p99 {:.1f} us",
        run_id_, report_.status, report_.steps, report_.sim_time_s, report_.wall_s,
        report_.sim_time_s > 0 ? report_.wall_s / report_.sim_time_s : 0.0, lat.median_us,
        lat.p99_us);
    return err ? err->code : exit_code::kOk;
  }

  Scenario s_;
  std::int64_t checkpoint_every_ = 0;  // steps between checkpoints, 0: none
  std::optional<ResumedRun> resume_;   // --resume: the checkpoint's run, parts and step
  std::string out_dir_;
  int monitors_required_;
  bool allow_mixed_builds_;
  Node node_;
  StatusPublisher status_;
  PeerTracker peers_;
  Writer<heliflex::RunConfig, heliflex::RunConfigPubSubType> config_w_;
  Writer<heliflex::StepGrant, heliflex::StepGrantPubSubType> grant_w_;
  Writer<heliflex::RunSummary, heliflex::RunSummaryPubSubType> summary_w_;
  Reader<heliflex::AirframeState, heliflex::AirframeStatePubSubType> airframe_r_;
  Writer<heliflex::TrimPoint, heliflex::TrimPointPubSubType> trim_point_w_;
  Reader<heliflex::TrimEvaluation, heliflex::TrimEvaluationPubSubType> trim_eval_r_;
  Writer<heliflex::TrimResult, heliflex::TrimResultPubSubType> trim_result_w_;
  std::optional<Reader<heliflex::ModelState, heliflex::ModelStatePubSubType>> state_r_;
  std::optional<Writer<heliflex::ModelState, heliflex::ModelStatePubSubType>> resume_w_;
  std::int64_t first_step_ = 0;
  heliflex::ModelState state_msg_;
  std::map<std::int64_t, CheckpointParts> parts_;  // step -> the parts arrived so far
  std::optional<CheckpointWriterThread> writer_;
  std::int64_t written_upto_ = -1;  // the last checkpoint step handed to the writer (0: trim)
  bool saves_trim_ = false;         // this run trims: RUN/trim.ckpt from the services' parts
  bool from_saved_trim_ = false;    // trim.from: flown from a saved trim (resume_ holds it)
  // run.restart_on_fault: the last complete checkpoint's step and parts (what a restart rolls
  // back to), the restarts so far, and the RunConfig as published.
  std::optional<std::pair<std::int64_t, CheckpointParts>> last_parts_;
  int restarts_ = 0;
  // After a restart: the step the fault was detected at and the last progress before it.
  std::optional<std::pair<std::int64_t, SteadyClock::time_point>> catch_up_;
  heliflex::RunConfig config_;
  std::optional<TrimSolution> trim_;  // converged: what the flight continues from
  unsigned long long rejected_states_ = 0;
  fdds::WaitSet ws_;
  long long eval_id_ = 0;
  std::vector<std::string> required_;
  std::string run_id_;
  RunReport report_;
  bool discovered_once_ = false, configured_ = false;
  bool config_written_ = false;  // the RunConfig is out: every live service must answer it
  std::int64_t completed_ = -1, af_last_ = -1;
  std::map<std::string, long long> observer_joined_;  // observer name -> step when first seen
  SteadyClock::time_point start_{}, last_grant_sent_{};
  heliflex::AirframeState airframe_msg_;
};

}  // namespace

int run_supervisor(const CommonCli& cli, SupervisorRun run) {
  int rc = exit_code::kInternal;
  {
    Supervisor sup(cli, std::move(run.scenario), run.out_dir, run.monitors_required, run.run_id,
                   run.allow_mixed_builds, run.checkpoint_every, std::move(run.resume));
    rc = sup.run();
    arm_exit_watchdog(rc);  // the report is written; DDS teardown must not hold the process
  }
  return rc;
}

}  // namespace heliflex::dds
