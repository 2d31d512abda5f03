// Leishman-Beddoes unsteady nonlinear aerofoil model (Leishman & Beddoes, "A Semi-Empirical Model
// for Dynamic Stall", JAHS 34(3), 1989; the indicial formulation of Leishman, "Principles of
// Helicopter Aerodynamics", 2nd ed., ch. 8), calibrated with a quasi-steady C81 table:
//
//  - attached flow: circulatory normal force from the 3/4-chord angle of attack through the
//    two-term indicial (Wagner-type, compressible: b_i beta^2) deficiency functions, and the
//    impulsive (non-circulatory, piston-theory) normal force and moment from alpha and pitch
//    rate with time constants K_alpha T_I and K_q T_I (T_I = c/a);
//  - trailing-edge separation: leading-edge pressure lag (T_p), the separation point f from the
//    Kirchhoff relation C_N = C_Nalpha ((1 + sqrt f)/2)^2 (alpha - alpha0) inverted from the
//    table itself (so that the static limit is the table), boundary-layer lag (T_f);
//  - leading-edge separation when the lagged normal force C_N' exceeds C_N1 (the table's normal
//    force at static stall for that Mach number); vortex lift accumulated from the excess
//    circulatory lift (T_v) while the vortex is over the chord (vortex time tau_v < T_vl), its
//    centre of pressure moving aft, then decaying;
//  - chord force (with the recovery factor eta) and pitching moment about the quarter chord.
//
// The static limit equals the table exactly: the model's own steady values at (alpha, M) are
// subtracted and the table's added, so only the dynamic increments come from the model.
// Outside |alpha| <= 25 deg (35 deg fully) and in reverse flow the loads blend to the table
// (quasi-steady), continuously; the states keep being advanced so that re-attachment is smooth.
// Very low speed: the reduced time advances with the speed (states hold at V = 0), the
// impulsive terms are written with M >= 0.01, and below Mach 0.03 the loads are the table's
// (blending to fully unsteady at 0.06), so nothing is singular.
//
// Shed wake and dynamic inflow: the rotor's finite-state inflow already contains the shed wake,
// so with it the circulatory deficiency (Wagner lag) is switched off (shed_wake_lag = false):
// alpha_E is the quasi-steady 3/4-chord angle, while the impulsive terms and the separated-flow
// dynamics stay. A standalone aerofoil (tests) keeps the lag on.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "heliflex/rotor/airfoil_table.hpp"

namespace heliflex::rotor {

struct LeishmanBeddoesConstants {
  double A1 = 0.3, A2 = 0.7, b1 = 0.14, b2 = 0.53;  // circulatory indicial lift
  double eta = 0.97;                                // chord-force recovery factor
  double K0 = 0.0, K1 = -0.135, K2 = 0.04;          // centre-of-pressure shift vs f (LB 1989)
  bool shed_wake_lag = true;                        // false with a dynamic inflow model (see above)
  // Impulsive loads of the pitch-rate change (the apparent-mass terms, driven by q_dot). On an
  // elastic blade marched with the loads of the previous step they act as an explicit added
  // inertia in torsion, larger than the section's own, and the march diverged (measured: tip
  // pitch rates of 180 rad/s within 3 revolutions at 80 kt). The rotor leaves them out (with
  // dt = 2 ms > K_q T_I ~ 0.7 ms they are an apparent-mass term); an aerofoil alone keeps them.
  bool pitch_rate_impulsive = true;
  // All impulsive (non-circulatory) terms. Their time constants K T_I (~0.8 ms for the Bo 105
  // chord) are shorter than the rotor's 2 ms step, and marched explicitly their alpha-rate part
  // acts as torsional damping on modes it cannot resolve: with 6 modes per DOF the Bo 105 rotor
  // produced NaN within the first trim evaluation (measured). The rotor leaves them out.
  bool impulsive = true;
  // Time constants (semichords) at Mach 0.3, 0.4, 0.5 (LB 1989, NACA 0012; bo105.md), linear in
  // Mach between and constant outside.
  std::array<double, 3> mach_points{0.3, 0.4, 0.5};
  std::array<double, 3> Tp{1.7, 1.8, 2.0}, Tf{3.0, 2.5, 2.2}, Tv{6.0, 6.0, 6.0}, Tvl{7.0, 9.0, 9.0};
};

// The constants the elastic rotor runs with (RotorRole, the benchmarks): no shed-wake lag (the
// dynamic inflow carries it), no impulsive terms (unresolved at the rotor's 2 ms step, unstable
// in the explicit march: see above).
inline LeishmanBeddoesConstants on_rotor_constants() {
  LeishmanBeddoesConstants k;
  k.shed_wake_lag = false;
  k.pitch_rate_impulsive = false;
  k.impulsive = false;
  return k;
}

// State of one section (all zero = undisturbed).
struct LeishmanBeddoesState {
  bool started = false;
  double alpha = 0, q = 0, alpha34 = 0;  // previous inputs (rad, rad, rad)
  double X = 0, Y = 0;                   // circulatory deficiency (rad)
  double I_alpha = 0, I_q = 0;           // impulsive lag integrals (rad)
  double Dp = 0, cn_p = 0;               // leading-edge pressure lag; previous potential C_N
  double Df = 0, f_prime = 1;            // boundary-layer lag; previous f'
  double cn_v = 0, c_v = 0;              // vortex normal force; previous vortex increment
  double tau_v = 0;                      // vortex time (semichords), 0 = no vortex
  bool vortex_shed = false;              // vortex passed the trailing edge (no new accumulation)
  bool operator==(const LeishmanBeddoesState&) const = default;
  template <class V, class S>
  static void fields(V& v, S& s) {
    v("started", s.started);
    v("alpha", s.alpha);
    v("q", s.q);
    v("alpha34", s.alpha34);
    v("X", s.X);
    v("Y", s.Y);
    v("I_alpha", s.I_alpha);
    v("I_q", s.I_q);
    v("Dp", s.Dp);
    v("cn_p", s.cn_p);
    v("Df", s.Df);
    v("f_prime", s.f_prime);
    v("cn_v", s.cn_v);
    v("c_v", s.c_v);
    v("tau_v", s.tau_v);
    v("vortex_shed", s.vortex_shed);
  }
};

struct SectionInput {
  double alpha = 0;  // rad, angle of attack at the quarter chord (any value; wrapped)
  double q = 0;      // nondimensional pitch rate, alpha_dot c / V
  double speed = 0;  // m/s
  double mach = 0;
  double chord = 0;           // m
  double speed_of_sound = 0;  // m/s
  double dt = 0;              // s
};

struct SectionCoefficients {
  double cl = 0, cd = 0, cm = 0;  // lift, drag (wind axes), moment about c/4, nose up
  double cn = 0, cc = 0;          // normal (up) and chord (forward, leading-edge suction)
  double f = 1;                   // effective separation point f'' (1 attached)
  double tau_v = 0;               // vortex time, semichords
  double blend = 1;               // weight of the unsteady model (1) vs the table (0)
};

class LeishmanBeddoes {
 public:
  LeishmanBeddoes(std::shared_ptr<const AirfoilTable> table, LeishmanBeddoesConstants k = {});
  // Advances `s` by one step to the input and returns the coefficients at its end.
  SectionCoefficients step(const SectionInput& in, LeishmanBeddoesState& s) const;
  // The quasi-steady table values at (alpha, M): what step() converges to at fixed input.
  SectionCoefficients table_values(double alpha, double mach) const;

  // Attached-flow parameters fitted to the table (per Mach, from its lift and drag):
  double lift_slope(double mach) const;  // C_N alpha, 1/rad
  double zero_lift_alpha(double mach) const;
  double cn1(double mach) const;  // normal force at static stall (leading-edge criterion)
  const LeishmanBeddoesConstants& constants() const { return k_; }

 private:
  double table_cn(double alpha, double mach) const;
  struct MachFit {
    double mach, slope, alpha0, cn1;
  };
  MachFit fit(double mach) const;     // from the table, at one of its Mach numbers
  MachFit fit_at(double mach) const;  // the fits interpolated in Mach, all at once
  // table_values with cos and sin of alpha (wrapped) and the Mach fit given
  SectionCoefficients table_values(double alpha, double mach, double ca, double sa,
                                   const MachFit& f) const;
  double table_cc(double alpha, double mach) const;
  // f from the Kirchhoff relation, for a table normal force cn at alpha
  static double kirchhoff_f(double cn, double alpha, double slope, double alpha0);
  std::shared_ptr<const AirfoilTable> table_;
  LeishmanBeddoesConstants k_;
  std::vector<MachFit> fits_;  // at the lift table's Mach numbers
};

}  // namespace heliflex::rotor
