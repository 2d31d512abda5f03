// Nonlinear aeroelastic blade loads and hub loads, Goulos et al. (2014) Eqs. 49-57, and the
// structural blade loads at radial stations by force summation of everything outboard (so that
// the root value is Eq. 55).
#pragma once

#include <vector>

#include "heliflex/rotor/frames.hpp"

namespace heliflex::rotor {

// Eqs. 49-50: D'Alembert element loads per unit length, converted to O.
struct ElementLoadO {
  Vec3 force = Vec3::Zero();   // N/m, in O
  Vec3 moment = Vec3::Zero();  // N m/m, in O
};
ElementLoadO element_load(const Mat3& T_b, const Vec3& f_aero_b, const Vec3& m_aero_b,
                          const Vec3& a_b, double mass_per_length, double polar_inertia,
                          double torsion_ddot, double y_offset);

// One element of a blade for the summations: its loads (per unit length, O), its width and its
// position relative to the origin of A_i (Eq. 31, in O).
struct ElementLoadSample {
  ElementLoadO load;
  double width_m = 0;
  double r_m = 0;  // undeformed radius of the element centre, m
  Vec3 r_rel_o = Vec3::Zero();
};

struct BladeHubLoads {
  Vec3 force_o = Vec3::Zero();        // Eq. 53
  Vec3 root_moment_o = Vec3::Zero();  // Eq. 55, about the root/hinge
  Vec3 moment_o = Vec3::Zero();       // root + offset moment r_Ai x F, about the hub centre
};
BladeHubLoads blade_hub_loads(const std::vector<ElementLoadSample>& elements, const Vec3& r_ai_o);

// The rotor as a rigid body fixed to the hub: its undeformed blades (at the precone, without
// pitch, elastic deflection or chordwise CG offset) carried along by the hub's motion but not
// spinning. The airframe's mass and inertia (the aircraft's, measured with the rotor) already
// contain this body, so when the hub's accelerations are fed into the blades
// (RotorFidelity::hub_accelerations) its inertial reaction is taken out of the loads on the
// fuselage (rigid_rotor_reaction): the airframe carries it implicitly, in the same step, and
// only the blades' elastic and spinning response is exchanged with the one-step lag of the
// staggered coupling (an added-mass partitioning; services/rotor/README.md "Coupling").
struct RigidRotorInertia {
  double mass = 0;                   // kg, all blades
  Vec3 first_moment = Vec3::Zero();  // kg m, sum of m rho about the hub centre, in O
  Mat3 inertia = Mat3::Zero();       // kg m^2, about the hub centre, in O
};
// Blades of `blades` equally spaced copies at azimuths psi_1 + 2 pi b / blades; element centres
// r_m (m from the rotor axis) with widths (m) and masses per length (kg/m), root at root_m.
// For three or more blades the result does not depend on psi_1.
RigidRotorInertia rigid_rotor_inertia(const std::vector<double>& r_m,
                                      const std::vector<double>& width_m,
                                      const std::vector<double>& mass_per_length, double root_m,
                                      double precone, int blades, double psi_1 = 0.0);
// D'Alembert loads on the hub of that rigid body (force, and moment about the hub centre, in O)
// for the hub's absolute acceleration, its angular velocity and angular acceleration (in O).
struct HubLoads {
  Vec3 force_o = Vec3::Zero(), moment_o = Vec3::Zero();
};
HubLoads rigid_rotor_reaction(const RigidRotorInertia& body, const Vec3& hub_acceleration_o,
                              const Vec3& rates_o, const Vec3& rates_dot_o);

// Eqs. 56-57: rotor force on the fuselage and moment about the CG, fus axes.
struct FuselageRotorLoads {
  Vec3 force_fus, moment_fus;
};
FuselageRotorLoads rotor_loads_on_fuselage(const Mat3& gamma, const Vec3& force_o,
                                           const Vec3& moment_o, double h_r, double x_cg);

// The hub's acceleration and angular acceleration (O frame) from the CG's acceleration and the
// angular acceleration (fus axes), their linear part: [a_hub; alpha]_O = T [a_cg; alpha]_fus with
// T = [G, -G [r_hub]x; 0, G] (the centripetal w x (w x r_hub) is not linear in them). Its
// transpose takes hub loads (O, moment about the hub centre) to loads about the CG in fus axes,
// as Eqs. 56-57, and a 6x6 inertia J about the hub to T^T J T about the CG.
Mat6 cg_to_hub_acceleration(const Mat3& gamma, double h_r, double x_cg);

// Structural loads at radius r_s (m): the moment of all loads outboard of r_s about the point
// of the (deformed) elastic axis at r_s, in the blade frame A_i, in the conventions of Eq. 54:
// flap = +tip up bending (-y_A component), lag = +tip back bending (-z_A), torsion = +nose up
// (x_A).
struct StationMoments {
  double flap = 0, lag = 0, torsion = 0;  // N m
};
// station_rel_o: the station's point on the elastic axis relative to the A_i origin, in O;
// station_r_m: its undeformed radius (elements with r_m above it are outboard).
StationMoments station_moments(const std::vector<ElementLoadSample>& elements, const Mat3& A_i,
                               const Vec3& station_rel_o, double station_r_m);

}  // namespace heliflex::rotor
