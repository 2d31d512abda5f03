// The role shell's loop (services/shell/role_service.hpp): one object per process of a stepped
// role. Its parts live in role_loop.cpp (endpoints, the run config, matching, grants),
// role_trim.cpp (held trim evaluations), role_steps.cpp (the step loop, inputs and repairs,
// pacing) and role_checkpoint.cpp (checkpoint parts, resuming, rollback after a restart).
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "heliflex/dds/role_service.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/dds/topology.hpp"
#include "heliflex/dds/trim_convert.hpp"
#include "heliflex/errors.hpp"
#include "role_models.hpp"
#include "step_ports.hpp"

namespace heliflex::dds::role_shell {

class RoleLoop {
 public:
  RoleLoop(Role role, const CommonCli& cli, double wait_config_s, FaultDrops drops);

  int run();

 private:
  // A step input's reader and its repair twin, both waited on in the step's wait set.
  template <class Port>
  void add_input(std::optional<Port>& port, const char* topic) {
    port.emplace(node_, topic);
    ws_.attach_condition(port->reader.condition());
    ws_.attach_condition(port->repair.condition());
  }
  // Calls f(port) for every step input this role has (f(port) for every output); const or not.
  template <class F>
  void for_each_input(F&& f) {
    for_each_slot(inputs_, f);
  }
  template <class F>
  void for_each_input(F&& f) const {
    for_each_slot(inputs_, f);
  }
  template <class F>
  void for_each_output(F&& f) {
    for_each_slot(outputs_, f);
  }
  template <class F>
  void for_each_output(F&& f) const {
    for_each_slot(outputs_, f);
  }
  // f(port) for every engaged slot of a tuple of ports (std::monostate: a topic without one).
  template <class Slots, class F>
  static void for_each_slot(Slots& slots, F& f) {
    std::apply(
        [&](auto&... slot) {
          (
              [&](auto& p) {
                if constexpr (!std::is_same_v<std::remove_cvref_t<decltype(p)>, std::monostate>)
                  if (p) f(*p);
              }(slot),
              ...);
        },
        slots);
  }
  // Of the outputs, those of step inputs (an OutputPort: a history that answers re-requests).
  template <class F>
  void for_each_step_output(F&& f) {
    for_each_output([&](auto& port) {
      if constexpr (requires { port.history; }) f(port);
    });
  }
  // This role's endpoints on the conditional edges of the topic table that the run has
  // (shape_): checkpoint parts, resume states, a live pilot, the SCAS edges.
  void add_run_endpoints();
  int finish(int code, const std::string& why);

  // Input this service cannot take (a run config, a checkpoint part; exit 2), or a model that
  // diverged (exit 1): logged, in the status as ERROR; the supervisor reads it and aborts, which
  // is waited for (bounded) so that it is delivered.
  int refuse(const std::string& log_line, const std::string& status, int code = exit_code::kConfig);

  bool wait_for_config();

  void wait_once(std::chrono::microseconds timeout = std::chrono::milliseconds(50));

  bool wait_for_command(heliflex::RunCommand cmd, double timeout_s);

  // Endpoints matched fewer remote endpoints than the run needs (required_matches of the topic
  // table), e.g. "ControlInputs writer 2 of 3"; "" when every one is matched.
  std::string unmatched_endpoints() const;

  bool match_endpoints();

  // An input sample is used only if it belongs to this run, is for a step not yet computed and
  // not already received (the first sample of a step wins), and every value is finite. Anything
  // else is counted (ServiceStatus.rejected_samples, report.json) and dropped. A repair answer
  // for a step already there or already computed is expected (the original arrived after all,
  // or a second request was answered too) and dropped without counting; one that fills a
  // missing step is counted as repaired.
  template <class S>
  bool accept_into(const std::string_view run_id, const S& s, StepRing<S>& ring, bool repair);

  template <class Port>
  void drain(Port& p);

  void drain_inputs();

  // Paced runs: the wall-clock start of step k's slot on this host's clock, from the
  // supervisor's grants (StepGrant.wall_elapsed_s; off by a grant's delivery, tens of us).
  // (A resumed run's first slot is that of its first step.)
  SteadyClock::time_point slot_start(std::int64_t k) const;

  // Checkpoints (RunConfig.checkpoint_every_steps, docs/DESIGN.md §7): this service's part of
  // the checkpoint before step k, to the supervisor, which writes the file from the three parts.
  // Called once the step's inputs are there, before the model takes them.
  void publish_state_before(std::int64_t k);

  // Computes every step whose inputs are present; returns true if any progress was made.
  bool compute();

  // Live controls: the newest valid PilotInput goes to the model before a step is released
  // (samples are taken here, at the step's slot, not as they arrive: one wake-up per step). A
  // sample out of its travel or non-finite is refused and counted, never clamped. No valid
  // sample for stale_input_s: the model holds the last, and the status says so.
  void take_pilot_input(SteadyClock::time_point now);
  static constexpr const char* kNoPilotYet = "no pilot input yet: holding the trim";
  static constexpr const char* kPilotStale = "pilot input stale: holding the last";

  std::string missing_input() const;

  // Re-requests the missing input of step next_k_ (see kRepairAfter). Returns how long the loop
  // may sleep before it should look again.
  std::chrono::microseconds request_missing();

  // Answers re-requests for the step input this service writes.
  void answer_requests();

  void count_rejected();

  // A trim-phase input sample is used only if it is for this run and finite (and a point only
  // once); the rest is counted like rejected step inputs.
  bool reject_trim_sample(const std::string& run_id, bool finite);

  // Takes the supervisor's grants (in the trim phase and while stepping): raises grant_until_;
  // the exit code when the supervisor stopped or aborted the run.
  std::optional<int> take_grants();

  // The exit code if the supervisor has been silent for longer than the liveliness deadline
  // (called every wake-up: the message is built only when it is needed).
  std::optional<int> supervisor_lost(bool during_trim);

  // The trim phase (docs/DESIGN.md §4), after READY and before the first grant: the rotor
  // answers each TrimPoint with its held march (RotorTrimHold), the airframe with the held state
  // under the rotor's answer (AirframeTrimHold), one evaluation at a time as the supervisor asks.
  // On the TrimResult every service turns to the flight from the trim, as heliflex-sim does
  // (flight_scenario, the rotor's clock, the airframe's settled tail inflow). Returns nothing to
  // go on into the step loop, else the exit code.
  // A resumed run (RunConfig.first_step > 0): this service's part of the checkpoint, from the
  // supervisor (ResumeState), into its model, before the first step; nothing to go on into the
  // step loop, else the exit code. Bounded by deadlines.configure_s.
  std::optional<int> take_resume_state();

  // This service's part of a checkpoint (ResumeState `m`, for this service) into its model;
  // nothing to go on, else the exit code (a part this model cannot read ends the run).
  std::optional<int> load_part(const heliflex::ModelState& m);

  // run.restart_on_fault: another service died and was restarted; the supervisor sends every
  // service its part of the last checkpoint (ResumeState of step k <= next_k_). The model goes
  // back to it, the step inputs and outputs kept so far are dropped (the steps from k on are
  // computed again, bit for bit as before), and the status says so (ServiceStatus.restarts and
  // step k - 1: the supervisor's cue to grant from k).
  std::optional<int> take_rollback();
  // After a rollback, before saying so: until this service's step-output writers (and their
  // repair twins) have found the readers of every other service's newest process (a restarted
  // one's), at most 2 s. Without it, the new process's first steps each waited for a repair
  // (20 ms) while the writers had not yet discovered it; the dead process's readers stay
  // matched until its lease ends, so match counts do not show it.
  void wait_for_restarted_readers();

  std::optional<int> trim_loop();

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
  void on_critical_input();

  // The listener is attached for the step loop's lifetime; meanwhile the critical reader's
  // condition leaves the wait set (the guard condition takes its place).
  class CriticalInputScope;

  int step_loop();

  // Delivers the last samples to every reliable reader (the monitors' recordings: a monitor
  // that fell behind, e.g. decrypting a secure run, may still need repairs), within 2 s in
  // all. It stops waiting as soon as every live observer of the run says it has recorded the
  // last step (ServiceStatus.step of a monitor): a stopped or dead observer, or an outside
  // reader that never acknowledges, costs nothing when the others have what they need.
  void flush_writers();

  // Writes every recording batch begun (heliflex/batch/<Idl>): before a checkpoint part (so that
  // a process restarted from it loses no step that is not computed again), at a rollback, and
  // however the run ends.
  void send_batches();

  Role role_;
  std::string name_;
  double wait_config_s_;
  FaultDrops drops_;
  CommonCli cli_;  // its placement: real time once the run's pacing is known
  std::vector<fdds::Condition*> run_conditions_;  // attached once the run config is taken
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
  // The step inputs and outputs, one slot per entry of the topic list (topic_list.hpp); which
  // this role has follows from the topic table and the run's shape.
  StepInputs inputs_;
  StepOutputs outputs_;
  std::optional<Writer<heliflex::StepInputRequest, heliflex::StepInputRequestPubSubType>>
      request_w_;
  std::optional<Reader<heliflex::StepInputRequest, heliflex::StepInputRequestPubSubType>>
      request_r_;
  heliflex::StepInputRequest request_msg_, request_in_;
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
  bool saves_trim_ = false;  // sends its part of RUN/trim.ckpt before step 0
  RunShape shape_;           // the run's conditional edges of the topic table, from its config
  bool takes_part_ = false;  // starts from a part the supervisor sends (ResumeState)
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

  std::unique_ptr<RoleModel> model_;  // this role's (role_models.hpp)
  // This role releases each step (the writer of ControlInputs, the first of the step's order):
  // in a paced run at the step's wall-clock slot.
  bool releases_steps_ = false;
  // Live controls (controls.source: live).
  std::optional<Reader<heliflex::PilotInput, heliflex::PilotInputPubSubType>> pilot_r_;
  heliflex::PilotInput pilot_msg_;
  bool have_pilot_ = false;
  SteadyClock::time_point last_pilot_at_{};
  std::string pilot_source_;
  const char* pilot_note_ = kNoPilotYet;
};

}  // namespace heliflex::dds::role_shell
