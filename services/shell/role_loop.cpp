// The role shell: endpoints from the topic table, the run config, matching, grants.
#include "role_loop.hpp"

#include <spdlog/spdlog.h>

#include "heliflex/errors.hpp"
#include "heliflex/run_checkpoint.hpp"

namespace heliflex::dds::role_shell {

RoleLoop::RoleLoop(Role role, const CommonCli& cli, double wait_config_s, FaultDrops drops)
    : role_(role),
      name_(role_name(role)),
      wait_config_s_(wait_config_s),
      drops_(std::move(drops)),
      cli_(cli),
      node_(cli.dds, std::string("heliflex-") + role_name(role)),
      status_(node_, name_),
      peers_(node_),
      config_r_(node_, topic::kRunConfig, QosClass::kState),
      grant_r_(node_, topic::kStepGrant, QosClass::kGrant) {
  // Until the run config is taken the waits look at the peers and the config only; the run's
  // readers join the wait set then (run_conditions_, in wait_for_config): a sample nobody takes yet
  // (a grant or a TrimResult for the run a restarted process waits to join) would keep every wait
  // from sleeping.
  ws_.attach_condition(peers_.condition());
  ws_.attach_condition(config_r_.condition());
  run_conditions_.push_back(&grant_r_.condition());
  // The endpoints this role has in every run, by the topic table (topology.hpp): the
  // unconditional edges and the trim's (made before the config says whether the run trims).
  // The conditional ones (SCAS, a live pilot, checkpoint parts) follow the run config.
  RunShape base;
  base.trim = true;
  const auto has = [&](const char* topic, Side side) {
    return takes_part(topic, role_party(role_), side, base);
  };
  // The recorded topics (the topic list): an output port for each this role writes, an input
  // port for each step input it reads. A step input (TopicRoute::repair) has its repair twin on
  // each side: every consumer re-requests it, every producer answers re-requests.
  for_each_list_index([&]<std::size_t I>() {
    using P = ListPorts<I>;
    if (has(P::topic, Side::kWriter))
      std::get<I>(outputs_).emplace(node_, P::topic, P::batch_topic);
    if constexpr (P::step_input)
      if (has(P::topic, Side::kReader)) add_input(std::get<I>(inputs_), P::topic);
  });
  if (has(topic::kStepInputRequest, Side::kWriter))
    request_w_.emplace(node_, topic::kStepInputRequest, QosClass::kRepair);
  if (has(topic::kStepInputRequest, Side::kReader)) {
    request_r_.emplace(node_, topic::kStepInputRequest, QosClass::kRepair);
    run_conditions_.push_back(&request_r_->condition());
  }
  // Trim (docs/DESIGN.md §4): rotor and airframe answer held evaluations; the airframe
  // takes the rotor's answer; every service flies from the trim result.
  if (has(topic::kTrimResult, Side::kReader)) {
    trim_result_r_.emplace(node_, topic::kTrimResult, QosClass::kState);
    run_conditions_.push_back(&trim_result_r_->condition());
  }
  if (has(topic::kTrimPoint, Side::kReader)) {
    trim_point_r_.emplace(node_, topic::kTrimPoint, QosClass::kTrim);
    run_conditions_.push_back(&trim_point_r_->condition());
  }
  if (has(topic::kTrimEvaluation, Side::kWriter))
    trim_eval_w_.emplace(node_, topic::kTrimEvaluation, QosClass::kTrim);
  if (has(topic::kTrimEvaluation, Side::kReader)) {
    trim_eval_r_.emplace(node_, topic::kTrimEvaluation, QosClass::kTrim);
    run_conditions_.push_back(&trim_eval_r_->condition());
  }
}

void RoleLoop::add_run_endpoints() {
  const auto has = [&](const char* topic, Side side) {
    return takes_part(topic, role_party(role_), side, shape_);
  };
  if (has(topic::kModelState, Side::kWriter))
    state_w_.emplace(node_, topic::kModelState, QosClass::kTrim);
  if (has(topic::kResumeState, Side::kReader)) {
    resume_r_.emplace(node_, topic::kResumeState, QosClass::kTrim);
    ws_.attach_condition(resume_r_->condition());
  }
  if (has(topic::kPilotInput, Side::kReader)) {
    pilot_r_.emplace(node_, topic::kPilotInput, QosClass::kPilot);
    status_.set_note(kNoPilotYet);
  }
  // A step input of the run's shape (SCAS: the controls of step k wait for the airframe state of
  // step k, and ask for it again when it is lost, like the rotor).
  for_each_list_index([&]<std::size_t I>() {
    using P = ListPorts<I>;
    if constexpr (P::step_input)
      if (has(P::topic, Side::kReader) && !std::get<I>(inputs_))
        add_input(std::get<I>(inputs_), P::topic);
  });
  if (has(topic::kStepInputRequest, Side::kWriter) && !request_w_)
    request_w_.emplace(node_, topic::kStepInputRequest, QosClass::kRepair);
}

int RoleLoop::run() {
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
                          fmt::format("{} is out of range: allowed {}..{}", join_step_, first_step_,
                                      config_.n_steps() - 1));
      restarts_ = config_.restarts();  // in the status once the part is loaded
      spdlog::warn("joining run {} as restart {}: from the checkpoint of step {}", run_id_,
                   restarts_, join_step_);
    }
    // The models start from parts the supervisor sends: a resumed run's, a restart's, or
    // a saved trim's (trim.from, at step 0).
    takes_part_ = join_step_ > 0 || config_.join_service() == name_ || !scenario_.trim_from.empty();
    model_ = make_role_model(role_, scenario_);
    // The run's conditional edges of the topic table, and this role's endpoints on them.
    shape_.trim = scenario_.trim_type != "none";
    shape_.model_state = config_.checkpoint_every_steps() > 0 || saves_trim_;
    shape_.resume = takes_part_ || restart_on_;
    shape_.scas = scenario_.scas;
    shape_.live = scenario_.controls_source == ControlSource::kLive;
    shape_.monitors = config_.monitors_required();
    releases_steps_ = takes_part(topic::kControlInputs, role_party(role_), Side::kWriter, shape_);
    add_run_endpoints();
  } catch (const ConfigError& e) {
    return refuse(std::string("run config refused: ") + e.what(), e.what());
  }
  n_steps_ = config_.n_steps();
  paced_ = scenario_.pacing.mode != PacingMode::kAsFastAsPossible;
  cli_.place_for_run(paced_);
  slot_s_ = config_.dt() / scenario_.pacing.real_time_factor;
  if (!match_endpoints())
    return finish(exit_code::kPeerFault, "endpoints not matched: " + unmatched_);
  status_.set_state(heliflex::SERVICE_READY);
  spdlog::info("ready for run {} ({} steps of {} s)", run_id_, n_steps_, config_.dt());
  if (scenario_.trim_type != "none")
    if (const auto rc = trim_loop()) return *rc;
  // The trim is over (or there is none): a sample on its topics from now on (the TrimResult a
  // restarted process is sent again, say) must not keep the waits from sleeping.
  for (auto* c : {trim_result_r_ ? &trim_result_r_->condition() : nullptr,
                  trim_point_r_ ? &trim_point_r_->condition() : nullptr,
                  trim_eval_r_ ? &trim_eval_r_->condition() : nullptr})
    if (c) ws_.detach_condition(*c);
  if (takes_part_)
    if (const auto rc = take_resume_state()) return *rc;
  try {
    return step_loop();
  } catch (const DivergedError& e) {
    return refuse(std::string(name_) + ": " + e.what(), e.what(), exit_code::kInternal);
  } catch (const EnvelopeError& e) {
    return refuse(std::string(name_) + ": " + e.what(), e.what(), exit_code::kEnvelope);
  }
}

int RoleLoop::finish(int code, const std::string& why) {
  send_batches();  // whatever way the run ends, the monitors get every step computed
  if (!why.empty()) spdlog::error("exiting: {}", why);
  if (rejected_ > 0)
    spdlog::warn("rejected {} samples (foreign run, bad step or non-finite)", rejected_);
  return code;
}

int RoleLoop::refuse(const std::string& log_line, const std::string& status, int code) {
  send_batches();  // the steps before the failure, before the status that ends the run
  spdlog::error("{}", log_line);
  status_.set_state(heliflex::SERVICE_ERROR, status);
  wait_for_command(heliflex::CMD_ABORT, 5.0);
  return finish(code, "");
}

bool RoleLoop::wait_for_config() {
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
          spdlog::info("run {} is under way: waiting for a restart of {} to join", config_.run_id(),
                       name_);
        waiting_noted_ = true;
        continue;
      }
      run_id_ = config_.run_id();
      peers_.set_run(run_id_);
      config_time_ = SteadyClock::now();
      status_.set_run(run_id_);
      status_.set_state(heliflex::SERVICE_CONFIGURING);
      spdlog::info("run config {} for scenario {}", run_id_, config_.scenario_name());
      // This process has its run. The supervisor publishes the RunConfig again for processes
      // that join later (run.restart_on_fault); untaken, it would keep the wait set's
      // condition triggered and every wait of the step loop would return at once.
      ws_.detach_condition(config_r_.condition());
      for (auto* c : run_conditions_) ws_.attach_condition(*c);
      return true;
    }
  }
  return false;
}

void RoleLoop::wait_once(std::chrono::microseconds timeout) {
  fdds::ConditionSeq active;
  const auto us = std::max<long long>(timeout.count(), 0);
  ws_.wait(active,
           eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(us / 1'000'000),
                                          static_cast<std::uint32_t>(us % 1'000'000) * 1000u));
}

bool RoleLoop::wait_for_command(heliflex::RunCommand cmd, double timeout_s) {
  const auto deadline = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
  while (SteadyClock::now() < deadline && !g_stop_requested) {
    wait_once();
    heliflex::StepGrant g;
    while (grant_r_.take(g))
      if (g.run_id() == run_id_ && g.command() == cmd) return true;
  }
  return false;
}

std::string RoleLoop::unmatched_endpoints() const {
  const RunShape& shape = shape_;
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
  // The recorded topics' ports: a step input's primary endpoint and its repair twin.
  const auto port_needs = [&](Side side) {
    return [&, side](const auto& port) {
      need(port.topic, side, port.matched());
      if constexpr (requires { port.repair; })
        need(repair_of(port.topic), side, port.repair.matched());
      if constexpr (requires { port.batch; })
        need(port.batch.topic, side, port.batch.writer.matched());
    };
  };
  for_each_output(port_needs(Side::kWriter));
  for_each_input(port_needs(Side::kReader));
  return out;
}

bool RoleLoop::match_endpoints() {
  const auto deadline =
      SteadyClock::now() + std::chrono::duration<double>(scenario_.deadlines.configure_s);
  const auto start = SteadyClock::now();
  std::string noted;
  while (!(unmatched_ = unmatched_endpoints()).empty()) {
    if (SteadyClock::now() > deadline || g_stop_requested) return false;
    // Discovery takes well under a second here; past that, the status says what is missing,
    // so that the supervisor's "not ready" names the endpoint and not only the service.
    if (SteadyClock::now() - start > std::chrono::seconds(1) && unmatched_ != noted) {
      noted = unmatched_;
      status_.set_note("waiting for " + unmatched_);
      spdlog::info("waiting for {}", unmatched_);
    }
    wait_once();
    peers_.poll();
  }
  if (!noted.empty()) status_.set_note("");
  return true;
}

void RoleLoop::count_rejected() {
  ++rejected_;
  status_.set_rejected(static_cast<unsigned long long>(rejected_));
}

std::optional<int> RoleLoop::take_grants() {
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

std::optional<int> RoleLoop::supervisor_lost(bool during_trim) {
  const double sup_silence = peers_.silence_s("supervisor", config_time_);
  if (sup_silence <= scenario_.deadlines.liveliness_s) return std::nullopt;
  status_.set_state(heliflex::SERVICE_ERROR, "supervisor lost");
  return finish(exit_code::kPeerFault,
                "supervisor lost (no heartbeat for " + std::to_string(sup_silence) + " s) " +
                    (during_trim ? "during the trim" : "at step " + std::to_string(next_k_)));
}

}  // namespace heliflex::dds::role_shell
