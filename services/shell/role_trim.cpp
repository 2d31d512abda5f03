// The role shell during a trim over DDS (docs/DESIGN.md §4): held evaluations.
#include <spdlog/spdlog.h>

#include "heliflex/errors.hpp"
#include "role_loop.hpp"

namespace heliflex::dds::role_shell {

bool RoleLoop::reject_trim_sample(const std::string& run_id, bool finite) {
  if (run_id == run_id_ && finite) return false;
  count_rejected();
  return true;
}

std::optional<int> RoleLoop::trim_loop() {
  // A role that reads the points answers each (the rotor at once; one that reads the rotor's
  // evaluations too, the airframe, once the rotor's answer to the point is there).
  if (trim_point_r_) model_->start_trim(scenario_);
  std::map<long long, TrimPointSpec> waiting;  // points without the rotor's answer yet
  std::map<long long, RotorHeld> rotor_answers;
  long long last_point = 0, evaluations = 0;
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
      TrimSolution t = from_idl(result);  // no tail inflow, no rotor loads: the airframe's
      model_->complete_trim(t);
      const Scenario trimmed = scenario_;
      scenario_ = flight_scenario(scenario_, t);
      model_->fly_from_trim(trimmed, scenario_, t);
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
      if (trim_eval_r_) {
        waiting[point.eval_id()] = p;
      } else {
        model_->evaluate_trim(p, point.eval_id(), nullptr, run_id_, eval);
        trim_eval_w_->write(eval);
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
      model_->evaluate_trim(it->second, it->first, &a->second, run_id_, eval);
      trim_eval_w_->write(eval);
      rotor_answers.erase(a);
      it = waiting.erase(it);
    }
    if (const auto rc = supervisor_lost(true)) return *rc;
  }
  status_.set_state(heliflex::SERVICE_ERROR, "stopped by signal");
  return finish(exit_code::kSignal, "stopped by signal");
}

}  // namespace heliflex::dds::role_shell
