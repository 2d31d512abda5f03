// The three stepped roles of a run: the interfaces every model of a role implements (the rotor
// and airframe model libraries, the two-mass system) and the shells call. Their data
// dependencies (docs/DESIGN.md §3):
//
//   controls(k)  = Controls.inputs(k, t_k)                      no inputs from other models
//                  (with controls.scas: and airframe(k), for rate feedback)
//   loads(k)     = Rotor.step(controls(k), airframe(k))         then rotor states -> t_k+1
//   airframe(k+1)= Airframe.step(controls(k), loads(k))         RK4 with loads(k) held
//
// Rotor loads feed straight through from airframe(k) and controls(k); the airframe state at
// k+1 depends on loads(k). This fixed Gauss-Seidel order makes every run deterministic, and the
// in-process harness and the distributed services call exactly these functions in this order.
//
// State (docs/DESIGN.md §7): save_state writes everything a model carries from one step to the
// next, load_state puts it back into a model built from the same scenario, after which the
// model's steps are bit for bit those of the model that saved it. Parameters are not saved (they
// come from the scenario); scratch that a step overwrites before reading is not saved.
#pragma once

#include <memory>
#include <string>

#include "heliflex/messages.hpp"
#include "heliflex/scenario.hpp"
#include "heliflex/state_archive.hpp"

namespace heliflex {

class ControlsModel {
 public:
  virtual ~ControlsModel() = default;
  virtual ControlSample inputs(std::int64_t step, double t) = 0;
  // Live controls (controls.source: live) fly the pilot's newest valid input: the shell passes
  // it in before each step it releases (none yet, or stale: it passes nothing and the last is
  // held; the scenario's controls.trim before the first).
  virtual bool live() const { return false; }
  virtual void set_pilot(const PilotSample& /*p*/) {}
  // Controls with feedback (controls.scas) take the airframe state of step k before their
  // inputs for step k: in process and over DDS alike (the controls then wait for it).
  virtual bool needs_airframe() const { return false; }
  virtual void set_airframe(const AirframeSample& /*state*/) {}
  virtual void save_state(StateWriter& w) const = 0;
  virtual void load_state(StateReader& r) = 0;
};

class RotorModel {
 public:
  virtual ~RotorModel() = default;
  // Loads at t (step k) from the inputs of step k, then advances the rotor states to t + dt.
  // `out` is preallocated by the caller and reused every step (no allocation in a step).
  virtual void step(const ControlSample& controls, const AirframeSample& airframe, std::int64_t k,
                    double t, double dt, RotorOutput& out) = 0;
  virtual RotorOutput make_output() const = 0;  // sized for this model
  // A rotor carried over from a trim keeps its own clock (its azimuth): the run's t = 0 is
  // its internal time `offset_s`.
  virtual void set_time_offset(double /*offset_s*/) {}
  // "" while the last step's rotor state is inside the model's validity; else what left it (the
  // quantity, its value and the limit), and the run ends with rotor_left_validity (errors.hpp).
  virtual std::string validity_problem() const { return {}; }
  virtual void save_state(StateWriter& w) const = 0;
  virtual void load_state(StateReader& r) = 0;
};

class AirframeModel {
 public:
  virtual ~AirframeModel() = default;
  virtual AirframeSample initial_state(double t0) = 0;
  // Integrates from t (step k) to t + dt with the rotor loads of step k held; returns state k+1.
  virtual AirframeSample step(const ControlSample& controls, const RotorLoadsSample& loads,
                              std::int64_t k, double t, double dt) = 0;
  virtual void save_state(StateWriter& w) const = 0;
  virtual void load_state(StateReader& r) = 0;
};

}  // namespace heliflex
