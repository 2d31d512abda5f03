#include "heliflex/fg_net_fdm.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace heliflex::fg {
namespace {

constexpr double kFt = 0.3048;    // m per ft (exact)
constexpr double kKt = 0.514444;  // m/s per kt (1852 m / 3600 s)
constexpr double kG = 9.80665;    // m/s^2, standard gravity (CGPM 1901)

// Writes big-endian values one after another, as net_fdm.hxx lays them out.
class BigEndianWriter {
 public:
  explicit BigEndianWriter(std::uint8_t* out) : out_(out) {}
  void u32(std::uint32_t v) {
    for (int i = 3; i >= 0; --i) *out_++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) {
    const auto b = std::bit_cast<std::uint64_t>(v);
    u32(static_cast<std::uint32_t>(b >> 32));
    u32(static_cast<std::uint32_t>(b));
  }
  void zeros(std::size_t n, bool is_float = true) {
    for (std::size_t i = 0; i < n; ++i) is_float ? f32(0.0f) : u32(0);
  }
  std::size_t written(const std::uint8_t* start) const {
    return static_cast<std::size_t>(out_ - start);
  }

 private:
  std::uint8_t* out_;
};

}  // namespace

std::array<std::uint8_t, kNetFdmSize> encode(const NetFdm& f) {
  std::array<std::uint8_t, kNetFdmSize> out{};
  BigEndianWriter w(out.data());
  w.u32(kNetFdmVersion);
  w.u32(0);  // padding
  w.f64(f.longitude);
  w.f64(f.latitude);
  w.f64(f.altitude);
  for (float v :
       {f.agl,      f.phi,      f.theta,    f.psi,        f.alpha,     f.beta,     f.phidot,
        f.thetadot, f.psidot,   f.vcas,     f.climb_rate, f.v_north,   f.v_east,   f.v_down,
        f.v_body_u, f.v_body_v, f.v_body_w, f.a_x_pilot,  f.a_y_pilot, f.a_z_pilot})
    w.f32(v);
  w.f32(0);           // stall_warning
  w.f32(0);           // slip_deg
  w.u32(0);           // num_engines (none: FlightGear leaves its engine properties alone)
  w.zeros(4, false);  // eng_state[4]
  w.zeros(9 * 4);     // rpm, fuel_flow, fuel_px, egt, cht, mp_osi, tit, oil_temp, oil_px [4]
  w.u32(0);           // num_tanks
  w.zeros(4);         // fuel_quantity[4]
  w.u32(0);           // num_wheels
  w.zeros(3, false);  // wow[3]
  w.zeros(3 * 3);     // gear_pos, gear_steer, gear_compression [3]
  w.u32(f.cur_time);
  w.i32(0);  // warp
  w.f32(f.visibility);
  w.f32(f.elevator);
  w.f32(0);  // elevator_trim_tab
  w.f32(0);  // left_flap
  w.f32(0);  // right_flap
  w.f32(f.left_aileron);
  w.f32(f.right_aileron);
  w.f32(f.rudder);
  w.zeros(3);  // nose_wheel, speedbrake, spoilers
  return out;
}

NetFdm net_fdm(const AircraftSample& s, std::uint32_t unix_time) {
  NetFdm f;
  const geo::GlobePose& p = s.pose;
  f.latitude = p.position.latitude;
  f.longitude = p.position.longitude;
  f.altitude = p.position.height;
  const geo::Euler321 e = geo::euler321(p.body_to_ned);
  f.phi = static_cast<float>(e.phi);
  f.theta = static_cast<float>(e.theta);
  double psi = std::fmod(e.psi, 2 * std::numbers::pi);
  if (psi < 0) psi += 2 * std::numbers::pi;
  f.psi = static_cast<float>(psi);
  const Eigen::Vector3d& v = s.velocity_body;
  f.alpha = static_cast<float>(std::atan2(v.z(), v.x()));
  f.beta = static_cast<float>(
      std::asin(v.norm() > 1e-9 ? std::clamp(v.y() / v.norm(), -1.0, 1.0) : 0.0));
  // Euler angle rates from the body rates (the 3-2-1 kinematic equations); at +-90 deg pitch
  // the yaw and roll rates are undefined and sent as 0.
  const double cp = std::cos(e.phi), sp = std::sin(e.phi), ct = std::cos(e.theta);
  const double p_ = s.rates_body.x(), q = s.rates_body.y(), r = s.rates_body.z();
  f.thetadot = static_cast<float>(q * cp - r * sp);
  if (std::abs(ct) > 1e-6) {
    f.psidot = static_cast<float>((q * sp + r * cp) / ct);
    f.phidot = static_cast<float>(p_ + (q * sp + r * cp) * std::tan(e.theta));
  }
  f.vcas = static_cast<float>(v.norm() * std::sqrt(s.density_ratio) / kKt);
  f.climb_rate = static_cast<float>(-p.velocity_ned.z() / kFt);
  f.v_north = static_cast<float>(p.velocity_ned.x() / kFt);
  f.v_east = static_cast<float>(p.velocity_ned.y() / kFt);
  f.v_down = static_cast<float>(p.velocity_ned.z() / kFt);
  f.v_body_u = static_cast<float>(v.x() / kFt);
  f.v_body_v = static_cast<float>(v.y() / kFt);
  f.v_body_w = static_cast<float>(v.z() / kFt);
  // Specific force at the CG in body axes: the inertial acceleration less gravity.
  const Eigen::Vector3d accel = s.velocity_dot_body + s.rates_body.cross(v);
  const Eigen::Vector3d gravity_body = p.body_to_ned.transpose() * Eigen::Vector3d(0, 0, kG);
  const Eigen::Vector3d specific = accel - gravity_body;
  f.a_x_pilot = static_cast<float>(specific.x() / kFt);
  f.a_y_pilot = static_cast<float>(specific.y() / kFt);
  f.a_z_pilot = static_cast<float>(specific.z() / kFt);
  f.cur_time = unix_time;
  f.elevator = static_cast<float>(s.longitudinal);
  f.left_aileron = static_cast<float>(s.lateral);
  f.right_aileron = static_cast<float>(-s.lateral);
  f.rudder = static_cast<float>(s.pedals);
  return f;
}

}  // namespace heliflex::fg
