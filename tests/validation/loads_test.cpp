// Validation of the blade and hub loads (Goulos et al. 2014, Eqs. 49-57) and of the structural
// moments: beam theory for a statically loaded blade, symmetry of a rotor spinning in vacuum,
// and the moment transfer to the CG.
#include "heliflex/rotor/loads.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "heliflex/rotor/kinematics.hpp"
#include "heliflex/rotor/modal_analysis.hpp"

namespace heliflex::rotor {
namespace {

constexpr double kPi = std::numbers::pi;

BladeDefinition uniform_blade() {
  BladeDefinition b;
  b.file = "uniform";
  b.radius = 5.0;
  b.root_offset = 0.1;
  b.hub = HubType::kHingeless;
  BladeStation s;
  s.r = 0.1;
  s.mass = 5.0;
  s.ei_flap = 1e4;
  s.ei_lag = 4e4;
  s.gj = 1e4;
  s.polar_inertia = 0.04;
  s.chord = 0.27;
  b.stations = {s};
  return b;
}

// Beam theory (Timoshenko & Gere): a cantilever of length L under a uniform load q has a tip
// deflection q L^4 / (8 EI) and a root bending moment q L^2 / 2. The static modal solution
// (q_i = Q_i / omega_i^2 with the non-rotating modes) converges to both; with 8 modes the tip
// deflection agrees to 1e-4 (measured 2.5e-6) and the root moment from Eq. 54 (EI w''(eR)) to
// 0.5 % (measured 0.2 %: moments converge more slowly than deflections), while the
// force summation of Eq. 55 is exact.
TEST(BladeLoads, StaticUniformLoadAgainstBeamTheory) {
  const BladeDefinition b = uniform_blade();
  ModalOptions o;
  o.modes = 8;
  o.assumed = 16;
  const ModalResult m = analyse_modes(b, 0.0, o);
  const double q = 100.0, L = b.length_m(), EI = 1e4;
  const int n_el = 400;
  std::vector<ElementLoadSample> el;
  double tip = 0, curvature = 0;
  for (int i = 0; i < m.flap.modes(); ++i) {
    double Q = 0;
    for (int e = 0; e < n_el; ++e) {
      const double r = b.root_m() + (e + 0.5) * L / n_el;
      Q += q * m.flap.shape(i, r).value * L / n_el;
    }
    const double qi = Q / (m.flap.frequency(i) * m.flap.frequency(i));
    tip += m.flap.shape(i, b.radius).value * qi;
    curvature += m.flap.shape(i, b.root_m()).d2 * qi;
  }
  EXPECT_NEAR(tip, q * std::pow(L, 4) / (8 * EI), 1e-4 * q * std::pow(L, 4) / (8 * EI));
  std::printf("8 modes: tip %.6e m (beam %.6e), root EI w'' %.2f N m (beam %.2f)\n", tip,
              q * std::pow(L, 4) / (8 * EI), EI * curvature, q * L * L / 2);
  EXPECT_NEAR(EI * curvature, q * L * L / 2, 0.005 * q * L * L / 2);
  // Eq. 55 with the load along +z of A_i (azimuth 0, no pitch: A_i = identity).
  for (int e = 0; e < n_el; ++e) {
    ElementLoadSample s;
    s.width_m = L / n_el;
    s.r_m = b.root_m() + (e + 0.5) * s.width_m;
    s.r_rel_o = Vec3(s.r_m - b.root_m(), 0, 0);
    s.load.force = Vec3(0, 0, q);
    s.load.moment = Vec3::Zero();
    el.push_back(s);
  }
  const BladeHubLoads h = blade_hub_loads(el, Vec3(b.root_m(), 0, 0));
  EXPECT_NEAR(h.force_o.z(), q * L, 1e-9);
  EXPECT_NEAR(-h.root_moment_o.y(), q * L * L / 2, 1e-9);  // +tip-up bending
  const StationMoments root = station_moments(el, Mat3::Identity(), Vec3::Zero(), b.root_m());
  EXPECT_NEAR(root.flap, q * L * L / 2, 1e-9);
  const StationMoments mid =
      station_moments(el, Mat3::Identity(), Vec3(L / 2, 0, 0), b.root_m() + L / 2);
  EXPECT_NEAR(mid.flap, q * L * L / 8, 1e-9);
}

// A 4-bladed rotor spinning in vacuum (precone 2.5 deg, collective 8 deg, no deflection): the
// D'Alembert (centrifugal) loads of the blades cancel at the hub: zero net force and moment
// (1e-9 of one blade's centrifugal force), while each blade carries Omega^2 int m r dr radially.
TEST(HubLoads, SpinningRotorInVacuumHasNoNetLoad) {
  const BladeDefinition b = uniform_blade();
  const double Omega = 44.4, precone = 2.5 * kPi / 180;
  const int n_el = 40, Nb = 4;
  Vec3 F = Vec3::Zero(), M = Vec3::Zero();
  double blade_radial = 0;
  for (int i = 0; i < Nb; ++i) {
    const double psi = 0.3 + 2 * kPi * i / Nb;
    const Mat3 A = blade_frame(8 * kPi / 180, precone, 0, psi);
    std::vector<ElementLoadSample> el;
    for (int e = 0; e < n_el; ++e) {
      ElementMotionInput in;
      in.azimuth = Angle::of(psi);
      in.omega = Omega;
      in.root_m = b.root_m();
      in.r_m = b.root_m() + (e + 0.5) * b.length_m() / n_el;
      in.A_i = A;
      const ElementMotion mo = element_motion(in);
      const Mat3 T = element_frame_hingeless(A, 0, 0, 0, mo.zeta, mo.beta, 0);
      ElementLoadSample s;
      s.width_m = b.length_m() / n_el;
      s.r_m = in.r_m;
      s.r_rel_o = mo.r_rel_o;
      s.load = element_load(T, Vec3::Zero(), Vec3::Zero(), T * mo.acceleration_o, 5.0, 0.04, 0, 0);
      el.push_back(s);
    }
    const BladeHubLoads h =
        blade_hub_loads(el, Vec3(b.root_m() * std::cos(psi), b.root_m() * std::sin(psi), 0));
    F += h.force_o;
    M += h.moment_o;
    blade_radial = h.force_o.norm();
  }
  // Centrifugal force of one blade: Omega^2 int m r' dr' over the coned blade (r' = in-plane
  // radius).
  double expect = 0;
  for (int e = 0; e < n_el; ++e) {
    const double x = (e + 0.5) * b.length_m() / n_el;
    expect += 5.0 * Omega * Omega * (b.root_m() + x * std::cos(precone)) * b.length_m() / n_el;
  }
  EXPECT_NEAR(blade_radial, expect, 1e-9 * expect);
  EXPECT_NEAR(F.norm(), 0.0, 1e-9 * expect);
  EXPECT_NEAR(M.norm(), 0.0, 1e-9 * expect * b.radius);
}

// Eq. 57: a pure thrust T along the shaft (+z_O) produces about the CG the moment of the hub
// lever arm (-x_cg, 0, -h_r) in fus axes, and 3 deg forward shaft tilt pulls forward:
// checked component by component. Tolerance 1e-9.
TEST(HubLoads, MomentTransferToCg) {
  const double gs = 3 * kPi / 180, T = 20000, hr = 1.48, xcg = 0.08;
  const Mat3 G = fuselage_to_o(gs, 0);
  const FuselageRotorLoads f = rotor_loads_on_fuselage(G, Vec3(0, 0, T), Vec3::Zero(), hr, xcg);
  const Vec3 Ff = G.transpose() * Vec3(0, 0, T);
  EXPECT_NEAR(f.force_fus.z(), -T * std::cos(gs), 1e-9);  // up the shaft = -z fus
  EXPECT_NEAR(f.force_fus.x(), T * std::sin(gs), 1e-9);   // forward tilt pulls forward
  const Vec3 expect = Vec3(-xcg, 0, -hr).cross(Ff);
  EXPECT_NEAR((f.moment_fus - expect).norm(), 0.0, 1e-9);
}

}  // namespace
// The rotor as a rigid body (rigid_rotor_inertia): N uniform blades of m kg/m from the root
// offset e to R at precone beta. Closed forms, per blade with s along the blade from the root:
// rho = e (cos psi, sin psi, 0) + s (cos beta cos psi, cos beta sin psi, sin beta); mass N m L,
// first moment (0, 0, N m sin(beta) L^2 / 2), J_zz = N m int (e + s cos beta)^2 ds, J_xx = J_yy
// = J_zz / 2 + N m sin^2(beta) L^3 / 3, no products of inertia (sum of cos psi = 0 for N >= 3).
// 400 midpoint elements: quadrature error below 1e-5 of each value.
TEST(RigidRotor, UniformBladesAgainstClosedForm) {
  const int N = 4, n = 400;
  const double e = 0.3, R = 5.0, m = 6.0, beta = 0.05, L = R - e;
  std::vector<double> r, w, mass;
  for (int i = 0; i < n; ++i) {
    r.push_back(e + (i + 0.5) * L / n);
    w.push_back(L / n);
    mass.push_back(m);
  }
  const RigidRotorInertia body = rigid_rotor_inertia(r, w, mass, e, beta, N, 0.3);
  const double cb = std::cos(beta), sb = std::sin(beta);
  const double jzz = N * m * (e * e * L + e * cb * L * L + cb * cb * L * L * L / 3);
  const double jxx = jzz / 2 + N * m * sb * sb * L * L * L / 3;
  EXPECT_NEAR(body.mass, N * m * L, 1e-9);
  EXPECT_NEAR(body.first_moment.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(body.first_moment.z(), N * m * sb * L * L / 2, 1e-5 * N * m * sb * L * L / 2);
  EXPECT_NEAR(body.inertia(2, 2), jzz, 1e-5 * jzz);
  EXPECT_NEAR(body.inertia(0, 0), jxx, 1e-5 * jxx);
  EXPECT_NEAR(body.inertia(1, 1), jxx, 1e-5 * jxx);
  EXPECT_NEAR(body.inertia(0, 1), 0.0, 1e-9 * jzz);
  EXPECT_NEAR(body.inertia(0, 2), 0.0, 1e-9 * jzz);
  EXPECT_NEAR(body.inertia(1, 2), 0.0, 1e-9 * jzz);
  // Axisymmetric for three or more blades whatever the azimuth, not for two.
  EXPECT_LT((rigid_rotor_inertia(r, w, mass, e, beta, 3, 0.0).inertia -
             rigid_rotor_inertia(r, w, mass, e, beta, 3, 1.0).inertia)
                .norm(),
            1e-9 * jzz);
  EXPECT_GT((rigid_rotor_inertia(r, w, mass, e, beta, 2, 0.0).inertia -
             rigid_rotor_inertia(r, w, mass, e, beta, 2, 1.0).inertia)
                .norm(),
            0.1 * jzz);
}

// rigid_rotor_reaction is D'Alembert's load of a rigid body: -M a for a translation, -J alpha
// about the axis for an angular acceleration along it, nothing for a steady spin of an
// axisymmetric body about its axis, and the gyroscopic omega x (J omega) otherwise.
TEST(RigidRotor, ReactionOfARigidBody) {
  RigidRotorInertia body;
  body.mass = 120;
  body.first_moment = Vec3(0, 0, 6);
  body.inertia = Vec3(400, 400, 800).asDiagonal();
  const Vec3 a(1, -2, 3);
  HubLoads h = rigid_rotor_reaction(body, a, Vec3::Zero(), Vec3::Zero());
  EXPECT_LT((h.force_o + body.mass * a).norm(), 1e-12);
  EXPECT_LT((h.moment_o + body.first_moment.cross(a)).norm(), 1e-12);
  h = rigid_rotor_reaction(body, Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, 2));
  EXPECT_LT((h.moment_o - Vec3(0, 0, -1600)).norm(), 1e-12);
  EXPECT_LT(h.force_o.norm(), 1e-12);
  h = rigid_rotor_reaction(body, Vec3::Zero(), Vec3(0, 0, 40), Vec3::Zero());
  EXPECT_LT(h.force_o.norm() + h.moment_o.norm(), 1e-12);
  // omega = (0.3, 0, 40): omega x J omega = (0.3, 0, 40) x (120, 0, 32000) = (0, -4800, 0).
  const Vec3 w(0.3, 0, 40);
  h = rigid_rotor_reaction(body, Vec3::Zero(), w, Vec3::Zero());
  const Vec3 Jw(400 * 0.3, 0, 800 * 40);
  EXPECT_LT((h.moment_o + w.cross(Jw)).norm(), 1e-9);
  EXPECT_NEAR(h.moment_o.y(), 0.3 * 32000 - 40 * 120, 1e-9);
}

}  // namespace heliflex::rotor
