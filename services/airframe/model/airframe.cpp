#include "heliflex/airframe/airframe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace heliflex::airframe {

namespace {
constexpr double kPi = std::numbers::pi;
// Pitt-Peters apparent mass of the uniform inflow state, 128 / (75 pi) (Peters & HaQuang 1988).
constexpr double kApparentMass = 128.0 / (75.0 * kPi);

double cubic(const double c[4], double x) {
  return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}

// 2-D lift coefficient with stall: linear to |C_L| = cl_max, then a flat-plate-like
// cl_max sin(2 alpha) / sin(2 alpha_stall), continuous at stall and periodic in pi (reverse flow).
double lift_coefficient(const SurfaceParams& s, double alpha) {
  const double a = std::remainder(alpha, kPi);  // in [-pi/2, pi/2]
  const double alpha_stall = s.cl_max / s.lift_slope;
  if (std::abs(a) <= alpha_stall) return s.lift_slope * a;
  return s.cl_max * std::sin(2 * a) / std::sin(2 * alpha_stall);
}

// Cross-flow drag coefficient: profile drag plus flat-plate cross flow (Hoerner, C_D 1.2).
double drag_coefficient(const SurfaceParams& s, double alpha) {
  const double sa = std::sin(alpha);
  return s.cd0 + 1.2 * sa * sa;
}

}  // namespace

double TailRotorParams::solidity() const {
  return blades * chord_m / (kPi * radius_m);
}

Eigen::Matrix3d AirframeParams::inertia() const {
  Eigen::Matrix3d I;
  I << ixx, 0, -ixz, 0, iyy, 0, -ixz, 0, izz;
  return I;
}

Vec3 fuselage_force_fit(const FuselageParams& f, double alpha, double beta, double q_ratio) {
  return Vec3(cubic(f.x, alpha), cubic(f.y, beta), cubic(f.z, alpha)) * q_ratio;
}

double tail_rotor_thrust_coefficient(const TailRotorParams& t, double theta0, double mu,
                                     double lambda) {
  // Blade-element thrust of an untwisted rotor with uniform inflow and no flapping
  // (Padfield 2007, Eq. 3.64 with theta_tw = 0): C_T = (a s / 2) [theta0 (1/3 + mu^2/2) -
  // lambda/2].
  return 0.5 * t.lift_slope * t.solidity() * (theta0 * (1.0 / 3.0 + 0.5 * mu * mu) - 0.5 * lambda);
}

AirframeLoads airframe_loads(const AirframeParams& p, const AirframeState& s,
                             const AirframeInputs& in) {
  AirframeLoads L;
  const double rho = p.air_density;
  const Vec3& v = s.velocity;
  const Vec3& w = s.rates;

  // The rotor's induced velocity, once, for the downwash options (0 when both are off).
  const double vi = p.fuselage_downwash_factor > 0 || p.htail_downwash_factor > 0
                        ? rotor_induced_velocity(p, s, -in.rotor_force.z())
                        : 0.0;
  // The fuselage's velocity relative to the air about it: the rotor wake moves that air down.
  Vec3 vf = v;
  vf.z() -= p.fuselage_downwash_factor * vi;
  const double Vf2 = vf.squaredNorm(), Vf = std::sqrt(Vf2);
  if (p.fuselage_aero && Vf > 1e-6) {
    const FuselageParams& f = p.fuselage;
    const double alpha = std::atan2(vf.z(), vf.x());
    const double beta = std::atan2(vf.y(), std::hypot(vf.x(), vf.z()));
    const double q = 0.5 * rho * Vf2;
    const double q_ratio = Vf2 / (f.ref_speed_m_s * f.ref_speed_m_s);
    // Inside +-fit_limit the fits; over the next 10 deg a linear blend from the fits (at the
    // limit) to a cross-flow drag model (forces only), which alone holds beyond.
    const double lim = f.fit_limit_rad, band = 10.0 * kPi / 180;
    const double ac = std::clamp(alpha, -lim, lim), bc = std::clamp(beta, -lim, lim);
    const double blend =
        std::clamp((std::max(std::abs(alpha), std::abs(beta)) - lim) / band, 0.0, 1.0);
    const Vec3 fit_force = fuselage_force_fit(f, ac, bc, q_ratio);
    const Vec3 fit_moment(0.0, cubic(f.m, ac) * q_ratio, cubic(f.n, bc) * q_ratio);
    const Vec3 u = vf / Vf;
    const Vec3 cross(-q * f.frontal_area_m2 * u.x() * std::abs(u.x()),
                     -q * f.side_area_m2 * u.y() * std::abs(u.y()),
                     -q * f.plan_area_m2 * u.z() * std::abs(u.z()));
    L.fuselage_force = (1 - blend) * fit_force + blend * cross - q * f.extra_flat_plate_m2 * u;
    L.fuselage_moment = (1 - blend) * fit_moment;
  }

  if (p.stabilisers) {
    // Horizontal stabiliser: lift and drag in the x-z plane of its local flow.
    {
      const SurfaceParams& h = p.htail;
      Vec3 vl = v + w.cross(h.position_m);
      // The rotor wake moves the air down (+z): the surface's velocity relative to it loses it.
      vl.z() -= p.htail_downwash_factor * vi;
      const double v2 = vl.x() * vl.x() + vl.z() * vl.z();
      if (v2 > 1e-12) {
        const double af = std::atan2(vl.z(), vl.x());
        const double a = af + h.incidence_rad;
        const double q = 0.5 * rho * v2 * h.area_m2;
        const double lift = q * lift_coefficient(h, a), drag = q * drag_coefficient(h, a);
        L.htail_force = Vec3(lift * std::sin(af) - drag * std::cos(af), 0.0,
                             -lift * std::cos(af) - drag * std::sin(af));
      }
    }
    // Vertical fin: the same in the x-y plane; positive local sideslip gives a side force to
    // port (weathercock stability); the incidence gives a side force to starboard at zero
    // sideslip, which offloads the tail rotor in forward flight.
    {
      const SurfaceParams& fn = p.fin;
      const Vec3 vl = v + w.cross(fn.position_m);
      const double v2 = vl.x() * vl.x() + vl.y() * vl.y();
      if (v2 > 1e-12) {
        const double bf = std::atan2(vl.y(), vl.x());
        const double a = bf - fn.incidence_rad;
        const double q = 0.5 * rho * v2 * fn.area_m2;
        const double lift = q * lift_coefficient(fn, a), drag = q * drag_coefficient(fn, a);
        L.fin_force = Vec3(lift * std::sin(bf) - drag * std::cos(bf),
                           -lift * std::cos(bf) - drag * std::sin(bf), 0.0);
      }
    }
  }

  if (p.tail_rotor_on) {
    const TailRotorParams& t = p.tail_rotor;
    const Vec3 vh = v + w.cross(t.position_m);
    const double tip = t.omega_rad_s * t.radius_m;
    const double mu = std::hypot(vh.x(), vh.z()) / tip;
    const double mu_z = vh.y() / tip;  // motion along the thrust axis adds to the inflow
    const double lambda = s.tail_inflow + mu_z;
    const double ct = tail_rotor_thrust_coefficient(t, in.tail_collective, mu, lambda);
    const double area = kPi * t.radius_m * t.radius_m;
    L.tail_ct = ct;
    L.tail_rotor_thrust = ct * rho * area * tip * tip;
    L.tail_rotor_force = Vec3(0.0, L.tail_rotor_thrust, 0.0);
    // Induced and climb power plus profile power (Padfield 2007, Eq. 3.84 form).
    const double cp = ct * lambda + t.solidity() * t.delta0 * (1 + 3 * mu * mu) / 8.0;
    L.tail_rotor_power = cp * rho * area * tip * tip * tip;
  }

  const Eigen::Matrix3d R = s.attitude.toRotationMatrix();  // fus -> earth
  L.gravity_force = R.transpose() * Vec3(0, 0, p.mass_kg * p.gravity);
  L.htail_moment = p.htail.position_m.cross(L.htail_force);
  L.fin_moment = p.fin.position_m.cross(L.fin_force);
  L.tail_rotor_moment = p.tail_rotor.position_m.cross(L.tail_rotor_force);
  L.force = in.rotor_force + L.fuselage_force + L.htail_force + L.fin_force + L.tail_rotor_force +
            L.gravity_force;
  L.moment =
      in.rotor_moment + L.fuselage_moment + L.htail_moment + L.fin_moment + L.tail_rotor_moment;
  return L;
}

AirframeDerivative airframe_derivative(const AirframeParams& p, const AirframeState& s,
                                       const AirframeInputs& in) {
  const AirframeLoads L = airframe_loads(p, s, in);
  AirframeDerivative d;
  const Vec3& v = s.velocity;
  const Vec3& w = s.rates;
  // Translational equations in rotating fus axes: m (v_dot + w x v) = F.
  // Newton's and Euler's equations with the full inertia tensor: m (v_dot + w x v) = F,
  // I w_dot + w x (I w) = M; with the rotor's modal inertia J (AirframeInputs) the two together,
  // (diag(m, I) - J) [v_dot; w_dot] = [F - m w x v; M - w x (I w)] (the rotor took J out of
  // its loads at the rates of the components, RotorLoads.modal_inertia).
  const Eigen::Matrix3d I = p.inertia();
  if (in.rotor_modal_inertia.isZero(0.0)) {
    d.velocity_dot = L.force / p.mass_kg - w.cross(v);
    d.rates_dot = I.ldlt().solve(L.moment - w.cross(I * w));
  } else {
    Eigen::Matrix<double, 6, 6> M = -in.rotor_modal_inertia;
    M.block<3, 3>(0, 0).diagonal().array() += p.mass_kg;
    M.block<3, 3>(3, 3) += I;
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << L.force - p.mass_kg * w.cross(v), L.moment - w.cross(I * w);
    const Eigen::Matrix<double, 6, 1> acc = M.ldlt().solve(rhs);
    d.velocity_dot = acc.head<3>();
    d.rates_dot = acc.tail<3>();
  }
  // Attitude: q_dot = 1/2 q (0, w) for q rotating fus -> earth.
  const Eigen::Quaterniond wq(0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qd = s.attitude * wq;
  d.attitude_dot = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  d.position_dot = s.attitude * v;
  // Tail rotor inflow, Pitt-Peters uniform state: (M / Omega) lambda_i_dot + 2 V_T lambda_i = C_T,
  // V_T = sqrt(mu^2 + lambda^2) (momentum theory in the steady state).
  if (p.tail_rotor_on) {
    const TailRotorParams& t = p.tail_rotor;
    const Vec3 vh = v + w.cross(t.position_m);
    const double tip = t.omega_rad_s * t.radius_m;
    const double mu = std::hypot(vh.x(), vh.z()) / tip;
    const double lambda = s.tail_inflow + vh.y() / tip;
    const double vt = std::sqrt(mu * mu + lambda * lambda);
    d.tail_inflow_dot = t.omega_rad_s / kApparentMass * (L.tail_ct - 2.0 * vt * s.tail_inflow);
  }
  return d;
}

namespace {
AirframeState add(const AirframeState& s, const AirframeDerivative& d, double h) {
  AirframeState r = s;
  r.position += h * d.position_dot;
  r.velocity += h * d.velocity_dot;
  r.rates += h * d.rates_dot;
  r.attitude.coeffs() += h * Eigen::Vector4d(d.attitude_dot(1), d.attitude_dot(2),
                                             d.attitude_dot(3), d.attitude_dot(0));
  r.tail_inflow += h * d.tail_inflow_dot;
  return r;
}
}  // namespace

AirframeState rk4_step(const AirframeParams& p, const AirframeState& s, const AirframeInputs& in,
                       double dt) {
  const AirframeDerivative k1 = airframe_derivative(p, s, in);
  const AirframeDerivative k2 = airframe_derivative(p, add(s, k1, dt / 2), in);
  const AirframeDerivative k3 = airframe_derivative(p, add(s, k2, dt / 2), in);
  const AirframeDerivative k4 = airframe_derivative(p, add(s, k3, dt), in);
  AirframeDerivative sum;
  sum.position_dot =
      (k1.position_dot + 2 * k2.position_dot + 2 * k3.position_dot + k4.position_dot) / 6;
  sum.velocity_dot =
      (k1.velocity_dot + 2 * k2.velocity_dot + 2 * k3.velocity_dot + k4.velocity_dot) / 6;
  sum.rates_dot = (k1.rates_dot + 2 * k2.rates_dot + 2 * k3.rates_dot + k4.rates_dot) / 6;
  sum.attitude_dot =
      (k1.attitude_dot + 2 * k2.attitude_dot + 2 * k3.attitude_dot + k4.attitude_dot) / 6;
  sum.tail_inflow_dot =
      (k1.tail_inflow_dot + 2 * k2.tail_inflow_dot + 2 * k3.tail_inflow_dot + k4.tail_inflow_dot) /
      6;
  AirframeState r = add(s, sum, dt);
  r.attitude.normalize();
  return r;
}

double rotor_induced_velocity(const AirframeParams& p, const AirframeState& s, double thrust) {
  if (thrust <= 0) return 0.0;
  const double area = kPi * p.main_rotor_radius_m * p.main_rotor_radius_m;
  const double edge = std::hypot(s.velocity.x(), s.velocity.y());
  const double axial = -s.velocity.z();  // climb speed along the shaft (approx. body -z)
  // Glauert's momentum equation by Newton iteration from the hover value (bounded: 30 steps).
  double vi = std::sqrt(thrust / (2 * p.air_density * area));
  for (int it = 0; it < 30; ++it) {
    const double vp = std::sqrt(edge * edge + (vi + axial) * (vi + axial));
    const double f = 2 * p.air_density * area * vi * vp - thrust;
    const double df = 2 * p.air_density * area * (vp + vi * (vi + axial) / std::max(vp, 1e-9));
    const double step = f / df;
    vi = std::max(0.0, vi - step);
    if (std::abs(step) < 1e-10) break;
  }
  return vi;
}

Eigen::Matrix<double, 6, 1> trim_residual(const AirframeParams& p, const AirframeState& s,
                                          const AirframeInputs& in) {
  const AirframeDerivative d = airframe_derivative(p, s, in);
  Eigen::Matrix<double, 6, 1> r;
  r << d.velocity_dot, d.rates_dot;
  return r;
}

Vec3 euler_angles(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();  // fus -> earth = Rz(psi) Ry(theta) Rx(phi)
  return Vec3(std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)),
              std::atan2(R(1, 0), R(0, 0)));
}

Eigen::Quaterniond from_euler(double phi, double theta, double psi) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Vec3::UnitZ()) *
                            Eigen::AngleAxisd(theta, Vec3::UnitY()) *
                            Eigen::AngleAxisd(phi, Vec3::UnitX()));
}

}  // namespace heliflex::airframe
