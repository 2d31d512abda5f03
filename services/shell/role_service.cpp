#include "heliflex/dds/role_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <exception>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <string_view>

#include "heliflex/build_id.hpp"
#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/models.hpp"
#include "heliflex/pilot_controls.hpp"
#include "heliflex/run_checkpoint.hpp"
#include "heliflex/trim.hpp"

namespace heliflex::dds {

const char* role_name(Role r) {
  switch (r) {
    case Role::kRotor:
      return "rotor";
    case Role::kAirframe:
      return "airframe";
    case Role::kControls:
      return "controls";
  }
  return "?";
}

namespace {

unsigned role_party(Role r) {
  switch (r) {
    case Role::kRotor:
      return party::kRotor;
    case Role::kAirframe:
      return party::kAirframe;
    case Role::kControls:
      return party::kControls;
  }
  return 0;
}

// Samples of one input topic, indexed by step (the window is at most 64 steps).
template <class S>
class StepRing {
 public:
  // repaired: the sample came through a re-request (a late original of it is expected).
  void put(const S& s, bool repaired = false) {
    const std::size_t i = static_cast<std::size_t>(s.step) % ring_.size();
    ring_[i] = s;
    repaired_[i] = repaired;
  }
  const S* get(std::int64_t step) const {
    const auto& slot = ring_[static_cast<std::size_t>(step) % ring_.size()];
    return slot.step == step ? &slot : nullptr;
  }
  bool repaired(std::int64_t step) const {
    return get(step) && repaired_[static_cast<std::size_t>(step) % ring_.size()];
  }
  void clear() {
    for (auto& s : ring_) s.step = -1;
  }

 private:
  std::array<S, 512> ring_{};
  std::array<bool, 512> repaired_{};
};

// A step input (ControlInputs, AirframeState, RotorLoads) as its consumer sees it: the
// best-effort reader on the step's path, the reliable repair twin that answers re-requests, the
// samples by step, and what gap detection and re-requests need.
template <class S, class Msg, class PST>
struct InputPort {
  using Sample = S;
  InputPort(Node& n, const char* t, const char* repair_topic)
      : topic(t),
        reader(n, t, QosClass::kData, /*best_effort=*/true),
        repair(n, repair_topic, QosClass::kRepair) {
    ring.clear();
  }
  const char* topic;
  Reader<Msg, PST> reader;
  Reader<Msg, PST> repair;
  StepRing<S> ring;
  Msg msg;
  std::int64_t latest = -1;          // highest step seen on the best-effort path (this run)
  std::int64_t requested_step = -1;  // last step re-requested, and when
  SteadyClock::time_point requested_at{};
  std::int64_t blocked_step = -1;  // step for which this port alone was missing, since when
  SteadyClock::time_point blocked_since{};
};

// A step output as its producer keeps it: the writer, the repair twin, the samples it wrote by
// step (so that a re-request within the last 512 steps can be answered).
template <class S, class Msg, class PST>
struct OutputPort {
  OutputPort(Node& n, const char* t, const char* repair_topic)
      : topic(t), writer(n, t, QosClass::kData), repair(n, repair_topic, QosClass::kRepair) {
    history.clear();
  }
  void write(const S& s, const std::string& run_id) {
    history.put(s);
    to_idl(s, run_id, msg);
    const int rc = writer.write_code(msg);
    if (rc != 0 && ++failed_writes <= 3)
      spdlog::error("{}: write of step {} failed, code {} (readers get it on request)", topic,
                    s.step, rc);
  }
  // Answers a re-request from the history; false if step `k` was not computed (yet).
  bool answer(std::int64_t k, const std::string& run_id) {
    const S* s = history.get(k);
    if (!s) return false;
    to_idl(*s, run_id, msg);
    repair.write(msg);
    return true;
  }
  const char* topic;
  Writer<Msg, PST> writer;
  Writer<Msg, PST> repair;
  StepRing<S> history;
  Msg msg;
  long long failed_writes = 0;
};

using ControlsIn =
    InputPort<ControlSample, heliflex::ControlInputs, heliflex::ControlInputsPubSubType>;
using AirframeIn =
    InputPort<AirframeSample, heliflex::AirframeState, heliflex::AirframeStatePubSubType>;
using LoadsIn = InputPort<RotorLoadsSample, heliflex::RotorLoads, heliflex::RotorLoadsPubSubType>;
using ControlsOut =
    OutputPort<ControlSample, heliflex::ControlInputs, heliflex::ControlInputsPubSubType>;
using AirframeOut =
    OutputPort<AirframeSample, heliflex::AirframeState, heliflex::AirframeStatePubSubType>;
using LoadsOut = OutputPort<RotorLoadsSample, heliflex::RotorLoads, heliflex::RotorLoadsPubSubType>;

// A step input is re-requested when a later step of its topic arrived first (at once), or when
// it alone has been missing this long (its writer may still be computing: a request for a step
// not yet computed is ignored), then again every kRepairAfter until it arrives. Not shorter:
// with 3 ms, the 1.5-3 ms hops of a secure run were asked for again all the time, and the
// repair traffic slowed the run and its monitor further (Secure.OutsidersCannotReadOrInject,
// 2026-12-16). A sample lost on the cycle itself costs this much lateness.
constexpr auto kRepairAfter = std::chrono::milliseconds(20);

// --fault-drop-input: the named step inputs are discarded on arrival, as if the best-effort path
// had lost them (test hook; the repair path must recover them).
struct FaultDrops {
  std::vector<std::pair<std::string, std::int64_t>> drops;  // topic short name, step
  bool take(const char* topic, std::int64_t step) {
    const char* shortname = std::strrchr(topic, '/');
    shortname = shortname ? shortname + 1 : topic;
    for (auto it = drops.begin(); it != drops.end(); ++it) {
      if (it->second == step && it->first == shortname) {
        drops.erase(it);
        return true;
      }
    }
    return false;
  }
};

class RoleLoop {
 public:
  RoleLoop(Role role, const CommonCli& cli, double wait_config_s, FaultDrops drops)
      : role_(role),
        name_(role_name(role)),
        wait_config_s_(wait_config_s),
        drops_(std::move(drops)),
        node_(cli.dds, std::string("heliflex-") + role_name(role)),
        status_(node_, name_),
        peers_(node_),
        config_r_(node_, topic::kRunConfig, QosClass::kState),
        grant_r_(node_, topic::kStepGrant, QosClass::kGrant) {
    ws_.attach_condition(peers_.condition());
    ws_.attach_condition(config_r_.condition());
    ws_.attach_condition(grant_r_.condition());
    // The endpoints this role has in every run, by the topic table (topology.hpp): the
    // unconditional edges and the trim's (made before the config says whether the run trims).
    // The conditional ones (SCAS, a live pilot, checkpoint parts) follow the run config.
    RunShape base;
    base.trim = true;
    const auto has = [&](const char* topic, Side side) {
      return takes_part(topic, role_party(role_), side, base);
    };
    if (has(topic::kControlInputs, Side::kWriter))
      controls_out_.emplace(node_, topic::kControlInputs, topic::kRepairControlInputs);
    if (has(topic::kControlInputs, Side::kReader)) {
      controls_in_.emplace(node_, topic::kControlInputs, topic::kRepairControlInputs);
      ws_.attach_condition(controls_in_->reader.condition());
      ws_.attach_condition(controls_in_->repair.condition());
    }
    // Every consumer of a step input re-requests it; every producer answers re-requests.
    if (has(topic::kStepInputRequest, Side::kWriter))
      request_w_.emplace(node_, topic::kStepInputRequest, QosClass::kRepair);
    if (has(topic::kStepInputRequest, Side::kReader)) {
      request_r_.emplace(node_, topic::kStepInputRequest, QosClass::kRepair);
      ws_.attach_condition(request_r_->condition());
    }
    if (has(topic::kRotorLoads, Side::kWriter))
      loads_out_.emplace(node_, topic::kRotorLoads, topic::kRepairRotorLoads);
    if (has(topic::kRotorState, Side::kWriter))
      rotor_state_w_.emplace(node_, topic::kRotorState, QosClass::kData);
    if (has(topic::kBladeLoads, Side::kWriter))
      blade_w_.emplace(node_, topic::kBladeLoads, QosClass::kData);
    if (has(topic::kAirframeState, Side::kReader)) add_airframe_reader();
    if (has(topic::kAirframeState, Side::kWriter))
      airframe_out_.emplace(node_, topic::kAirframeState, topic::kRepairAirframeState);
    if (has(topic::kRotorLoads, Side::kReader)) {
      loads_in_.emplace(node_, topic::kRotorLoads, topic::kRepairRotorLoads);
      ws_.attach_condition(loads_in_->reader.condition());
      ws_.attach_condition(loads_in_->repair.condition());
    }
    // Trim (docs/DESIGN.md §4): rotor and airframe answer held evaluations; the airframe
    // takes the rotor's answer; every service flies from the trim result.
    if (has(topic::kTrimResult, Side::kReader)) {
      trim_result_r_.emplace(node_, topic::kTrimResult, QosClass::kState);
      ws_.attach_condition(trim_result_r_->condition());
    }
    if (has(topic::kTrimPoint, Side::kReader)) {
      trim_point_r_.emplace(node_, topic::kTrimPoint, QosClass::kTrim);
      ws_.attach_condition(trim_point_r_->condition());
    }
    if (has(topic::kTrimEvaluation, Side::kWriter))
      trim_eval_w_.emplace(node_, topic::kTrimEvaluation, QosClass::kTrim);
    if (has(topic::kTrimEvaluation, Side::kReader)) {
      trim_eval_r_.emplace(node_, topic::kTrimEvaluation, QosClass::kTrim);
      ws_.attach_condition(trim_eval_r_->condition());
    }
  }

  // The step's airframe state and its repairs (the rotor; the controls with SCAS).
  void add_airframe_reader() {
    airframe_in_.emplace(node_, topic::kAirframeState, topic::kRepairAirframeState);
    ws_.attach_condition(airframe_in_->reader.condition());
    ws_.attach_condition(airframe_in_->repair.condition());
  }

  int run() {
    spdlog::info("started, instance {}, waiting up to {} s for a run config", status_.instance(),
                 wait_config_s_);
    if (!wait_for_config()) return finish(exit_code::kPeerFault, "no run config");
    try {
      scenario_ = parse_scenario(config_.scenario_yaml(), config_.scenario_name());
      if (config_.monitors_required() < 0 || config_.monitors_required() > kMaxRequiredMonitors)
        throw ConfigError("RunConfig of run " + run_id_, "monitors_required",
                          fmt::format("{} is out of range: allowed 0..{}",
                                      config_.monitors_required(), kMaxRequiredMonitors));
      if (config_.checkpoint_every_steps() < 0)
        throw ConfigError("RunConfig of run " + run_id_, "checkpoint_every_steps",
                          fmt::format("{} is negative: allowed 0 (none) or more",
                                      config_.checkpoint_every_steps()));
      first_step_ = config_.first_step();
      // After a trim this run makes, every service sends its part of RUN/trim.ckpt (its model
      // before step 0) as it sends its checkpoint parts.
      saves_trim_ = saves_trim(scenario_, first_step_) && config_.join_service() != name_;
      if (config_.checkpoint_every_steps() > 0 || saves_trim_)
        state_w_.emplace(node_, topic::kModelState, QosClass::kTrim);
      if (first_step_ < 0 || first_step_ >= config_.n_steps())
        throw ConfigError(
            "RunConfig of run " + run_id_, "first_step",
            fmt::format("{} is out of range: allowed 0..{}", first_step_, config_.n_steps() - 1));
      restart_on_ = config_.restart_on_fault() > 0;
      join_step_ = first_step_;
      if (config_.join_service() == name_) {  // this process replaces one that died
        join_step_ = config_.restart_step();
        if (join_step_ < first_step_ || join_step_ >= config_.n_steps())
          throw ConfigError("RunConfig of run " + run_id_, "restart_step",
                            fmt::format("{} is out of range: allowed {}..{}", join_step_,
                                        first_step_, config_.n_steps() - 1));
        restarts_ = config_.restarts();  // in the status once the part is loaded
        spdlog::warn("joining run {} as restart {}: from the checkpoint of step {}", run_id_,
                     restarts_, join_step_);
      }
      // The models start from parts the supervisor sends: a resumed run's, a restart's, or
      // a saved trim's (trim.from, at step 0).
      takes_part_ =
          join_step_ > 0 || config_.join_service() == name_ || !scenario_.trim_from.empty();
      if (takes_part_ || restart_on_) {
        resume_r_.emplace(node_, topic::kResumeState, QosClass::kTrim);
        ws_.attach_condition(resume_r_->condition());
      }
      switch (role_) {
        case Role::kControls:
          controls_ = make_controls_model(scenario_);
          if (controls_->live()) {
            pilot_r_.emplace(node_, topic::kPilotInput, QosClass::kPilot);
            status_.set_note(kNoPilotYet);
          }
          if (controls_->needs_airframe()) {
            // SCAS: the controls of step k wait for the airframe state of step k, and ask
            // for it again when it is lost, like the rotor (the table's SCAS edges).
            RunShape scas;
            scas.scas = true;
            if (takes_part(topic::kAirframeState, party::kControls, Side::kReader, scas))
              add_airframe_reader();
            if (takes_part(topic::kStepInputRequest, party::kControls, Side::kWriter, scas))
              request_w_.emplace(node_, topic::kStepInputRequest, QosClass::kRepair);
          }
          break;
        case Role::kRotor:
          rotor_ = make_rotor_model(scenario_);
          rotor_out_ = rotor_->make_output();
          break;
        case Role::kAirframe:
          airframe_ = make_airframe_model(scenario_);
          break;
      }
    } catch (const ConfigError& e) {
      return refuse(std::string("run config refused: ") + e.what(), e.what());
    }
    n_steps_ = config_.n_steps();
    paced_ = scenario_.pacing.mode != PacingMode::kAsFastAsPossible;
    slot_s_ = config_.dt() / scenario_.pacing.real_time_factor;
    if (!match_endpoints())
      return finish(exit_code::kPeerFault, "endpoints not matched: " + unmatched_);
    status_.set_state(heliflex::SERVICE_READY);
    spdlog::info("ready for run {} ({} steps of {} s)", run_id_, n_steps_, config_.dt());
    if (scenario_.trim_type != "none")
      if (const auto rc = trim_loop()) return *rc;
    if (takes_part_)
      if (const auto rc = take_resume_state()) return *rc;
    try {
      return step_loop();
    } catch (const DivergedError& e) {
      return refuse(std::string(name_) + ": " + e.what(), e.what(), exit_code::kInternal);
    }
  }

 private:
  int finish(int code, const std::string& why) {
    if (!why.empty()) spdlog::error("exiting: {}", why);
    if (rejected_ > 0)
      spdlog::warn("rejected {} samples (foreign run, bad step or non-finite)", rejected_);
    return code;
  }

  // Input this service cannot take (a run config, a checkpoint part; exit 2), or a model that
  // diverged (exit 1): logged, in the status as ERROR; the supervisor reads it and aborts, which
  // is waited for (bounded) so that it is delivered.
  int refuse(const std::string& log_line, const std::string& status,
             int code = exit_code::kConfig) {
    spdlog::error("{}", log_line);
    status_.set_state(heliflex::SERVICE_ERROR, status);
    wait_for_command(heliflex::CMD_ABORT, 5.0);
    return finish(code, "");
  }

  bool wait_for_config() {
    const auto deadline = SteadyClock::now() + std::chrono::duration<double>(wait_config_s_);
    while (SteadyClock::now() < deadline && !g_stop_requested) {
      wait_once();
      peers_.poll();
      if (config_r_.take(config_)) {
        // A run that restarts dead services publishes its RunConfig again: once it is under
        // way nobody joins ("-"), during a restart only the restarted service does.
        const std::string join = config_.join_service().c_str();
        if (!join.empty() && join != name_) {
          if (!waiting_noted_)
            spdlog::info("run {} is under way: waiting for a restart of {} to join",
                         config_.run_id(), name_);
          waiting_noted_ = true;
          continue;
        }
        run_id_ = config_.run_id();
        peers_.set_run(run_id_);
        config_time_ = SteadyClock::now();
        status_.set_run(run_id_);
        status_.set_state(heliflex::SERVICE_CONFIGURING);
        spdlog::info("run config {} for scenario {}", run_id_, config_.scenario_name());
        return true;
      }
    }
    return false;
  }

  void wait_once(std::chrono::microseconds timeout = std::chrono::milliseconds(50)) {
    fdds::ConditionSeq active;
    const auto us = std::max<long long>(timeout.count(), 0);
    ws_.wait(active,
             eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(us / 1'000'000),
                                            static_cast<std::uint32_t>(us % 1'000'000) * 1000u));
  }

  bool wait_for_command(heliflex::RunCommand cmd, double timeout_s) {
    const auto deadline = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
    while (SteadyClock::now() < deadline && !g_stop_requested) {
      wait_once();
      heliflex::StepGrant g;
      while (grant_r_.take(g))
        if (g.run_id() == run_id_ && g.command() == cmd) return true;
    }
    return false;
  }

  // The conditional edges of the topic table (topology.hpp) that this run has.
  RunShape run_shape() const {
    RunShape shape;
    shape.trim = scenario_.trim_type != "none";
    shape.model_state = state_w_.has_value();
    shape.resume = resume_r_.has_value();
    shape.scas = scenario_.scas;
    shape.live = pilot_r_.has_value();
    shape.monitors = config_.monitors_required();
    return shape;
  }

  // Endpoints matched fewer remote endpoints than the run needs (required_matches of the topic
  // table), e.g. "ControlInputs writer 2 of 3"; "" when every one is matched.
  std::string unmatched_endpoints() const {
    const RunShape shape = run_shape();
    const unsigned me = role_party(role_);
    std::string out;
    const auto need = [&](const char* topic, Side side, int matched) {
      append_unmatched(out, endpoint_label(topic, side).c_str(), matched,
                       required_matches(topic, me, side, shape));
    };
    need(topic::kStepGrant, Side::kReader, grant_r_.matched());
    if (state_w_) need(topic::kModelState, Side::kWriter, state_w_->matched());
    if (resume_r_) need(topic::kResumeState, Side::kReader, resume_r_->matched());
    if (trim_result_r_) need(topic::kTrimResult, Side::kReader, trim_result_r_->matched());
    if (trim_point_r_) need(topic::kTrimPoint, Side::kReader, trim_point_r_->matched());
    if (trim_eval_w_) need(topic::kTrimEvaluation, Side::kWriter, trim_eval_w_->matched());
    if (trim_eval_r_) need(topic::kTrimEvaluation, Side::kReader, trim_eval_r_->matched());
    need(topic::kStepInputRequest, Side::kReader, request_r_->matched());
    if (request_w_) need(topic::kStepInputRequest, Side::kWriter, request_w_->matched());
    // A step input and its repair twin (the port's primary endpoint and its repair endpoint).
    const auto stepped = [&](const char* topic, const char* repair, Side side, int primary,
                             int repairs) {
      need(topic, side, primary);
      need(repair, side, repairs);
    };
    if (controls_out_)
      stepped(topic::kControlInputs, topic::kRepairControlInputs, Side::kWriter,
              controls_out_->writer.matched(), controls_out_->repair.matched());
    if (controls_in_)
      stepped(topic::kControlInputs, topic::kRepairControlInputs, Side::kReader,
              controls_in_->reader.matched(), controls_in_->repair.matched());
    if (airframe_out_)
      stepped(topic::kAirframeState, topic::kRepairAirframeState, Side::kWriter,
              airframe_out_->writer.matched(), airframe_out_->repair.matched());
    if (airframe_in_)
      stepped(topic::kAirframeState, topic::kRepairAirframeState, Side::kReader,
              airframe_in_->reader.matched(), airframe_in_->repair.matched());
    if (loads_out_)
      stepped(topic::kRotorLoads, topic::kRepairRotorLoads, Side::kWriter,
              loads_out_->writer.matched(), loads_out_->repair.matched());
    if (loads_in_)
      stepped(topic::kRotorLoads, topic::kRepairRotorLoads, Side::kReader,
              loads_in_->reader.matched(), loads_in_->repair.matched());
    if (rotor_state_w_) need(topic::kRotorState, Side::kWriter, rotor_state_w_->matched());
    if (blade_w_) need(topic::kBladeLoads, Side::kWriter, blade_w_->matched());
    return out;
  }

  bool match_endpoints() {
    const auto deadline =
        SteadyClock::now() + std::chrono::duration<double>(scenario_.deadlines.configure_s);
    while (!(unmatched_ = unmatched_endpoints()).empty()) {
      if (SteadyClock::now() > deadline || g_stop_requested) return false;
      wait_once();
      peers_.poll();
    }
    return true;
  }

  // An input sample is used only if it belongs to this run, is for a step not yet computed and
  // not already received (the first sample of a step wins), and every value is finite. Anything
  // else is counted (ServiceStatus.rejected_samples, report.json) and dropped. A repair answer
  // for a step already there or already computed is expected (the original arrived after all,
  // or a second request was answered too) and dropped without counting; one that fills a
  // missing step is counted as repaired.
  template <class S>
  bool accept_into(const std::string_view run_id, const S& s, StepRing<S>& ring, bool repair) {
    enum class Why { kNone, kForeignRun, kStepOutOfRange, kSecondSample, kNonFinite };
    Why why = Why::kNone;
    if (run_id != run_id_)
      why = Why::kForeignRun;
    else if (s.step < next_k_ || s.step > n_steps_)
      why = Why::kStepOutOfRange;
    else if (ring.get(s.step))
      why = Why::kSecondSample;
    else if (!all_finite(s))
      why = Why::kNonFinite;
    if (why == Why::kNone) {
      ring.put(s, repair);
      if (repair) {
        ++repaired_;
        status_.set_repaired(static_cast<unsigned long long>(repaired_));
        spdlog::info("step input recovered by re-request: step {}", s.step);
      }
      return true;
    }
    // Duplicates of this run's valid samples are expected around a repair: the answer to a
    // request when the original came after all, or the late original of a repaired step (a
    // request is made after kRepairAfter, so a slow delivery is asked for too). Neither is
    // counted; a stranger's sample is.
    const bool duplicate = (why == Why::kStepOutOfRange || why == Why::kSecondSample) &&
                           all_finite(s) && (repair || ring.repaired(s.step));
    if (duplicate) return false;
    count_rejected();
    if (rejected_ <= 3 || rejected_ % 1000 == 0) {
      static constexpr const char* kWhy[] = {"", "foreign run_id", "step out of range",
                                             "second sample for a step", "non-finite value"};
      spdlog::warn("rejected sample #{} ({}: run '{}', step {})", rejected_,
                   kWhy[static_cast<int>(why)], run_id, s.step);
    }
    return false;
  }

  template <class Port>
  void drain(Port& p) {
    typename Port::Sample sample;
    while (p.reader.take(p.msg)) {
      from_idl(p.msg, sample);
      if (!drops_.drops.empty() && drops_.take(p.topic, sample.step)) {
        spdlog::warn("fault hook: {} step {} dropped as if lost", p.topic, sample.step);
        continue;
      }
      // Only a sample that is used counts for gap detection: a stranger's sample for a far
      // step must not make every later step look lost.
      if (accept_into(std::string_view(p.msg.run_id().c_str()), sample, p.ring, false))
        p.latest = std::max<std::int64_t>(p.latest, sample.step);
    }
    while (p.repair.take(p.msg)) {
      from_idl(p.msg, sample);
      accept_into(std::string_view(p.msg.run_id().c_str()), sample, p.ring, true);
    }
  }

  void drain_inputs() {
    if (controls_in_) drain(*controls_in_);
    if (airframe_in_) drain(*airframe_in_);
    if (loads_in_) drain(*loads_in_);
  }

  // Paced runs: the wall-clock start of step k's slot on this host's clock, from the
  // supervisor's grants (StepGrant.wall_elapsed_s; off by a grant's delivery, tens of us).
  // (A resumed run's first slot is that of its first step.)
  SteadyClock::time_point slot_start(std::int64_t k) const {
    return anchor_ +
           std::chrono::duration_cast<SteadyClock::duration>(
               std::chrono::duration<double>(static_cast<double>(k - first_step_) * slot_s_));
  }

  // Checkpoints (RunConfig.checkpoint_every_steps, docs/DESIGN.md §7): this service's part of
  // the checkpoint before step k, to the supervisor, which writes the file from the three parts.
  // Called once the step's inputs are there, before the model takes them.
  void publish_state_before(std::int64_t k) {
    if (!state_w_) return;
    const std::int64_t every = config_.checkpoint_every_steps();
    if (k == 0 ? !saves_trim_ : every == 0 || k % every != 0) return;
    std::string part;
    switch (role_) {
      case Role::kControls:
        part = controls_part(*controls_);
        break;
      case Role::kRotor:
        part = rotor_part(*rotor_);
        break;
      case Role::kAirframe:
        part = airframe_part(*airframe_, current_airframe_);
        break;
    }
    state_msg_.run_id(run_id_);
    state_msg_.service(name_);
    state_msg_.step(k);
    state_msg_.state().assign(part.begin(), part.end());
    state_w_->write(state_msg_);
  }

  // Computes every step whose inputs are present; returns true if any progress was made.
  bool compute() {
    bool progress = false;
    const double dt = config_.dt();
    if (role_ == Role::kAirframe && !initial_published_ && grant_until_ >= 0) {
      // A resumed or restarted run, or one from a saved trim, starts from the part's sample.
      if (!part_loaded_) current_airframe_ = airframe_->initial_state(config_.t0());
      airframe_out_->write(current_airframe_, run_id_);
      initial_published_ = true;
      progress = true;
    }
    while (next_k_ <= grant_until_ && next_k_ < n_steps_) {
      const std::int64_t k = next_k_;
      const double t = config_.t0() + static_cast<double>(k) * dt;
      const auto t_start = SteadyClock::now();
      if (role_ == Role::kControls) {
        // Paced: step k is released at its wall-clock slot (behind it: at once, catching up).
        if (paced_ && t_start < slot_start(k)) break;
        if (airframe_in_) {  // SCAS: rate feedback from the airframe state of this step
          const AirframeSample* a = airframe_in_->ring.get(k);
          if (!a) break;
          publish_state_before(k);
          controls_->set_airframe(*a);
        } else {
          publish_state_before(k);
        }
        if (pilot_r_) take_pilot_input(t_start);
        controls_out_->write(controls_->inputs(k, t), run_id_);
      } else if (role_ == Role::kRotor) {
        const ControlSample* c = controls_in_->ring.get(k);
        const AirframeSample* a = airframe_in_->ring.get(k);
        if (!c || !a) break;
        publish_state_before(k);
        rotor_->step(*c, *a, k, t, dt, rotor_out_);
        if (!all_finite(rotor_out_.loads)) throw DivergedError(k, t, "the rotor's loads are");
        loads_out_->write(rotor_out_.loads, run_id_);  // the critical path: publish loads first
        to_idl(rotor_out_.state, run_id_, rotor_state_msg_out_);
        rotor_state_w_->write(rotor_state_msg_out_);
        if (!rotor_out_.blade_loads.empty()) {
          to_idl(rotor_out_.blade_loads, run_id_, blade_msg_out_);
          blade_w_->write(blade_msg_out_);
        }
      } else {
        const ControlSample* c = controls_in_->ring.get(k);
        const RotorLoadsSample* l = loads_in_->ring.get(k);
        if (!c || !l) break;
        publish_state_before(k);
        current_airframe_ = airframe_->step(*c, *l, k, t, dt);
        if (!all_finite(current_airframe_)) throw DivergedError(k, t, "the airframe's state is");
        airframe_out_->write(current_airframe_, run_id_);
      }
      status_.set_step(
          k, t, std::chrono::duration<double, std::micro>(SteadyClock::now() - t_start).count());
      ++next_k_;
      progress = true;
    }
    return progress;
  }

  // Live controls: the newest valid PilotInput goes to the model before a step is released
  // (samples are taken here, at the step's slot, not as they arrive: one wake-up per step). A
  // sample out of its travel or non-finite is refused and counted, never clamped. No valid
  // sample for stale_input_s: the model holds the last, and the status says so.
  void take_pilot_input(SteadyClock::time_point now) {
    PilotSample p;
    while (pilot_r_->take(pilot_msg_)) {
      from_idl(pilot_msg_, p);
      const std::string problem = pilot_sample_problem(p);
      if (!problem.empty()) {
        count_rejected();
        if (rejected_ <= 3 || rejected_ % 1000 == 0)
          spdlog::warn("rejected pilot input #{} from '{}' (sequence {}): {}", rejected_,
                       pilot_msg_.source().c_str(), p.sequence, problem);
        continue;
      }
      if (pilot_msg_.source() != pilot_source_) {
        pilot_source_ = pilot_msg_.source();
        spdlog::info("flying the pilot input of '{}'", pilot_source_);
      }
      controls_->set_pilot(p);
      last_pilot_at_ = now;
      have_pilot_ = true;
    }
    const bool stale = have_pilot_ && std::chrono::duration<double>(now - last_pilot_at_).count() >
                                          scenario_.stale_input_s;
    const char* note = !have_pilot_ ? kNoPilotYet : stale ? kPilotStale : "";
    if (note != pilot_note_) {
      if (note == kPilotStale)
        spdlog::warn("no pilot input for {} s at step {}: holding the last",
                     scenario_.stale_input_s, next_k_);
      else if (note[0] == 0)
        spdlog::info("pilot input live at step {}", next_k_);
      status_.set_note(note);
      pilot_note_ = note;
    }
  }
  static constexpr const char* kNoPilotYet = "no pilot input yet: holding the trim";
  static constexpr const char* kPilotStale = "pilot input stale: holding the last";

  std::string missing_input() const {
    if (role_ == Role::kControls)
      return airframe_in_ && !airframe_in_->ring.get(next_k_) ? "airframe state " : "";
    std::string what;
    if (!controls_in_->ring.get(next_k_)) what += "controls ";
    if (role_ == Role::kRotor && !airframe_in_->ring.get(next_k_)) what += "airframe state ";
    if (role_ == Role::kAirframe && !loads_in_->ring.get(next_k_)) what += "rotor loads ";
    return what;
  }

  // Re-requests the missing input of step next_k_ (see kRepairAfter). Returns how long the loop
  // may sleep before it should look again.
  std::chrono::microseconds request_missing() {
    const std::chrono::microseconds idle = std::chrono::milliseconds(50);
    if (next_k_ > grant_until_ || next_k_ >= n_steps_ || grant_until_ < 0) return idle;
    const auto now = SteadyClock::now();
    std::chrono::microseconds sleep = idle;
    auto check = [&](auto& port, bool have, bool others_present, SteadyClock::time_point due) {
      if (have) return;
      const bool gap = port.latest > next_k_;
      if (others_present && port.blocked_step != next_k_) {
        port.blocked_step = next_k_;
        port.blocked_since = std::max(now, due);
      }
      const bool overdue = port.blocked_step == next_k_ && now - port.blocked_since >= kRepairAfter;
      const bool again = port.requested_step != next_k_ || now - port.requested_at >= kRepairAfter;
      if ((gap || overdue) && again) {
        request_msg_.run_id(run_id_);
        request_msg_.topic(port.topic);
        request_msg_.step(next_k_);
        request_msg_.requester(name_);
        request_w_->write(request_msg_);
        if (port.requested_step != next_k_)
          spdlog::warn("{} of step {} missing ({}): asked its writer again", port.topic, next_k_,
                       gap ? "a later step arrived first" : "overdue");
        port.requested_step = next_k_;
        port.requested_at = now;
      }
      sleep = std::min(sleep, std::chrono::duration_cast<std::chrono::microseconds>(kRepairAfter));
    };
    if (role_ == Role::kControls) {
      // Paced: the next step is released at its slot. With SCAS the airframe state of the step
      // is an input too, due from then on.
      const bool slot_come = !paced_ || now >= slot_start(next_k_);
      if (paced_ && !slot_come)
        sleep = std::chrono::duration_cast<std::chrono::microseconds>(slot_start(next_k_) - now);
      if (airframe_in_)
        check(*airframe_in_, airframe_in_->ring.get(next_k_) != nullptr, slot_come,
              paced_ ? slot_start(next_k_) : SteadyClock::time_point{});
      return sleep;
    }
    const bool have_controls = controls_in_->ring.get(next_k_) != nullptr;
    const bool have_other = role_ == Role::kRotor ? airframe_in_->ring.get(next_k_) != nullptr
                                                  : loads_in_->ring.get(next_k_) != nullptr;
    // Controls in a paced run are due at their slot, not before.
    check(*controls_in_, have_controls, have_other,
          paced_ ? slot_start(next_k_) : SteadyClock::time_point{});
    if (role_ == Role::kRotor)
      check(*airframe_in_, have_other, have_controls, SteadyClock::time_point{});
    else
      check(*loads_in_, have_other, have_controls, SteadyClock::time_point{});
    return sleep;
  }

  // Answers re-requests for the step input this service writes.
  void answer_requests() {
    while (request_r_->take(request_in_)) {
      if (std::string_view(request_in_.run_id().c_str()) != run_id_) continue;
      const std::string_view t(request_in_.topic().c_str());
      bool answered = false;
      if (controls_out_ && t == controls_out_->topic)
        answered = controls_out_->answer(request_in_.step(), run_id_);
      else if (airframe_out_ && t == airframe_out_->topic)
        answered = airframe_out_->answer(request_in_.step(), run_id_);
      else if (loads_out_ && t == loads_out_->topic)
        answered = loads_out_->answer(request_in_.step(), run_id_);
      else
        continue;  // another service's topic (or our own request)
      if (answered)
        spdlog::info("re-sent {} of step {} to {}", t, request_in_.step(),
                     request_in_.requester().c_str());
    }
  }

  void count_rejected() {
    ++rejected_;
    status_.set_rejected(static_cast<unsigned long long>(rejected_));
  }

  // A trim-phase input sample is used only if it is for this run and finite (and a point only
  // once); the rest is counted like rejected step inputs.
  bool reject_trim_sample(const std::string& run_id, bool finite) {
    if (run_id == run_id_ && finite) return false;
    count_rejected();
    return true;
  }

  // Takes the supervisor's grants (in the trim phase and while stepping): raises grant_until_;
  // the exit code when the supervisor stopped or aborted the run.
  std::optional<int> take_grants() {
    heliflex::StepGrant g;
    while (grant_r_.take(g)) {
      if (g.run_id() != run_id_) {
        count_rejected();
        continue;
      }
      if (g.command() == heliflex::CMD_ABORT) {
        spdlog::warn("run aborted by the supervisor at step {}", next_k_);
        status_.set_state(heliflex::SERVICE_ERROR, "aborted by supervisor");
        return finish(exit_code::kAborted, "");
      }
      if (g.command() == heliflex::CMD_STOP) {
        flush_writers();
        // DONE is this service's acknowledgement of the stop (the supervisor waits for it).
        status_.set_state(heliflex::SERVICE_DONE);
        spdlog::info("run {} finished: {} steps", run_id_, next_k_);
        return finish(exit_code::kOk, "");
      }
      if (g.grant_until() >= 0) {
        // Slot clock: step 0's slot began wall_elapsed_s before the supervisor sent this;
        // the earliest estimate (the least delayed delivery) is kept.
        const auto a = SteadyClock::now() - std::chrono::duration_cast<SteadyClock::duration>(
                                                std::chrono::duration<double>(g.wall_elapsed_s()));
        if (grant_until_ < 0 || a < anchor_) anchor_ = a;
      }
      if (g.grant_until() > grant_until_) grant_until_ = g.grant_until();
    }
    return std::nullopt;
  }

  // The exit code if the supervisor has been silent for longer than the liveliness deadline
  // (called every wake-up: the message is built only when it is needed).
  std::optional<int> supervisor_lost(bool during_trim) {
    const double sup_silence = peers_.silence_s("supervisor", config_time_);
    if (sup_silence <= scenario_.deadlines.liveliness_s) return std::nullopt;
    status_.set_state(heliflex::SERVICE_ERROR, "supervisor lost");
    return finish(exit_code::kPeerFault,
                  "supervisor lost (no heartbeat for " + std::to_string(sup_silence) + " s) " +
                      (during_trim ? "during the trim" : "at step " + std::to_string(next_k_)));
  }

  // The trim phase (docs/DESIGN.md §4), after READY and before the first grant: the rotor
  // answers each TrimPoint with its held march (RotorTrimHold), the airframe with the held state
  // under the rotor's answer (AirframeTrimHold), one evaluation at a time as the supervisor asks.
  // On the TrimResult every service turns to the flight from the trim, as heliflex-sim does
  // (flight_scenario, the rotor's clock, the airframe's settled tail inflow). Returns nothing to
  // go on into the step loop, else the exit code.
  // A resumed run (RunConfig.first_step > 0): this service's part of the checkpoint, from the
  // supervisor (ResumeState), into its model, before the first step; nothing to go on into the
  // step loop, else the exit code. Bounded by deadlines.configure_s.
  std::optional<int> take_resume_state() {
    const auto deadline =
        SteadyClock::now() + std::chrono::duration<double>(scenario_.deadlines.configure_s);
    heliflex::ModelState m;
    while (!g_stop_requested) {
      wait_once();
      peers_.poll();
      while (resume_r_->take(m)) {
        if (m.run_id() != run_id_ || m.step() != join_step_) {
          count_rejected();
          continue;
        }
        if (m.service().to_string() != name_) continue;  // another service's part
        if (const auto rc = load_part(m)) return *rc;
        next_k_ = join_step_;
        status_.set_step(join_step_ - 1,
                         config_.t0() + static_cast<double>(join_step_ - 1) * config_.dt());
        status_.set_restarts(restarts_);  // a restart's: the supervisor's cue
        status_.set_state(heliflex::SERVICE_READY);
        spdlog::info("resuming at step {} from the checkpoint the supervisor sent", join_step_);
        return std::nullopt;
      }
      if (const auto rc = take_grants()) return *rc;
      if (const auto rc = supervisor_lost(true)) return *rc;
      if (SteadyClock::now() > deadline) {
        const std::string why = fmt::format(
            "no ResumeState of step {} within {} s "
            "(deadlines.configure_s)",
            join_step_, scenario_.deadlines.configure_s);
        status_.set_state(heliflex::SERVICE_ERROR, why);
        return finish(exit_code::kPeerFault, why);
      }
    }
    status_.set_state(heliflex::SERVICE_ERROR, "stopped by signal");
    return finish(exit_code::kSignal, "stopped by signal");
  }

  // This service's part of a checkpoint (ResumeState `m`, for this service) into its model;
  // nothing to go on, else the exit code (a part this model cannot read ends the run).
  std::optional<int> load_part(const heliflex::ModelState& m) {
    const std::string part(m.state().begin(), m.state().end());
    const std::string what = fmt::format("ResumeState of step {} for {}", m.step(), name_);
    try {
      switch (role_) {
        case Role::kControls:
          load_controls_part(part, what, *controls_);
          break;
        case Role::kRotor:
          load_rotor_part(part, what, *rotor_);
          break;
        case Role::kAirframe:
          load_airframe_part(part, what, *airframe_, current_airframe_);
          break;
      }
    } catch (const ConfigError& e) {
      return refuse(e.what(), e.what());
    }
    part_loaded_ = true;
    // The grants seen so far are of the steps before the part: a restarted process received
    // the grants sent before the fault was known, and with them published its first state
    // before the others had rolled back (they dropped it as an old step, CI under load). From
    // the part on, only the supervisor's grants after every service is back count.
    grant_until_ = -1;
    return std::nullopt;
  }

  // run.restart_on_fault: another service died and was restarted; the supervisor sends every
  // service its part of the last checkpoint (ResumeState of step k <= next_k_). The model goes
  // back to it, the step inputs and outputs kept so far are dropped (the steps from k on are
  // computed again, bit for bit as before), and the status says so (ServiceStatus.restarts and
  // step k - 1: the supervisor's cue to grant from k).
  std::optional<int> take_rollback() {
    while (resume_r_->take(rollback_msg_)) {
      const heliflex::ModelState& m = rollback_msg_;
      if (m.service().to_string() != name_) continue;  // another service's part
      if (m.run_id() != run_id_ || m.step() < first_step_ || m.step() > next_k_) {
        count_rejected();
        continue;
      }
      if (const auto rc = load_part(m)) return *rc;
      const std::int64_t k = m.step();
      drain_inputs();
      auto reset = [](auto& port) {
        port.ring.clear();
        port.latest = port.requested_step = port.blocked_step = -1;
      };
      if (controls_in_) reset(*controls_in_);
      if (airframe_in_) reset(*airframe_in_);
      if (loads_in_) reset(*loads_in_);
      if (controls_out_) controls_out_->history.clear();
      if (airframe_out_) airframe_out_->history.clear();
      if (loads_out_) loads_out_->history.clear();
      spdlog::warn("rolled back from step {} to step {} (restart {})", next_k_, k, restarts_ + 1);
      next_k_ = k;
      initial_published_ = false;  // the airframe publishes its state of step k again
      ++restarts_;
      status_.set_step(k - 1, config_.t0() + static_cast<double>(k - 1) * config_.dt());
      status_.set_restarts(restarts_);
      status_.set_state(heliflex::SERVICE_RUNNING);
      last_progress_ = SteadyClock::now();
    }
    return std::nullopt;
  }

  std::optional<int> trim_loop() {
    std::optional<RotorTrimHold> rotor_hold;
    std::optional<AirframeTrimHold> airframe_hold;
    if (role_ == Role::kRotor) rotor_hold.emplace(scenario_, *rotor_);
    if (role_ == Role::kAirframe) airframe_hold.emplace(scenario_);
    std::map<long long, TrimPointSpec> waiting;  // airframe: points without the rotor's answer
    std::map<long long, RotorHeld> rotor_answers;
    long long last_point = 0, evaluations = 0;
    double tail_inflow = 0;
    heliflex::TrimResult result;
    heliflex::TrimPoint point;
    heliflex::TrimEvaluation eval;
    while (!g_stop_requested) {
      wait_once();
      peers_.poll();
      while (trim_result_r_->take(result)) {
        if (reject_trim_sample(result.run_id(), std::isfinite(result.residual_norm()))) continue;
        if (!result.converged()) {
          spdlog::error("trim did not converge: waiting for the supervisor to end the run");
          continue;
        }
        TrimSolution t = from_idl(result);
        t.tail_inflow = tail_inflow;
        const Scenario trimmed = scenario_;
        scenario_ = flight_scenario(scenario_, t);
        switch (role_) {
          case Role::kControls:
            controls_ = make_controls_model(scenario_);
            break;
          case Role::kRotor:
            rotor_->set_time_offset(rotor_hold->time_s());
            break;
          case Role::kAirframe:
            airframe_ = make_trimmed_airframe(trimmed, scenario_, t);
            break;
        }
        spdlog::info("trim result after {} evaluations here: flying from the trim", evaluations);
        return std::nullopt;
      }
      if (const auto rc = take_grants()) return *rc;
      while (trim_point_r_ && trim_point_r_->take(point)) {
        if (reject_trim_sample(point.run_id(), all_finite(point) && point.eval_id() > last_point))
          continue;
        last_point = point.eval_id();
        ++evaluations;
        const TrimPointSpec p = from_idl(point);
        if (rotor_hold) {
          const RotorHeld r = rotor_hold->evaluate(p, point.eval_id());
          to_idl(r, run_id_, point.eval_id(), eval);
          trim_eval_w_->write(eval);
        } else {
          waiting[point.eval_id()] = p;
        }
      }
      while (trim_eval_r_ && trim_eval_r_->take(eval)) {
        if (eval.service() != "rotor") continue;  // the airframe's own answers
        if (reject_trim_sample(eval.run_id(), all_finite(eval))) continue;
        rotor_answers[eval.eval_id()] = rotor_held_from_idl(eval);
      }
      for (auto it = waiting.begin(); it != waiting.end();) {
        const auto a = rotor_answers.find(it->first);
        if (a == rotor_answers.end()) {
          ++it;
          continue;
        }
        const AirframeHeld h = airframe_hold->evaluate(it->second, a->second);
        tail_inflow = h.tail_inflow;
        to_idl(h, run_id_, it->first, eval);
        trim_eval_w_->write(eval);
        rotor_answers.erase(a);
        it = waiting.erase(it);
      }
      if (const auto rc = supervisor_lost(true)) return *rc;
    }
    status_.set_state(heliflex::SERVICE_ERROR, "stopped by signal");
    return finish(exit_code::kSignal, "stopped by signal");
  }

  // The step's critical input (the airframe state for the rotor, the rotor loads for the
  // airframe) is taken and the step computed on Fast DDS's receiving thread, in the reader's
  // on_data_available: one thread wake-up less per hop than waking this loop for it
  // (dds_pingpong_bench: round trip 120-126 instead of 144-151 us). The loop and the listener
  // share step_mutex_; a model exception in the listener is carried to the loop and rethrown.
  struct CriticalInputListener final : fdds::DataReaderListener {
    explicit CriticalInputListener(RoleLoop& l) : loop(l) {}
    void on_data_available(fdds::DataReader*) override { loop.on_critical_input(); }
    RoleLoop& loop;
  };

  // Fast DDS calls this holding the reader's own lock, which the loop needs to take samples:
  // so the listener never waits for the loop. When the loop is busy it raises a guard
  // condition instead, and the loop takes the sample on its next turn.
  void on_critical_input() {
    std::unique_lock<std::mutex> lk(step_mutex_, std::try_to_lock);
    if (!lk.owns_lock()) {
      critical_guard_.set_trigger_value(true);
      return;
    }
    if (!listening_ || listener_failure_) return;
    try {
      drain_inputs();
      if (compute()) last_progress_ = SteadyClock::now();
      // A gap seen here is asked for at once; the blocked-since time is taken at the arrival.
      const auto sleep = request_missing();
      // The loop sleeps until loop_wakes_at_; wake it now if it must look sooner (the controls
      // with SCAS: a late airframe state released a step here, and the next step's slot comes
      // before the loop's 20 ms repair timeout would end).
      if (SteadyClock::now() + sleep < loop_wakes_at_) critical_guard_.set_trigger_value(true);
    } catch (...) {
      listener_failure_ = std::current_exception();
    }
  }

  // The listener is attached for the step loop's lifetime; meanwhile the critical reader's
  // condition leaves the wait set (the guard condition takes its place).
  class CriticalInputScope {
   public:
    explicit CriticalInputScope(RoleLoop& l) : loop_(l) {
      if (loop_.airframe_in_) reader_cond_ = &loop_.airframe_in_->reader.condition();
      if (loop_.loads_in_) reader_cond_ = &loop_.loads_in_->reader.condition();
      if (!reader_cond_) return;
      loop_.ws_.detach_condition(*reader_cond_);
      loop_.ws_.attach_condition(loop_.critical_guard_);
      loop_.listening_ = true;
      set(&loop_.critical_listener_);
    }
    // A callback already under way when the listener is removed finds listening_ false (the
    // listener, the mutex and the flag outlive the readers: declared before node_).
    ~CriticalInputScope() {
      if (!reader_cond_) return;
      set(nullptr);
      {
        std::lock_guard<std::mutex> lk(loop_.step_mutex_);
        loop_.listening_ = false;
      }
      loop_.ws_.detach_condition(loop_.critical_guard_);
      loop_.ws_.attach_condition(*reader_cond_);
    }
    CriticalInputScope(const CriticalInputScope&) = delete;
    CriticalInputScope& operator=(const CriticalInputScope&) = delete;

   private:
    void set(fdds::DataReaderListener* l) {
      if (loop_.airframe_in_) loop_.airframe_in_->reader.set_listener(l);
      if (loop_.loads_in_) loop_.loads_in_->reader.set_listener(l);
    }
    RoleLoop& loop_;
    fdds::Condition* reader_cond_ = nullptr;
  };

  int step_loop() {
    bool running = false;
    // A service gives up by itself only well after the supervisor should have acted.
    // With restarts, the supervisor may wait up to configure_s twice for a replacement and for
    // every service to roll back.
    const double own_deadline_s = scenario_.deadlines.step_s + scenario_.deadlines.liveliness_s +
                                  2.0 + (restart_on_ ? 2 * scenario_.deadlines.configure_s : 0.0);
    {
      std::lock_guard<std::mutex> lk(step_mutex_);
      last_progress_ = SteadyClock::now();
    }
    CriticalInputScope critical(*this);
    std::chrono::microseconds sleep = std::chrono::milliseconds(50);
    while (!g_stop_requested) {
      wait_once(sleep);
      std::lock_guard<std::mutex> lk(step_mutex_);
      critical_guard_.set_trigger_value(false);  // what it announced is drained below
      if (listener_failure_) std::rethrow_exception(listener_failure_);
      peers_.poll();
      if (const auto rc = take_grants()) return *rc;
      if (!running && grant_until_ >= 0) {
        running = true;
        status_.set_state(heliflex::SERVICE_RUNNING);
        if (pilot_r_) status_.set_note(pilot_note_);
      }
      answer_requests();
      drain_inputs();
      if (compute()) {
        last_progress_ = SteadyClock::now();
      } else if (restart_on_) {
        // A rollback comes only while this service waits (another service died), never on a
        // turn that computed a step: no look at its reader on the step's path.
        if (const auto rc = take_rollback()) return *rc;
      }
      sleep = request_missing();
      loop_wakes_at_ = SteadyClock::now() + sleep;
      if (const auto rc = supervisor_lost(false)) return *rc;
      const bool waiting = next_k_ <= grant_until_ && next_k_ < n_steps_;
      if (!waiting) last_progress_ = SteadyClock::now();
      const double stalled =
          std::chrono::duration<double>(SteadyClock::now() - last_progress_).count();
      if (stalled > own_deadline_s) {
        const std::string why = "no " + missing_input() + "for step " + std::to_string(next_k_) +
                                " within " + std::to_string(own_deadline_s) + " s";
        status_.set_state(heliflex::SERVICE_ERROR, why);
        return finish(exit_code::kPeerFault, why);
      }
    }
    status_.set_state(heliflex::SERVICE_ERROR, "stopped by signal");
    return finish(exit_code::kSignal, "stopped by signal");
  }

  // Delivers the last samples to every reliable reader (the monitors' recordings: a monitor
  // that fell behind, e.g. decrypting a secure run, may still need repairs), within 2 s in
  // all. It stops waiting as soon as every live observer of the run says it has recorded the
  // last step (ServiceStatus.step of a monitor): a stopped or dead observer, or an outside
  // reader that never acknowledges, costs nothing when the others have what they need.
  void flush_writers() {
    const auto until = SteadyClock::now() + std::chrono::seconds(2);
    const auto slice = 0.02;  // s
    const long long last = n_steps_ - 1;
    auto all_acked = [&] {
      bool all = true;
      if (controls_out_) all = controls_out_->writer.wait_acked(0.0) && all;
      if (loads_out_) all = loads_out_->writer.wait_acked(0.0) && all;
      if (airframe_out_) all = airframe_out_->writer.wait_acked(0.0) && all;
      if (rotor_state_w_) all = rotor_state_w_->wait_acked(0.0) && all;
      if (blade_w_) all = blade_w_->wait_acked(0.0) && all;
      return all;
    };
    auto observers_have_all = [&] {
      for (const auto& [name, p] : peers_.observers())
        if (p.run_id == run_id_ && p.step < last && p.alive(0.5)) return false;
      return true;
    };
    while (!all_acked()) {
      peers_.poll();
      if (observers_have_all()) return;
      if (SteadyClock::now() > until) {
        spdlog::warn("not every reader acknowledged the last samples within 2 s");
        return;
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(slice));
    }
  }

  Role role_;
  std::string name_;
  double wait_config_s_;
  FaultDrops drops_;
  // The critical-input listener's parts come before node_, so that they outlive the readers.
  CriticalInputListener critical_listener_{*this};
  fdds::GuardCondition critical_guard_;
  std::mutex step_mutex_;                    // the step loop and the critical-input listener
  bool listening_ = false;                   // under step_mutex_
  SteadyClock::time_point loop_wakes_at_{};  // under step_mutex_: the loop's next timeout
  Node node_;
  StatusPublisher status_;
  PeerTracker peers_;
  Reader<heliflex::RunConfig, heliflex::RunConfigPubSubType> config_r_;
  Reader<heliflex::StepGrant, heliflex::StepGrantPubSubType> grant_r_;
  std::optional<ControlsOut> controls_out_;
  std::optional<ControlsIn> controls_in_;
  std::optional<LoadsOut> loads_out_;
  std::optional<LoadsIn> loads_in_;
  std::optional<AirframeOut> airframe_out_;
  std::optional<AirframeIn> airframe_in_;
  std::optional<Writer<heliflex::StepInputRequest, heliflex::StepInputRequestPubSubType>>
      request_w_;
  std::optional<Reader<heliflex::StepInputRequest, heliflex::StepInputRequestPubSubType>>
      request_r_;
  heliflex::StepInputRequest request_msg_, request_in_;
  std::optional<Writer<heliflex::RotorState, heliflex::RotorStatePubSubType>> rotor_state_w_;
  std::optional<Writer<heliflex::BladeLoads, heliflex::BladeLoadsPubSubType>> blade_w_;
  std::optional<Reader<heliflex::TrimResult, heliflex::TrimResultPubSubType>> trim_result_r_;
  std::optional<Reader<heliflex::TrimPoint, heliflex::TrimPointPubSubType>> trim_point_r_;
  std::optional<Writer<heliflex::TrimEvaluation, heliflex::TrimEvaluationPubSubType>> trim_eval_w_;
  std::optional<Writer<heliflex::ModelState, heliflex::ModelStatePubSubType>> state_w_;
  std::optional<Reader<heliflex::ModelState, heliflex::ModelStatePubSubType>> resume_r_;
  std::int64_t first_step_ = 0;  // RunConfig.first_step
  std::int64_t join_step_ = 0;   // the step this process starts at: first_step, or a restart's
  bool restart_on_ = false;      // RunConfig.restart_on_fault > 0
  long restarts_ = 0;            // the run's restarts this process rolled back for or joined at
  bool waiting_noted_ = false;
  bool saves_trim_ = false;   // sends its part of RUN/trim.ckpt before step 0
  bool takes_part_ = false;   // starts from a part the supervisor sends (ResumeState)
  bool part_loaded_ = false;  // its model (and the airframe's sample) came from a part
  heliflex::ModelState state_msg_, rollback_msg_;
  std::optional<Reader<heliflex::TrimEvaluation, heliflex::TrimEvaluationPubSubType>> trim_eval_r_;
  fdds::WaitSet ws_;
  std::exception_ptr listener_failure_;
  SteadyClock::time_point last_progress_{};

  heliflex::RunConfig config_;
  std::string run_id_;
  std::string unmatched_;  // what match_endpoints() still waited for
  Scenario scenario_;
  std::int64_t n_steps_ = 0;
  std::int64_t next_k_ = 0;
  std::int64_t grant_until_ = -1;
  bool initial_published_ = false;
  SteadyClock::time_point config_time_{};
  long long rejected_ = 0;
  long long repaired_ = 0;
  bool paced_ = false;                // run.pacing real_time or factor
  double slot_s_ = 0;                 // wall seconds per step when paced
  SteadyClock::time_point anchor_{};  // paced: start of step 0's slot, on this host's clock

  std::unique_ptr<ControlsModel> controls_;
  // Live controls (controls.source: live).
  std::optional<Reader<heliflex::PilotInput, heliflex::PilotInputPubSubType>> pilot_r_;
  heliflex::PilotInput pilot_msg_;
  bool have_pilot_ = false;
  SteadyClock::time_point last_pilot_at_{};
  std::string pilot_source_;
  const char* pilot_note_ = kNoPilotYet;
  std::unique_ptr<RotorModel> rotor_;
  std::unique_ptr<AirframeModel> airframe_;
  RotorOutput rotor_out_;
  AirframeSample current_airframe_;

  heliflex::RotorState rotor_state_msg_out_;
  heliflex::BladeLoads blade_msg_out_;
};

}  // namespace

int run_role_service(Role role, int argc, char** argv, void (*extra_options)(CLI::App&)) {
  const std::string name = role_name(role);
  CLI::App app{"heliflex " + name + " service: joins a run on the DDS domain and steps the " +
               name + " model in lockstep"};
  app.set_version_flag("--version", version_line());
  if (extra_options) extra_options(app);
  CommonCli cli;
  cli.add(app);
  double wait_config_s = 60.0;
  app.add_option("--wait-config-s", wait_config_s,
                 "how long to wait for a run config from the supervisor (s)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  std::vector<std::string> drop_specs;
  app.add_option("--fault-drop-input", drop_specs,
                 "test hook: discard the step input TOPIC@STEP on arrival as if the best-effort "
                 "path had lost it (TOPIC: ControlInputs, AirframeState or RotorLoads, one this "
                 "service reads; the controls read AirframeState with controls.scas); repeatable")
      ->type_name("TOPIC@STEP");
  int realtime_priority = 0;
  add_realtime_option(app, realtime_priority);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? exit_code::kOk : exit_code::kConfig;
  }
  setup_logging(name, cli.log_level);
  install_signal_handlers();
  FaultDrops drops;
  for (const std::string& spec : drop_specs) {
    const auto at = spec.find('@');
    const std::string t = spec.substr(0, at);
    const bool reads = (t == "ControlInputs" && role != Role::kControls) ||
                       (t == "AirframeState" && role != Role::kAirframe) ||
                       (t == "RotorLoads" && role == Role::kAirframe);
    long long step = -1;
    if (at != std::string::npos) {
      try {
        std::size_t used = 0;
        step = std::stoll(spec.substr(at + 1), &used);
        if (used != spec.size() - at - 1) step = -1;
      } catch (const std::exception&) {
        step = -1;
      }
    }
    if (!reads || step < 0) {
      spdlog::error(
          "--fault-drop-input '{}': expected TOPIC@STEP with a step >= 0 and a topic "
          "the {} service reads ({})",
          spec, name,
          role == Role::kRotor      ? "ControlInputs, AirframeState"
          : role == Role::kAirframe ? "ControlInputs, RotorLoads"
                                    : "AirframeState, with controls.scas");
      return exit_code::kConfig;
    }
    drops.drops.emplace_back(t, step);
  }
  if (realtime_priority > 0) apply_realtime(realtime_priority);
  try {
    validate(cli.dds);
    int rc = exit_code::kInternal;
    {
      RoleLoop loop(role, cli, wait_config_s, std::move(drops));
      rc = loop.run();
      arm_exit_watchdog(rc);  // the DDS teardown below may not hold the process
    }
    return rc;
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return exit_code::kConfig;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return exit_code::kInternal;
  }
}

}  // namespace heliflex::dds
