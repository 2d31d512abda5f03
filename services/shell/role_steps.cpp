// The role shell's step loop (docs/DESIGN.md §3): inputs, repairs, pacing, the outputs.
#include <spdlog/spdlog.h>

#include "heliflex/errors.hpp"
#include "heliflex/pilot_controls.hpp"
#include "role_loop.hpp"

namespace heliflex::dds::role_shell {

namespace {
// A role's critical input is the step input that no other input of the step waits behind: every
// one but the controls' (the airframe state for the rotor and the SCAS controls, the rotor loads
// for the airframe). Its samples are taken on Fast DDS's receiving thread (CriticalInputScope).
bool critical_input(const char* topic) {
  return std::string_view(topic) != topic::kControlInputs;
}
}  // namespace

// The listener is attached for the step loop's lifetime; meanwhile the critical reader's
// condition leaves the wait set (the guard condition takes its place).
class RoleLoop::CriticalInputScope {
 public:
  explicit CriticalInputScope(RoleLoop& l) : loop_(l) {
    loop_.for_each_input([this](auto& port) {
      if (critical_input(port.topic)) reader_cond_ = &port.reader.condition();
    });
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
    loop_.for_each_input([l](auto& port) {
      if (critical_input(port.topic)) port.reader.set_listener(l);
    });
  }
  RoleLoop& loop_;
  fdds::Condition* reader_cond_ = nullptr;
};

template <class S>
bool RoleLoop::accept_into(const std::string_view run_id, const S& s, StepRing<S>& ring,
                           bool repair) {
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
void RoleLoop::drain(Port& p) {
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

void RoleLoop::drain_inputs() {
  for_each_input([this](auto& port) { drain(port); });
}

SteadyClock::time_point RoleLoop::slot_start(std::int64_t k) const {
  return anchor_ + std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(
                       static_cast<double>(k - first_step_) * slot_s_));
}

bool RoleLoop::compute() {
  bool progress = false;
  const double dt = config_.dt();
  if (!initial_published_ && grant_until_ >= 0) {
    initial_published_ = true;
    progress = model_->write_initial(outputs_, run_id_, config_.t0());
  }
  while (next_k_ <= grant_until_ && next_k_ < n_steps_) {
    const std::int64_t k = next_k_;
    const double t = config_.t0() + static_cast<double>(k) * dt;
    const auto t_start = SteadyClock::now();
    // Paced: the role that releases the steps releases step k at its wall-clock slot (behind
    // it: at once, catching up).
    if (releases_steps_ && paced_ && t_start < slot_start(k)) break;
    bool inputs_there = true;
    for_each_input([&](const auto& port) { inputs_there = inputs_there && port.ring.get(k); });
    if (!inputs_there) break;
    publish_state_before(k);
    if (pilot_r_) take_pilot_input(t_start);
    model_->step(inputs_, outputs_, run_id_, k, t, dt);
    status_.set_step(
        k, t, std::chrono::duration<double, std::micro>(SteadyClock::now() - t_start).count());
    ++next_k_;
    progress = true;
  }
  return progress;
}

void RoleLoop::take_pilot_input(SteadyClock::time_point now) {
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
    model_->set_pilot(p);
    last_pilot_at_ = now;
    have_pilot_ = true;
  }
  const bool stale = have_pilot_ && std::chrono::duration<double>(now - last_pilot_at_).count() >
                                        scenario_.stale_input_s;
  const char* note = !have_pilot_ ? kNoPilotYet : stale ? kPilotStale : "";
  if (note != pilot_note_) {
    if (note == kPilotStale)
      spdlog::warn("no pilot input for {} s at step {}: holding the last", scenario_.stale_input_s,
                   next_k_);
    else if (note[0] == 0)
      spdlog::info("pilot input live at step {}", next_k_);
    status_.set_note(note);
    pilot_note_ = note;
  }
}

std::string RoleLoop::missing_input() const {
  // e.g. "ControlInputs, AirframeState " (the topics' names), "" when none is missing.
  std::string what;
  for_each_input([&](const auto& port) {
    if (port.ring.get(next_k_)) return;
    const std::string_view t(port.topic);
    what += (what.empty() ? "" : ", ") + std::string(t.substr(t.rfind('/') + 1));
  });
  return what.empty() ? what : what + " ";
}

std::chrono::microseconds RoleLoop::request_missing() {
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
  // The role that releases the steps: the next one at its slot in a paced run, and its inputs
  // (with SCAS the airframe state of the step) are due from then on.
  const bool slot_come = !releases_steps_ || !paced_ || now >= slot_start(next_k_);
  if (!slot_come)
    sleep = std::chrono::duration_cast<std::chrono::microseconds>(slot_start(next_k_) - now);
  // An input is overdue once every other input of the step is there (and the step's slot has
  // come); the controls of a paced run, and every input of the role that releases the steps,
  // are due at the step's slot, not before.
  const auto paced_due = paced_ ? slot_start(next_k_) : SteadyClock::time_point{};
  for_each_input([&](auto& port) {
    bool others_present = slot_come;
    for_each_input([&](const auto& other) {
      if (static_cast<const void*>(&other) != static_cast<const void*>(&port))
        others_present = others_present && other.ring.get(next_k_) != nullptr;
    });
    const bool at_slot = releases_steps_ || !critical_input(port.topic);
    check(port, port.ring.get(next_k_) != nullptr, others_present,
          at_slot ? paced_due : SteadyClock::time_point{});
  });
  return sleep;
}

void RoleLoop::answer_requests() {
  while (request_r_->take(request_in_)) {
    if (std::string_view(request_in_.run_id().c_str()) != run_id_) continue;
    const std::string_view t(request_in_.topic().c_str());
    bool mine = false, answered = false;
    for_each_step_output([&](auto& port) {
      if (t != port.topic) return;
      mine = true;
      answered = port.answer(request_in_.step(), run_id_);
    });
    if (!mine) continue;  // another service's topic (or our own request)
    if (answered)
      spdlog::info("re-sent {} of step {} to {}", t, request_in_.step(),
                   request_in_.requester().c_str());
  }
}

void RoleLoop::on_critical_input() {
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

int RoleLoop::step_loop() {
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

void RoleLoop::send_batches() {
  for_each_output([](auto& port) { port.batch.send(); });
}

void RoleLoop::flush_writers() {
  send_batches();
  const auto until = SteadyClock::now() + std::chrono::seconds(2);
  const auto slice = 0.02;  // s
  const long long last = n_steps_ - 1;
  auto all_acked = [&] {
    bool all = true;
    for_each_output([&all](auto& port) {
      all = port.writer.wait_acked(0.0) && all;
      all = port.batch.writer.wait_acked(0.0) && all;
    });
    return all;
  };
  auto observers_have_all = [&] {
    for (const auto& [name, p] : peers_.observers())
      // Present as the supervisor counts observers: a monitor a few heartbeats late on a
      // loaded machine still needs the last batches.
      if (p.run_id == run_id_ && p.step < last && p.alive(kObserverPresentS)) return false;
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

}  // namespace heliflex::dds::role_shell
