// Reference frames and elementary rotations of Goulos et al. (2014), Eqs. 10-17 and 36-45.
// All matrices are passive (frame) rotations: they map the components of a vector in the old
// frame to its components in the new one, exactly as printed in the paper (with the stray minus
// of Eq. 44 dropped, see the transcription's Reading (44)).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace heliflex::rotor {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// An angle by its cosine and sine (the step loop gets the flap and lag angles' from the
// deflection exactly, without trigonometry: cos(asin(w / L)) = sqrt(L^2 - w^2) / L).
struct Angle {
  double c = 1, s = 0;
  static Angle of(double a) { return {std::cos(a), std::sin(a)}; }
};

// Form of Eqs. 14, 40, 41, 44: rotation about x, positive nose up (theta0, twist, torsion, cyclic).
Mat3 rot_pitch(double theta);
Mat3 rot_pitch(Angle theta);
// Form of Eqs. 15, 43: rotation about y, positive flap up (precone, flap).
Mat3 rot_flap(double beta);
Mat3 rot_flap(Angle beta);
// Form of Eqs. 16, 39, 42: rotation about z, positive backward (presweep, sweep, lag).
Mat3 rot_lag(double zeta);
Mat3 rot_lag(Angle zeta);
// Eq. 17: azimuth of blade i.
Mat3 rot_azimuth(double psi);

// Eq. 12: fuselage axes -> global non-rotating frame O, with the forward shaft tilt gamma_s and
// the rotor sideslip psi_w (atan2 of the hub-frame edgewise velocity, valid in rearward flight).
Mat3 fuselage_to_o(double shaft_tilt, double rotor_sideslip);
// psi_w from the hub-frame velocity components (u_h, v_h): atan2(v_h, u_h); 0 at zero speed.
double rotor_sideslip(double u_hub, double v_hub);

// Eq. 13: O -> rotating blade frame A_i = [Theta0][B_pre][Z_pre][Psi_i].
Mat3 blade_frame(double theta0, double precone, double presweep, double azimuth);

// Matrix of Eqs. 27, 28, 45: [beta_hat][zeta_hat] at the hinge.
Mat3 hinge_matrix(double beta_hat, double zeta_hat);

// Eqs. 38 (cyclic inboard of the hinges, hingeless) and 45 (outboard, articulated):
// O -> blade-element frame b (x outward along the elastic axis, y to the trailing edge).
// Eq. 45 is not built as printed: flip [H]^-1 [theta_c][beta][zeta]... with H = [beta_hat]
// [zeta_hat] cancels the flap and lag rotations of an articulated blade's rigid modes (where
// the element's beta, zeta are the hinge's), so its element frame did not tilt with the
// flapping (x_b kept z_O 0.0007 at beta 0.106) and the radial flow's normal velocity
// mu Omega R beta cos(psi) was missing; forward-flight flapping was 8-15 % off the classical
// rigid-blade equation. Built: flip [H]^-1 [theta_c] [H] [beta][zeta]..., the cyclic rotation
// conjugated by the hinge's, which keeps the flap and lag and is Eq. 38 at zero hinge angles
// (the paper's own check of Eq. 45).
// ElasticRotorAero.ForwardFlightFlappingAgainstRigidBladeEquation.
Mat3 element_frame_hingeless(const Mat3& A_i, double sweep, double twist, double torsion,
                             double zeta, double beta, double theta_c);
Mat3 element_frame_articulated(const Mat3& A_i, double sweep, double twist, double torsion,
                               double zeta, double beta, double theta_c, double beta_hat,
                               double zeta_hat);
// The same from cosines and sines, with twist and torsion as one pitch angle (both rotations
// are about x_b: [twist][torsion] = [twist + torsion]); hinge = hinge_matrix(beta_hat,
// zeta_hat). What the step loop calls: one sine and cosine per element instead of six.
Mat3 element_frame_hingeless(const Mat3& A_i, Angle sweep, Angle pitch, Angle zeta, Angle beta,
                             Angle theta_c);
Mat3 element_frame_articulated(const Mat3& A_i, Angle sweep, Angle pitch, Angle zeta, Angle beta,
                               Angle theta_c, const Mat3& hinge);

}  // namespace heliflex::rotor
