// The stepped roles' models as the role shell drives them (docs/DESIGN.md §3 "The topic list"):
// one adapter per role between the shell's ports and the role's model (heliflex/roles.hpp). The
// ports a role has come from the topic table (takes_part: the inputs it reads, the outputs it
// writes); the shell steps a role when every input of the step is there, and otherwise knows
// nothing of which role it runs. What differs between the roles is here, and only here.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "heliflex/dds/role_service.hpp"
#include "heliflex/dds/trim_convert.hpp"
#include "heliflex/models.hpp"
#include "heliflex/trim.hpp"
#include "step_ports.hpp"

namespace heliflex::dds::role_shell {

class RoleModel {
 public:
  virtual ~RoleModel() = default;

  // Written once before step 0 and again after a rollback: the state a topic list entry with
  // steps_past_last 1 has at step 0 (the airframe's; from the checkpoint part when one was
  // loaded). False: this role writes nothing before its first step.
  virtual bool write_initial(StepOutputs& /*out*/, const std::string& /*run_id*/, double /*t0*/) {
    return false;
  }
  // Step k with every input of step k present in `in`: computes it and writes its outputs.
  // Throws DivergedError, or EnvelopeError when the aircraft or its rotor leaves the model.
  virtual void step(const StepInputs& in, StepOutputs& out, const std::string& run_id,
                    std::int64_t k, double t, double dt) = 0;
  // The pilot's newest valid input (a role that reads PilotInput), before a step.
  virtual void set_pilot(const PilotSample& /*p*/) {}

  // This role's part of a checkpoint (docs/DESIGN.md §7), and back into the model; load_part
  // throws ConfigError naming `what` for a part this model cannot read.
  virtual std::string part() const = 0;
  virtual void load_part(const std::string& part, const std::string& what) = 0;

  // The trim over DDS (docs/DESIGN.md §4), for a role that reads TrimPoint: before the first
  // point, then the held evaluation of each point, into `out`. `rotor` is the rotor's answer to
  // the same point for a role that reads the evaluations too (the airframe), else nullptr.
  virtual void start_trim(const Scenario& /*s*/) {}
  virtual void evaluate_trim(const TrimPointSpec& /*p*/, long long /*eval_id*/,
                             const RotorHeld* /*rotor*/, const std::string& /*run_id*/,
                             heliflex::TrimEvaluation& /*out*/) {}
  // What this role knows of the converged trim that the TrimResult does not carry (the
  // airframe: the settled tail inflow and the rotor's loads of the last evaluation).
  virtual void complete_trim(TrimSolution& /*t*/) const {}
  // Turns to the flight from the trim, as heliflex-sim does: `flight` is
  // flight_scenario(trimmed, t).
  virtual void fly_from_trim(const Scenario& trimmed, const Scenario& flight,
                             const TrimSolution& t) = 0;
};

// The model of `role` for the run of `s`: the one place that names the roles' models.
std::unique_ptr<RoleModel> make_role_model(Role role, const Scenario& s);

}  // namespace heliflex::dds::role_shell
