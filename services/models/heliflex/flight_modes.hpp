// The rigid-body modes about a trim (docs/DESIGN.md §4, "The bare airframe's modes"): the
// eigenvalues of the 8-state linear model x = [u v w p q r phi theta] (fus axes; m/s, rad/s,
// rad; heading left out, nothing depends on it) built from the stability derivatives.
//
// Derivatives::A holds the derivatives of the external loads only (F/m and I^-1 M). The linear
// model adds what the equations of motion add to them about a trim with zero body rates:
// - the kinematic terms of -omega x V: du/dt += -W q + V r, dv/dt += -U r + W p,
//   dw/dt += -V p + U q (U, V, W the trim velocity in fus axes);
// - gravity's change with the attitude: d(F_g/m)/d(phi, theta) at the trim's roll and pitch;
// - the Euler-angle kinematics: phi' = p + (q sin phi + r cos phi) tan theta,
//   theta' = q cos phi - r sin phi, linearised at the trim attitude.
// The classical 8-state model of helicopter flight dynamics (Padfield, Helicopter Flight
// Dynamics, 2nd ed., 2007, chapter 4: the linearised equations of motion). An approximation
// named: the rotor's and the inflow's states are folded into the quasi-steady derivatives.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>

namespace heliflex {

struct RigidBodyTrim {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, U V W in fus axes
  double pitch = 0, roll = 0;                          // rad
  double gravity = 9.80665;                            // m/s^2
};

using RigidBodyMatrix = Eigen::Matrix<double, 8, 8>;

// The 8 x 8 system matrix from A (6 x 6, states u v w p q r) about the trim.
RigidBodyMatrix rigid_body_matrix(const Eigen::Matrix<double, 6, 6>& A, const RigidBodyTrim& t);

struct FlightMode {
  std::complex<double> eigenvalue;  // 1/s; of a complex pair, the one with imag > 0
  bool oscillatory = false;         // a complex pair
  double period_s = 0;              // oscillatory: 2 pi / |imag|
  double damping_ratio = 0;         // -real / |eigenvalue| (negative: unstable)
  double time_to_half_s = 0;        // stable (real < 0): ln 2 / -real, else 0
  double time_to_double_s = 0;      // unstable (real > 0): ln 2 / real, else 0
};

// The modes, a complex pair once, most unstable (largest real part) first. At most 8.
struct FlightModes {
  std::array<FlightMode, 8> modes{};
  int count = 0;
};
FlightModes rigid_body_modes(const RigidBodyMatrix& M);

}  // namespace heliflex
