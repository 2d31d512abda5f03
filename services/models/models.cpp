// The model of each lockstep role for a scenario (heliflex/models.hpp): the two-mass
// verification system, or the Bo 105 (elastic rotor, rigid-body airframe, scheduled controls).
#include "heliflex/models.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

#include "heliflex/airframe/airframe_role.hpp"
#include "heliflex/bo105_system.hpp"
#include "heliflex/control_schedule.hpp"
#include "heliflex/data_dir.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/pilot_controls.hpp"
#include "heliflex/recorder.hpp"
#include "heliflex/rotor/rotor_role.hpp"
#include "heliflex/two_mass.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {
namespace {

class ScheduledControls final : public ControlsModel {
 public:
  explicit ScheduledControls(ControlSchedule s) : s_(std::move(s)) {}
  ControlSample inputs(std::int64_t step, double t) override {
    return evaluate_schedule(s_, step, t);
  }
  // A function of the step and time alone.
  void save_state(StateWriter&) const override {}
  void load_state(StateReader&) override {}

 private:
  ControlSchedule s_;
};

// controls.source: live. The blade angles of the newest pilot input through the aircraft's
// control travel, about the scenario's controls.trim (after a trim, the trim's controls).
class LiveControls final : public ControlsModel {
 public:
  LiveControls(ControlTravel travel, ControlSample trim)
      : travel_(travel), trim_(trim), current_(trim) {}
  bool live() const override { return true; }
  void set_pilot(const PilotSample& p) override { current_ = blade_angles(travel_, trim_, p); }
  ControlSample inputs(std::int64_t step, double t) override {
    ControlSample c = current_;
    c.step = step;
    c.t = t;
    return c;
  }
  void save_state(StateWriter& w) const override { w("pilot_controls", current_); }
  void load_state(StateReader& r) override { r("pilot_controls", current_); }

 private:
  ControlTravel travel_;
  ControlSample trim_, current_;
};

// controls.source: replay. A recorded run's controls, step by step, exactly as they were flown.
class ReplayControls final : public ControlsModel {
 public:
  ReplayControls(std::vector<ControlSample> rows) : rows_(std::move(rows)) {}
  ControlSample inputs(std::int64_t step, double /*t*/) override {
    return rows_.at(static_cast<std::size_t>(step));
  }
  void save_state(StateWriter&) const override {}  // the recorded rows are read again
  void load_state(StateReader&) override {}

 private:
  std::vector<ControlSample> rows_;
};

// controls.scas: rate damping on top of the schedule or the pilot, from the airframe state of
// the same step. Engaged as the scenario says, then as a live pilot's scas_on button says.
class ScasControls final : public ControlsModel {
 public:
  ScasControls(std::unique_ptr<ControlsModel> inner, ScasParams p)
      : inner_(std::move(inner)), p_(p) {}
  bool live() const override { return inner_->live(); }
  void set_pilot(const PilotSample& p) override {
    engaged_ = p.scas_on;
    inner_->set_pilot(p);
  }
  bool needs_airframe() const override { return true; }
  void set_airframe(const AirframeSample& a) override { rates_ = a.rates; }
  ControlSample inputs(std::int64_t step, double t) override {
    ControlSample c = inner_->inputs(step, t);
    if (engaged_) add_scas(p_, rates_, c);
    return c;
  }
  void save_state(StateWriter& w) const override {
    w("scas_engaged", engaged_);
    w("scas_rates", rates_);
    inner_->save_state(w);
  }
  void load_state(StateReader& r) override {
    r("scas_engaged", engaged_);
    r("scas_rates", rates_);
    inner_->load_state(r);
  }

 private:
  std::unique_ptr<ControlsModel> inner_;
  ScasParams p_;
  bool engaged_ = true;
  Vec3 rates_{};
};

}  // namespace

rotor::RotorFidelity rotor_fidelity(const Scenario& s) {
  const YamlFields top(s.root, s.file, scenario_schema());
  rotor::RotorFidelity f;
  if (const auto fd = top.optional_child("fidelity")) {
    fd->only_keys();
    f.modes_per_dof = static_cast<int>(fd->integer("modes_per_dof"));
    f.elements = static_cast<int>(fd->integer("elements"));
    if (fd->has("modal_damping")) f.modal_damping = fd->number("modal_damping");
    f.hub_accelerations = fd->boolean("hub_accelerations");
    f.cosine_spacing = fd->choice("element_spacing") == "cosine";
    f.backward_difference_rates = fd->choice("elastic_rates") == "backward_difference";
    if (fd->has("blade_load_stations")) f.load_stations = fd->numbers("blade_load_stations");
    // Peters-He by a named state count or explicitly (custom).
    const std::string states = fd->choice("inflow_states");
    if (states == "custom") {
      f.inflow_harmonics = static_cast<int>(fd->integer("inflow_harmonics"));
      f.inflow_radial_power = static_cast<int>(fd->integer("inflow_radial_power"));
      if (f.inflow_radial_power < f.inflow_harmonics)
        throw ConfigError(
            s.file, "fidelity.inflow_radial_power",
            "must be at least inflow_harmonics (" + std::to_string(f.inflow_harmonics) + ")");
    } else if (states != "uniform") {
      if (fd->has("inflow_harmonics") || fd->has("inflow_radial_power"))
        throw ConfigError(s.file, "fidelity.inflow_harmonics",
                          "only with inflow_states: custom (a named count fixes them)");
      const auto hp = rotor::PetersHeInflow::for_state_count(std::stoi(states));
      f.inflow_harmonics = hp.first;
      f.inflow_radial_power = hp.second;
    }
    f.wake_curvature = fd->choice("wake_distortion") == "curvature";
    if (fd->has("wake_curvature_kr")) {
      if (!f.wake_curvature)
        throw ConfigError(s.file, "fidelity.wake_curvature_kr",
                          "only with wake_distortion: curvature");
      f.wake_curvature_kr = fd->number("wake_curvature_kr");
    }
    f.unsteady_aero = fd->boolean("unsteady_aero");
  }
  return f;
}

Eigen::Vector3d flight_path_velocity(const Scenario& s) {
  const auto f = YamlFields(s.root, s.file, scenario_schema()).child("flight");
  const double V = f.number("speed_kt") * 0.514444;
  const double gamma = f.number("climb_angle_deg") * M_PI / 180;
  const double beta = f.number("sideslip_deg") * M_PI / 180;
  return Eigen::Vector3d(V * std::cos(gamma) * std::cos(beta), V * std::cos(gamma) * std::sin(beta),
                         -V * std::sin(gamma));
}

airframe::AirframeState initial_airframe(const Scenario& s) {
  const YamlFields top(s.root, s.file, scenario_schema());
  airframe::AirframeState st;
  if (const auto f = top.optional_child("flight")) {
    f->only_keys();
    f->number("turn_rate_deg_s");  // only 0: steady turns are not built
    const double pitch = f->number("pitch_deg") * M_PI / 180;
    const double roll = f->number("roll_deg") * M_PI / 180;
    st.attitude = airframe::from_euler(roll, pitch, 0.0);
    // Flight-path velocity in earth axes, into body axes.
    st.velocity = st.attitude.conjugate() * flight_path_velocity(s);
    st.position = Eigen::Vector3d(0, 0, -f->number("altitude_m"));
  }
  return st;
}

rotor::RotorInstallation rotor_installation(const Scenario& s) {
  rotor::RotorInstallation inst = rotor::load_rotor_installation(aircraft_file(s));
  const Atmosphere a = flight_atmosphere(s);
  inst.air_density = a.density_kg_m3;
  inst.speed_of_sound = a.speed_of_sound_m_s;
  return inst;
}

airframe::AirframeParams airframe_params(const Scenario& s) {
  airframe::AirframeParams p = airframe::load_aircraft_file(aircraft_file(s));
  p.air_density = flight_atmosphere(s).density_kg_m3;
  return p;
}

namespace {
std::unique_ptr<ControlsModel> make_open_loop_controls(const Scenario& s) {
  const YamlFields top(s.root, s.file, scenario_schema());
  ControlSchedule sched;
  if (const auto c = top.optional_child("controls")) sched = parse_control_schedule(*c);
  switch (sched.source) {
    case ControlSource::kSchedule:
      break;
    case ControlSource::kLive:
      return std::make_unique<LiveControls>(load_control_travel(aircraft_file(s)), sched.trim);
    case ControlSource::kReplay: {
      std::vector<ControlSample> rows = read_controls_csv(sched.replay_file);
      if (static_cast<long long>(rows.size()) < s.n_steps)
        throw ConfigError(
            s.file, "controls.replay_file",
            fmt::format("{} has {} steps, this run {}", sched.replay_file, rows.size(), s.n_steps));
      // The steps' times must be this run's (same dt): t_k = k dt as every process computes it.
      for (long long k = 0; k < s.n_steps; ++k) {
        const double t = static_cast<double>(k) * s.dt_s;
        if (std::abs(rows[static_cast<std::size_t>(k)].t - t) > 1e-9 * std::max(1.0, t))
          throw ConfigError(
              s.file, "controls.replay_file",
              fmt::format("{} step {} is at t = {} s, this run's at {} s (another "
                          "run.dt_s?)",
                          sched.replay_file, k, rows[static_cast<std::size_t>(k)].t, t));
      }
      return std::make_unique<ReplayControls>(std::move(rows));
    }
  }
  return std::make_unique<ScheduledControls>(std::move(sched));
}
}  // namespace

std::unique_ptr<ControlsModel> make_controls_model(const Scenario& s) {
  auto c = make_open_loop_controls(s);
  if (!s.scas) return c;
  return std::make_unique<ScasControls>(std::move(c), load_scas(aircraft_file(s)));
}

std::unique_ptr<RotorModel> make_rotor_model(const Scenario& s) {
  if (s.system == "verification_two_mass") return make_two_mass_rotor(parse_two_mass(s));
  const rotor::RotorInstallation inst = rotor_installation(s);
  const rotor::RotorFidelity fid = rotor_fidelity(s);
  const rotor::BladeDefinition blade = rotor::load_blade_file(inst.blade_file);
  for (std::size_t i = 0; i < fid.load_stations.size(); ++i)
    if (!(fid.load_stations[i] > blade.root_offset))
      throw ConfigError(s.file, "fidelity.blade_load_stations[" + std::to_string(i) + "]",
                        fmt::format("value {} is not outside the blade's root offset; allowed "
                                    "({}, 1] ({})",
                                    fid.load_stations[i], blade.root_offset, inst.blade_file));
  return std::make_unique<rotor::RotorRole>(inst, fid, s.dt_s);
}

std::unique_ptr<AirframeModel> make_airframe_model(const Scenario& s) {
  if (s.system == "verification_two_mass") return make_two_mass_airframe(parse_two_mass(s));
  return std::make_unique<airframe::RigidBodyAirframe>(airframe_params(s), initial_airframe(s));
}

}  // namespace heliflex
