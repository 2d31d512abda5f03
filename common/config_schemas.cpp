// The schemas of heliflex's configuration files: the single list of every key, its type, unit,
// range, default and meaning (heliflex/schema.hpp). Parsers read through them; deploy/README.md's
// key tables are these tables (SchemaDocs.* fails when they differ).
#include "heliflex/scenario.hpp"
#include "heliflex/schema.hpp"

namespace heliflex {
namespace {

void fill_scenario(Schema& s) {
  s.text("name", "a title for people (the run folder is named after the file)").when_absent("none");
  s.text("description", "free text").when_absent("none");
  s.choice("system", {"verification_two_mass", "bo105"},
           "what is flown: the two-mass verification system or the Bo 105 helicopter")
      .req();
  s.text("aircraft",
         "bo105: the aircraft file, as given or in the data folder's aircraft/ (the installed "
         "tree's, or HELIFLEX_DATA_DIR)")
      .when_absent("required for bo105");

  s.section("run", "time step, length and pacing").req();
  s.number("run.dt_s", 1e-5, 0.1, "s", "time step").req();
  s.number("run.duration_s", 0, 1e5, "s", "simulated time (1 to 1e9 steps of dt_s)").req();
  s.choice("run.pacing", {"as_fast_as_possible", "real_time", "factor"},
           "wall-clock pacing of the steps")
      .def_text("as_fast_as_possible");
  s.number("run.real_time_factor", 1e-3, 1e3, "",
           "pacing factor: simulated seconds per wall-clock second")
      .when_absent("required with pacing factor");
  s.integer("run.window_steps", 1, 64, "steps granted ahead of the slowest service").def(16);
  s.number("run.max_lag_s", 0.001, 3600, "s",
           "paced runs: end the run when this far behind the wall clock")
      .when_absent("never");
  s.integer("run.require_monitors", 0, kMaxRequiredMonitors,
            "observers the distributed run waits for before its first step")
      .def(0);
  s.integer("run.restart_on_fault", 0, kMaxRestarts,
            "distributed runs: service deaths survived by restarting the service from the last "
            "checkpoint (needs --checkpoint-every-s)")
      .def(0);

  s.section("deadlines", "how long the supervisor waits for each peer");
  s.number("deadlines.discovery_s", 0.1, 600, "s", "every service found").def(20);
  s.number("deadlines.configure_s", 0.1, 600, "s", "every service configured").def(20);
  s.number("deadlines.step_s", 0.2, 600, "s", "one step's outputs").def(1.5);
  s.number("deadlines.liveliness_s", 0.3, 600, "s", "a silent service is taken as dead").def(1.0);
  s.number("deadlines.trim_evaluation_s", 0.5, 3600, "s", "one distributed trim evaluation")
      .def(120);

  s.section("verification", "verification_two_mass: two masses on a spring, force on mass 1");
  s.number("verification.mass1_kg", 1e-3, 1e6, "kg", "mass 1").when_absent("required");
  s.number("verification.mass2_kg", 1e-3, 1e6, "kg", "mass 2").when_absent("required");
  s.number("verification.stiffness_n_m", 0, 1e9, "N/m", "spring stiffness").when_absent("required");
  s.number("verification.x1_m", -1e3, 1e3, "m", "initial position of mass 1").def(0);
  s.number("verification.v1_m_s", -1e3, 1e3, "m/s", "initial velocity of mass 1").def(0);
  s.number("verification.x2_m", -1e3, 1e3, "m", "initial position of mass 2").def(0);
  s.number("verification.v2_m_s", -1e3, 1e3, "m/s", "initial velocity of mass 2").def(0);

  s.section("flight", "bo105: the flight condition and the air");
  s.number("flight.speed_kt", -50, 200, "kt", "flight-path speed").def(0);
  s.number("flight.climb_angle_deg", -30, 30, "deg", "flight-path angle, up positive").def(0);
  s.number("flight.sideslip_deg", -30, 30, "deg", "sideslip, wind from the right positive").def(0);
  s.number("flight.turn_rate_deg_s", 0, 0, "deg/s", "steady turns are not built: only 0").def(0);
  s.number("flight.altitude_m", 0, 6000, "m", "ISA altitude of the air and the start").def(0);
  s.number("flight.ground_elevation_m", -500, 6000, "m",
           "flat ground: a flight that starts above it and comes down to it ends there (one "
           "that starts at or below it flies without ground)")
      .def(0);
  s.number("flight.isa_temperature_offset_k", -50, 50, "K",
           "ISA + dT: the standard pressure, the temperature shifted")
      .def(0);
  s.number("flight.air_density_kg_m3", 0.1, 2.0, "kg/m^3", "replaces the ISA density")
      .when_absent("the ISA density");
  s.number("flight.pitch_deg", -30, 30, "deg", "initial pitch attitude (a trim replaces it)")
      .def(0);
  s.number("flight.roll_deg", -30, 30, "deg", "initial roll attitude (a trim replaces it)").def(0);

  s.section("flight.origin",
            "where the run's flat earth lies on the WGS-84 ellipsoid (heliflex-bridge's "
            "FlightGear and DIS outputs; docs in deploy/README.md)");
  s.number("flight.origin.latitude_deg", -85, 85, "deg", "geodetic latitude of the run's origin")
      .def(37.618972);
  s.number("flight.origin.longitude_deg", -180, 180, "deg", "longitude of the run's origin, east +")
      .def(-122.374889);
  s.number("flight.origin.heading_deg", -360, 360, "deg", "true heading of the run's x axis")
      .def(0);
  s.number("flight.origin.elevation_m", -500, 9000, "m",
           "height above the ellipsoid of the run's z = 0 (its sea level)")
      .def(0);

  s.section("fidelity", "bo105: the rotor model's resolution and options");
  s.integer("fidelity.modes_per_dof", 1, 12, "blade modes per degree of freedom").def(3);
  s.integer("fidelity.elements", 4, 100, "aerodynamic elements per blade").def(20);
  s.choice("fidelity.element_spacing", {"uniform", "cosine"}, "element spacing along the span")
      .def_text("uniform");
  s.choice("fidelity.inflow_states", {"uniform", "15", "33", "47", "62", "96", "custom"},
           "uniform inflow, or Peters-He with this many states (custom: the two keys below)")
      .def_text("uniform");
  s.integer("fidelity.inflow_harmonics", 0, 12, "custom Peters-He: highest harmonic")
      .when_absent("required with custom");
  s.integer("fidelity.inflow_radial_power", 0, 20,
            "custom Peters-He: highest radial power (at least inflow_harmonics)")
      .when_absent("required with custom");
  s.choice("fidelity.wake_distortion", {"none", "curvature"},
           "curvature: wake curvature on the inflow, a reconstruction of Zhao-Prasad-Peters "
           "(docs/DESIGN.md section 4)")
      .def_text("none");
  s.number("fidelity.wake_curvature_kr", 0, 3, "",
           "wake_distortion curvature: the curvature gain K_R")
      .when_absent("1.5 to 20 kt equivalent airspeed, linear to 0 at 40 kt");
  s.boolean("fidelity.unsteady_aero", false, "Leishman-Beddoes unsteady aerodynamics");
  s.number("fidelity.modal_damping", 0, 0.5, "",
           "structural damping ratio of every mode, in place of the blade file's")
      .when_absent("the blade file's structural_damping");
  s.boolean("fidelity.hub_accelerations", true,
            "the airframe's accelerations in the blade kinematics, the rigid rotor's inertia in "
            "the airframe's (services/rotor/README.md)");
  s.numbers("fidelity.blade_load_stations", 0, 1, "r/R",
            "stations of the recorded blade loads (each above the root offset)")
      .items(1, 20)
      .when_absent("0.144, 0.40, 0.57");
  s.choice("fidelity.elastic_rates", {"convolution", "backward_difference"},
           "modal rates from the finite-difference convolution or a backward difference")
      .def_text("convolution");

  s.section("trim", "bo105: the trim before the flight");
  s.choice("trim.type", {"none", "free_flight", "wind_tunnel"},
           "free flight (the six equilibria) or the wind tunnel's rotor (thrust and hub moments)")
      .def_text("none");
  s.integer("trim.max_iterations", 1, 200, "free_flight: Newton iterations").def(25);
  s.text("trim.from",
         "a saved trim (a trimmed run's trim.ckpt, for the same aircraft, flight, fidelity, trim "
         "and run.dt_s): flown from without trimming again")
      .when_absent("none: the trim is run");
  s.number("trim.advance_ratio", 0, 0.5, "", "wind_tunnel: advance ratio")
      .when_absent("required for wind_tunnel");
  s.number("trim.shaft_angle_deg", -20, 20, "deg", "wind_tunnel: shaft angle, aft positive")
      .when_absent("required for wind_tunnel");
  s.number("trim.thrust_coefficient", 1e-4, 0.02, "", "wind_tunnel: thrust coefficient C_T")
      .when_absent("required for wind_tunnel");
  s.number("trim.hub_moment_x_nm", -1e5, 1e5, "N m", "wind_tunnel: rolling hub moment").def(0);
  s.number("trim.hub_moment_y_nm", -1e5, 1e5, "N m", "wind_tunnel: pitching hub moment").def(0);
  s.boolean("derivatives", false,
            "stability and control derivatives about the trim (needs trim.type free_flight)");

  s.section("controls", "the controls service: scheduled, live or replayed inputs");
  s.choice("controls.source", {"schedule", "live", "replay"},
           "schedule (trim and inputs below), live (PilotInput; paced bo105 runs), replay (a "
           "recorded controls.csv)")
      .def_text("schedule");
  s.section("controls.trim", "the controls held when no input acts (a trim replaces them)");
  s.number("controls.trim.theta0_deg", -10, 30, "deg", "collective pitch").def(0);
  s.number("controls.trim.theta1s_deg", -20, 20, "deg", "longitudinal cyclic").def(0);
  s.number("controls.trim.theta1c_deg", -20, 20, "deg", "lateral cyclic").def(0);
  s.number("controls.trim.theta0tr_deg", -30, 30, "deg", "tail rotor collective").def(0);
  for (int i = 0; i < 4; ++i)
    s.number("controls.trim.aux" + std::to_string(i), -1e9, 1e9, "SI",
             "auxiliary channel " + std::to_string(i) + " (verification: aux0 is the force, N)")
        .def(0);
  s.list("controls.inputs", "schedule: input shapes added to the trim");
  s.choice("controls.inputs[].control",
           {"theta0", "theta1s", "theta1c", "theta0tr", "aux0", "aux1", "aux2", "aux3"},
           "the channel")
      .req();
  s.choice("controls.inputs[].shape", {"step", "doublet", "3211", "pulse"},
           "step; pulse (w); doublet (+w, -w); 3211 (+3w, -2w, +w, -w)")
      .req();
  s.number("controls.inputs[].start_s", 0, 1e5, "s", "start time").req();
  s.number("controls.inputs[].width_s", 1e-3, 1e4, "s", "width w").def(1.0);
  s.number("controls.inputs[].amplitude_deg", -20, 20, "deg", "amplitude of a pitch channel")
      .when_absent("required for pitch channels");
  s.number("controls.inputs[].amplitude", -1e9, 1e9, "SI", "amplitude of an aux channel")
      .when_absent("required for aux channels");
  s.number("controls.stale_input_s", 0.01, 60, "s",
           "live: a pilot input older than this is stale (the last is held)")
      .def(0.5);
  s.text("controls.replay_file", "replay: a recorded controls.csv (this host's path)")
      .when_absent("required for replay");
  s.boolean("controls.scas", false,
            "bo105, schedule or live: rate damping with the aircraft file's SCAS gains");
}

void fill_aircraft(Schema& s) {
  auto position = [&s](const std::string& p, const std::string& what) {
    s.section(p, what + ", from the CG in fuselage axes (x forward, y right, z down)").req();
    for (const char* c : {"x", "y", "z"}) s.number(p + "." + c, -50, 50, "m", c).req();
  };
  auto surface = [&s, &position](const std::string& p, const std::string& what) {
    s.section(p, what).req();
    s.number(p + ".area_m2", 0, 100, "m^2", "area").req();
    position(p + ".position_m", "aerodynamic centre");
    s.number(p + ".incidence_rad", -0.5, 0.5, "rad", "incidence").def(0);
    s.number(p + ".lift_slope", 0.1, 10, "1/rad", "lift-curve slope").req();
    s.number(p + ".cl_max", 0.1, 3, "", "lift coefficient at stall").req();
    s.number(p + ".cd0", 0, 1, "", "profile drag coefficient").def(0.01);
  };
  s.section("airframe", "the fuselage, empennage and tail rotor (services/airframe)").req();
  s.number("airframe.mass_kg", 10, 1e5, "kg", "mass").req();
  s.section("airframe.inertia_kg_m2", "inertia about the CG, body axes").req();
  s.number("airframe.inertia_kg_m2.ixx", 1, 1e7, "kg m^2", "roll inertia").req();
  s.number("airframe.inertia_kg_m2.iyy", 1, 1e7, "kg m^2", "pitch inertia").req();
  s.number("airframe.inertia_kg_m2.izz", 1, 1e7, "kg m^2", "yaw inertia").req();
  s.number("airframe.inertia_kg_m2.ixz", -1e7, 1e7, "kg m^2",
           "product of inertia (ixz^2 < ixx izz)")
      .def(0);
  s.number("airframe.htail_downwash_factor", 0, 2, "",
           "main rotor downwash at the stabiliser, in units of the rotor's induced velocity")
      .def(0);
  s.number("airframe.fuselage_downwash_factor", 0, 2, "",
           "main rotor downwash on the fuselage, in units of the rotor's induced velocity")
      .def(0);
  s.number("airframe.main_rotor_radius_m", 0.1, 50, "m", "main rotor radius (for the downwash)")
      .def(4.91);
  s.section("airframe.fuselage", "fuselage loads: cubic fits in incidence at ref_speed_m_s").req();
  s.number("airframe.fuselage.ref_speed_m_s", 1, 200, "m/s", "the fits' reference speed").req();
  for (const char* c : {"x_n", "y_n", "z_n", "m_nm", "n_nm"})
    s.numbers(std::string("airframe.fuselage.") + c, -1e7, 1e7,
              c[0] == 'm' || c[0] == 'n' ? "N m" : "N",
              std::string("force or moment fit [c0, c1, c2, c3] (") + c + ")")
        .items(4, 4)
        .req();
  s.number("airframe.fuselage.fit_limit_deg", 1, 45, "deg", "incidence where the fits end").def(20);
  s.number("airframe.fuselage.frontal_area_m2", 0, 100, "m^2", "frontal area").req();
  s.number("airframe.fuselage.plan_area_m2", 0, 200, "m^2", "plan area").req();
  s.number("airframe.fuselage.side_area_m2", 0, 200, "m^2", "side area").req();
  s.number("airframe.fuselage.extra_flat_plate_m2", 0, 20, "m^2",
           "equivalent flat plate added to the fits' drag")
      .def(0);
  surface("airframe.horizontal_stabiliser", "horizontal stabiliser");
  surface("airframe.vertical_fin", "vertical fin");
  s.section("airframe.tail_rotor", "the tail rotor (Bailey's linear theory)").req();
  s.number("airframe.tail_rotor.radius_m", 0.05, 10, "m", "radius").req();
  s.integer("airframe.tail_rotor.blades", 1, 12, "blades").req();
  s.number("airframe.tail_rotor.chord_m", 0.01, 2, "m", "chord").req();
  s.number("airframe.tail_rotor.omega_rad_s", 1, 2000, "rad/s", "rotor speed").req();
  s.number("airframe.tail_rotor.lift_slope", 0.1, 10, "1/rad", "lift-curve slope").req();
  s.number("airframe.tail_rotor.delta0", 0, 0.1, "", "profile drag coefficient").req();
  position("airframe.tail_rotor.position_m", "hub");

  s.section("rotor", "the main rotor's installation (services/rotor)").req();
  s.text("rotor.blade", "the blade file, relative to this file").req();
  s.text("rotor.airfoil", "the aerofoil table (C81), relative to this file").req();
  s.integer("rotor.blades", 2, 8, "number of blades").req();
  s.number("rotor.omega_rad_s", 1, 500, "rad/s", "rotor speed").req();
  s.number("rotor.precone_rad", -0.2, 0.2, "rad", "precone").def(0);
  s.number("rotor.shaft_tilt_rad", -0.3, 0.3, "rad", "forward shaft tilt").def(0);
  s.number("rotor.hub_height_m", -10, 10, "m", "hub above the CG").req();
  s.number("rotor.cg_ahead_of_hub_m", -10, 10, "m", "CG ahead of the shaft").def(0);

  s.section("controls", "live controls: each control's blade angles at the ends of its travel")
      .when_absent("needed by live controls");
  s.choice("controls.centre", {"trim", "absolute"},
           "trim: the centred stick flies the trim, the travel is about it; absolute: the "
           "angles are the blade angles")
      .req();
  auto travel = [&s](const std::string& c, double lo, double hi, const std::string& what) {
    s.section("controls." + c, what).req();
    s.number("controls." + c + ".at_min", lo, hi, "deg", "blade angle at the travel's minimum")
        .req();
    s.number("controls." + c + ".at_max", lo, hi, "deg", "blade angle at the travel's maximum")
        .req();
  };
  travel("collective_deg", -10, 30, "collective lever 0..1 to theta0");
  travel("longitudinal_deg", -20, 20, "longitudinal stick -1..1 to theta1s");
  travel("lateral_deg", -20, 20, "lateral stick -1..1 to theta1c");
  travel("pedals_deg", -30, 30, "pedals -1..1 to theta0tr");
  s.section("controls.scas", "rate damping (a scenario's controls.scas)")
      .when_absent("needed by controls.scas");
  for (const char* a : {"pitch", "roll", "yaw"}) {
    const std::string p = std::string("controls.scas.") + a;
    s.section(p, std::string(a) + " rate damper").req();
    s.number(p + ".gain_deg_per_deg_s", 0, 2, "deg/(deg/s)", "blade angle per body rate").req();
    s.number(p + ".authority_deg", 0, 10, "deg", "the damper's limit").req();
  }
}

void fill_blade(Schema& s) {
  s.text("name", "a title for people").when_absent("none");
  s.text("description", "free text").when_absent("none");
  s.text("provenance", "where the data come from, and what is assumed").when_absent("none");
  s.number("radius", 0.1, 100, "m", "rotor radius R").req();
  s.number("root_offset", 0, 0.5, "r/R", "structural root (hinge or clamp)").req();
  s.choice("hub", {"hingeless", "hinged", "spring_hinged"}, "the blade's root condition").req();
  s.number("flap_spring", 0, 1e9, "N m/rad", "spring_hinged: flap hinge spring")
      .when_absent("required for spring_hinged");
  s.number("lag_spring", 0, 1e9, "N m/rad", "spring_hinged: lag hinge spring")
      .when_absent("required for spring_hinged");
  s.number("pitch_control_stiffness", 1, 1e12, "N m/rad", "pitch link stiffness")
      .also({"infinite"})
      .def_text("infinite");
  s.number("omega", 0, 1e4, "rad/s", "nominal rotor speed of the modal analysis").def(44.4);
  s.section("structural_damping",
            "structural damping ratio of the rotating modes, per degree of freedom")
      .when_absent("undamped");
  for (const char* dof : {"flap", "lag", "torsion"})
    s.numbers(std::string("structural_damping.") + dof, 0, 0.5, "",
              std::string("damping ratio of each ") + dof +
                  " mode from the first (fraction of critical); later modes take the last")
        .items(1, 64)
        .when_absent("0");
  s.list("stations", "spanwise properties, increasing in r, linear in between").req();
  s.number("stations[].r", 0, 1, "r/R", "station (at or above root_offset)").req();
  s.number("stations[].mass", 1e-6, 1e5, "kg/m", "mass per length").req();
  s.number("stations[].ei_flap", 1e-6, 1e12, "N m^2", "flapwise bending stiffness").req();
  s.number("stations[].ei_lag", 1e-6, 1e12, "N m^2", "lagwise bending stiffness").req();
  s.number("stations[].gj", 1e-6, 1e12, "N m^2", "torsional stiffness").req();
  s.number("stations[].polar_inertia", 1e-9, 1e5, "kg m", "polar mass inertia per length").req();
  s.number("stations[].cg_offset", -10, 10, "m", "CG aft of the elastic axis").def(0);
  s.number("stations[].twist", -1, 1, "rad", "built-in twist").def(0);
  s.number("stations[].chord", 1e-3, 10, "m", "chord").req();
}

void fill_stick(Schema& s) {
  for (const char* c : {"collective", "longitudinal", "lateral", "pedals"}) {
    const std::string p = c;
    s.section(p, p + " from a device axis").when_absent("centred");
    s.integer(p + ".axis", 0, 255, "SDL axis index").req();
    s.boolean(p + ".invert", false, "reverse the axis (SDL: -1 is full up, left, forward)");
    s.number(p + ".dead_band", 0, 0.5, "", "travel about the centre read as centred").def(0);
    s.number(p + ".expo", 0, 1, "", "softer about the centre: (1-e) x + e x^3").def(0);
  }
  s.section("buttons", "device buttons").when_absent("none");
  s.integer("buttons.trim_release", -1, 255, "trim release button (-1: none)").def(-1);
  s.integer("buttons.scas_toggle", -1, 255, "button toggling the SCAS (-1: none)").def(-1);
  s.boolean("buttons.scas_initially_on", false, "the SCAS button's state at the start");
}

}  // namespace

const Schema& scenario_schema() {
  static const Schema s("scenario", "heliflex scenario file", fill_scenario);
  return s;
}
const Schema& aircraft_schema() {
  static const Schema s("aircraft", "heliflex aircraft file", fill_aircraft);
  return s;
}
const Schema& blade_schema() {
  static const Schema s("blade", "heliflex blade file (the Lagrangian modal analysis's input)",
                        fill_blade);
  return s;
}
const Schema& stick_mapping_schema() {
  static const Schema s("stick", "heliflex-stick mapping (SDL axis and button numbers)",
                        fill_stick);
  return s;
}

}  // namespace heliflex
