// The role shell's checkpoint parts, a resumed start and the rollback after a restart
// (docs/DESIGN.md §7).
#include <spdlog/spdlog.h>

#include <thread>

#include "heliflex/errors.hpp"
#include "role_loop.hpp"

namespace heliflex::dds::role_shell {

void RoleLoop::publish_state_before(std::int64_t k) {
  if (!state_w_) return;
  const std::int64_t every = config_.checkpoint_every_steps();
  if (k == 0 ? !saves_trim_ : every == 0 || k % every != 0) return;
  // The steps before the checkpoint go out first: a process restarted from it computes only the
  // steps from k on again.
  send_batches();
  const std::string part = model_->part();
  state_msg_.run_id(run_id_);
  state_msg_.service(name_);
  state_msg_.step(k);
  state_msg_.state().assign(part.begin(), part.end());
  state_w_->write(state_msg_);
}

std::optional<int> RoleLoop::take_resume_state() {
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
    // The others' re-requests of steps before this process existed: nothing to answer, but
    // taken, so that the wait above sleeps.
    if (request_r_) answer_requests();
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

std::optional<int> RoleLoop::load_part(const heliflex::ModelState& m) {
  const std::string part(m.state().begin(), m.state().end());
  const std::string what = fmt::format("ResumeState of step {} for {}", m.step(), name_);
  try {
    model_->load_part(part, what);
  } catch (const ConfigError& e) {
    return refuse(e.what(), e.what());
  }
  // The grants seen so far are of the steps before the part: a restarted process received
  // the grants sent before the fault was known, and with them published its first state
  // before the others had rolled back (they dropped it as an old step, CI under load). From
  // the part on, only the supervisor's grants after every service is back count.
  grant_until_ = -1;
  return std::nullopt;
}

void RoleLoop::wait_for_restarted_readers() {
  const unsigned me = role_party(role_);
  const auto reached = [&] {
    peers_.poll();
    for (const RoleInfo& other : kRoles) {
      const unsigned them = other.party;
      const auto* p = them == me ? nullptr : peers_.newest_participant(other.name);
      if (!p) continue;
      bool all = true;
      for_each_step_output([&](const auto& port) {
        all = all && (!takes_part(port.topic, them, Side::kReader, shape_) || port.reaches(*p));
      });
      if (!all) return false;
    }
    return true;
  };
  const auto start = SteadyClock::now();
  const auto until = start + std::chrono::seconds(2);
  while (!reached()) {
    if (SteadyClock::now() > until || g_stop_requested) {
      spdlog::warn(
          "a restarted process's readers not found by this service's writers within "
          "2 s: its first steps may wait for repairs");
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double waited = std::chrono::duration<double>(SteadyClock::now() - start).count();
  if (waited > 0.001) spdlog::info("waited {:.3f} s for a restarted process's readers", waited);
}

std::optional<int> RoleLoop::take_rollback() {
  while (resume_r_->take(rollback_msg_)) {
    const heliflex::ModelState& m = rollback_msg_;
    if (m.service().to_string() != name_) continue;  // another service's part
    if (m.run_id() != run_id_ || m.step() < first_step_ || m.step() > next_k_) {
      count_rejected();
      continue;
    }
    send_batches();  // the steps computed before the rollback (the monitors keep each step once)
    if (const auto rc = load_part(m)) return *rc;
    const std::int64_t k = m.step();
    drain_inputs();
    for_each_input([](auto& port) {
      port.ring.clear();
      port.latest = port.requested_step = port.blocked_step = -1;
    });
    for_each_step_output([](auto& port) { port.history.clear(); });
    spdlog::warn("rolled back from step {} to step {} (restart {})", next_k_, k, restarts_ + 1);
    wait_for_restarted_readers();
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

}  // namespace heliflex::dds::role_shell
