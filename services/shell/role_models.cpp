// The three roles' adapters (role_models.hpp): controls, rotor and airframe, each over its model
// (heliflex/roles.hpp), with the data flow of docs/DESIGN.md §3:
//   controls(k)   = inputs(k), with controls.scas from airframe(k)
//   loads(k)      = rotor step(controls(k), airframe(k))
//   airframe(k+1) = airframe step(controls(k), loads(k))
#include "role_models.hpp"

#include <optional>

#include "heliflex/errors.hpp"
#include "heliflex/run_checkpoint.hpp"

namespace heliflex::dds::role_shell {
namespace {

// The sample of step k of a recorded message's input slot (the shell steps a role only when
// every input slot it has holds step k); nullptr where the role has no such input.
template <class S>
const S* input(const StepInputs& in, std::int64_t k) {
  const auto& slot = std::get<recorded_index<S>>(in);
  return slot ? slot->ring.get(k) : nullptr;
}
template <class S>
auto& output(StepOutputs& out) {
  return *std::get<recorded_index<S>>(out);
}

class ControlsRole final : public RoleModel {
 public:
  explicit ControlsRole(const Scenario& s) : model_(make_controls_model(s)) {}
  void step(const StepInputs& in, StepOutputs& out, const std::string& run_id, std::int64_t k,
            double t, double /*dt*/) override {
    // With controls.scas the airframe state of the step is an input: rate feedback.
    if (const AirframeSample* a = input<AirframeSample>(in, k)) model_->set_airframe(*a);
    output<ControlSample>(out).write(model_->inputs(k, t), run_id);
  }
  void set_pilot(const PilotSample& p) override { model_->set_pilot(p); }
  std::string part() const override { return controls_part(*model_); }
  void load_part(const std::string& part, const std::string& what) override {
    load_controls_part(part, what, *model_);
  }
  void fly_from_trim(const Scenario&, const Scenario& flight, const TrimSolution&) override {
    model_ = make_controls_model(flight);  // the trimmed controls are the flight's
  }

 private:
  std::unique_ptr<ControlsModel> model_;
};

class RotorRole final : public RoleModel {
 public:
  explicit RotorRole(const Scenario& s)
      : model_(make_rotor_model(s)), out_(model_->make_output()) {}
  void step(const StepInputs& in, StepOutputs& out, const std::string& run_id, std::int64_t k,
            double t, double dt) override {
    model_->step(*input<ControlSample>(in, k), *input<AirframeSample>(in, k), k, t, dt, out_);
    if (!all_finite(out_.loads)) throw DivergedError(k, t, "the rotor's loads are");
    if (const std::string p = model_->validity_problem(); !p.empty())
      throw rotor_left_validity(p, k, t);
    output<RotorLoadsSample>(out).write(out_.loads, run_id);  // the critical path first
    output<RotorStateSample>(out).write(out_.state, run_id);
    if (!out_.blade_loads.empty()) output<BladeLoadsSample>(out).write(out_.blade_loads, run_id);
  }
  std::string part() const override { return rotor_part(*model_); }
  void load_part(const std::string& part, const std::string& what) override {
    load_rotor_part(part, what, *model_);
  }
  void start_trim(const Scenario& s) override { hold_.emplace(s, *model_); }
  void evaluate_trim(const TrimPointSpec& p, long long eval_id, const RotorHeld*,
                     const std::string& run_id, heliflex::TrimEvaluation& eval) override {
    to_idl(hold_->evaluate(p, eval_id), run_id, eval_id, eval);
  }
  void fly_from_trim(const Scenario&, const Scenario&, const TrimSolution&) override {
    model_->set_time_offset(hold_->time_s());  // the rotor of the trim, on its own clock
  }

 private:
  std::unique_ptr<RotorModel> model_;
  RotorOutput out_;  // reused every step
  std::optional<RotorTrimHold> hold_;
};

class AirframeRole final : public RoleModel {
 public:
  explicit AirframeRole(const Scenario& s)
      : model_(make_airframe_model(s)), ground_elevation_m_(s.ground_elevation_m) {}
  bool write_initial(StepOutputs& out, const std::string& run_id, double t0) override {
    // A resumed or restarted run, or one from a saved trim, starts from the part's sample.
    if (!part_loaded_) current_ = model_->initial_state(t0);
    output<AirframeSample>(out).write(current_, run_id);
    return true;
  }
  void step(const StepInputs& in, StepOutputs& out, const std::string& run_id, std::int64_t k,
            double t, double dt) override {
    current_ =
        model_->step(*input<ControlSample>(in, k), *input<RotorLoadsSample>(in, k), k, t, dt);
    if (!all_finite(current_)) throw DivergedError(k, t, "the airframe's state is");
    output<AirframeSample>(out).write(current_, run_id);
    // Published first, so that every observer has the contact step.
    if (on_ground(current_.position[2], ground_elevation_m_))
      throw ground_contact(current_.position[2], ground_elevation_m_, current_.step, current_.t);
  }
  std::string part() const override { return airframe_part(*model_, current_); }
  void load_part(const std::string& part, const std::string& what) override {
    load_airframe_part(part, what, *model_, current_);
    part_loaded_ = true;
  }
  void start_trim(const Scenario& s) override { hold_.emplace(s); }
  void evaluate_trim(const TrimPointSpec& p, long long eval_id, const RotorHeld* rotor,
                     const std::string& run_id, heliflex::TrimEvaluation& eval) override {
    const AirframeHeld h = hold_->evaluate(p, *rotor);
    tail_inflow_ = h.tail_inflow;
    last_rotor_ = *rotor;
    to_idl(h, run_id, eval_id, eval);
  }
  void complete_trim(TrimSolution& t) const override {
    // The flight starts from the last evaluation: its settled tail inflow and rotor loads.
    t.tail_inflow = tail_inflow_;
    t.rotor_force = last_rotor_.force;
    t.rotor_moment = last_rotor_.moment;
  }
  void fly_from_trim(const Scenario& trimmed, const Scenario& flight,
                     const TrimSolution& t) override {
    model_ = make_trimmed_airframe(trimmed, flight, t);
    ground_elevation_m_ = flight.ground_elevation_m;
  }

 private:
  std::unique_ptr<AirframeModel> model_;
  double ground_elevation_m_;
  AirframeSample current_;    // the state last written (step k+1 after step k)
  bool part_loaded_ = false;  // current_ came from a checkpoint part
  std::optional<AirframeTrimHold> hold_;
  double tail_inflow_ = 0;
  RotorHeld last_rotor_;  // the rotor's answer of the last evaluation (the flight's start)
};

}  // namespace

std::unique_ptr<RoleModel> make_role_model(Role role, const Scenario& s) {
  switch (role) {
    case Role::kControls:
      return std::make_unique<ControlsRole>(s);
    case Role::kRotor:
      return std::make_unique<RotorRole>(s);
    case Role::kAirframe:
      return std::make_unique<AirframeRole>(s);
  }
  throw std::logic_error("no such role");
}

}  // namespace heliflex::dds::role_shell
