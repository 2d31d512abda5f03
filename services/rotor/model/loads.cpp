#include "heliflex/rotor/loads.hpp"

#include <cmath>
#include <numbers>

namespace heliflex::rotor {

ElementLoadO element_load(const Mat3& T, const Vec3& f_aero, const Vec3& m_aero, const Vec3& a_b,
                          double mass, double polar_inertia, double torsion_ddot, double y_offset) {
  const Mat3 Tt = T.transpose();  // [T_b]^-1
  ElementLoadO e;
  e.force = Tt * (f_aero - mass * a_b);   // Eq. 49
  const Vec3 offset(0.0, y_offset, 0.0);  // CG aft of the elastic axis, b frame
  e.moment = Tt * (m_aero - Vec3(polar_inertia * torsion_ddot, 0, 0) -
                   mass * offset.cross(a_b));  // Eq. 50
  return e;
}

BladeHubLoads blade_hub_loads(const std::vector<ElementLoadSample>& el, const Vec3& r_ai) {
  BladeHubLoads b;
  for (const auto& e : el) {
    const Vec3 f = e.load.force * e.width_m;
    b.force_o += f;                                                     // Eq. 53
    b.root_moment_o += e.r_rel_o.cross(f) + e.load.moment * e.width_m;  // Eq. 55
  }
  b.moment_o = b.root_moment_o + r_ai.cross(b.force_o);  // T_i = T_root + r_Ai x F_i
  return b;
}

RigidRotorInertia rigid_rotor_inertia(const std::vector<double>& r_m,
                                      const std::vector<double>& width_m,
                                      const std::vector<double>& mass_per_length, double root_m,
                                      double precone, int blades, double psi_1) {
  RigidRotorInertia body;
  for (int b = 0; b < blades; ++b) {
    const double psi = psi_1 + 2 * std::numbers::pi * b / blades;
    const Vec3 ex = blade_frame(0.0, precone, 0.0, psi).transpose().col(0);  // along the blade
    const Vec3 root(root_m * std::cos(psi), root_m * std::sin(psi), 0.0);
    for (std::size_t e = 0; e < r_m.size(); ++e) {
      const double m = mass_per_length[e] * width_m[e];
      const Vec3 rho = root + (r_m[e] - root_m) * ex;
      body.mass += m;
      body.first_moment += m * rho;
      body.inertia += m * (rho.squaredNorm() * Mat3::Identity() - rho * rho.transpose());
    }
  }
  return body;
}

HubLoads rigid_rotor_reaction(const RigidRotorInertia& body, const Vec3& a, const Vec3& w,
                              const Vec3& w_dot) {
  const Vec3& S = body.first_moment;
  HubLoads h;
  h.force_o = -(body.mass * a + w_dot.cross(S) + w.cross(w.cross(S)));
  h.moment_o = -(S.cross(a) + body.inertia * w_dot + w.cross(body.inertia * w));
  return h;
}

FuselageRotorLoads rotor_loads_on_fuselage(const Mat3& G, const Vec3& force_o, const Vec3& moment_o,
                                           double h_r, double x_cg) {
  FuselageRotorLoads f;
  f.force_fus = G.transpose() * force_o;                                              // Eq. 56
  f.moment_fus = G.transpose() * moment_o + Vec3(-x_cg, 0, -h_r).cross(f.force_fus);  // Eq. 57
  return f;
}

Mat6 cg_to_hub_acceleration(const Mat3& gamma, double h_r, double x_cg) {
  const Vec3 r(-x_cg, 0.0, -h_r);  // the hub from the CG, fus axes
  Mat3 rx;
  rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  Mat6 t = Mat6::Zero();
  t.block<3, 3>(0, 0) = gamma;
  t.block<3, 3>(0, 3) = -gamma * rx;
  t.block<3, 3>(3, 3) = gamma;
  return t;
}

StationMoments station_moments(const std::vector<ElementLoadSample>& el, const Mat3& A,
                               const Vec3& station_o, double station_r_m) {
  Vec3 m = Vec3::Zero();
  for (const auto& e : el) {
    if (e.r_m <= station_r_m) continue;  // only the loads outboard of the station
    const Vec3 f = e.load.force * e.width_m;
    m += (e.r_rel_o - station_o).cross(f) + e.load.moment * e.width_m;
  }
  const Vec3 mA = A * m;
  return {-mA.y(), -mA.z(), mA.x()};
}

}  // namespace heliflex::rotor
