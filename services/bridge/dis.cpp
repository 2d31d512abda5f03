#include "heliflex/dis.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace heliflex::dis {
namespace {

class BigEndianWriter {
 public:
  explicit BigEndianWriter(std::uint8_t* out) : out_(out) {}
  void u8(std::uint8_t v) { *out_++ = v; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v >> 8));
    u8(static_cast<std::uint8_t>(v));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v >> 16));
    u16(static_cast<std::uint16_t>(v));
  }
  void f32(double v) { u32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
  void f64(double v) {
    const auto b = std::bit_cast<std::uint64_t>(v);
    u32(static_cast<std::uint32_t>(b >> 32));
    u32(static_cast<std::uint32_t>(b));
  }
  void type(const EntityType& t) {
    u8(t.kind);
    u8(t.domain);
    u16(t.country);
    u8(t.category);
    u8(t.subcategory);
    u8(t.specific);
    u8(t.extra);
  }

 private:
  std::uint8_t* out_;
};

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

}  // namespace

std::uint32_t timestamp(double time_s) {
  double past = std::fmod(time_s, 3600.0);
  if (past < 0) past += 3600.0;
  const auto units =
      static_cast<std::uint32_t>(std::min(past / 3600.0 * 2147483648.0, 2147483647.0));
  return units << 1;  // low bit 0: relative
}

std::array<std::uint8_t, kEntityStateSize> encode(const EntityState& s) {
  std::array<std::uint8_t, kEntityStateSize> out{};
  BigEndianWriter w(out.data());
  // PDU header
  w.u8(kProtocolVersion);
  w.u8(s.exercise);
  w.u8(kEntityStatePdu);
  w.u8(kEntityInformationFamily);
  w.u32(timestamp(s.time_s));
  w.u16(static_cast<std::uint16_t>(kEntityStateSize));
  w.u8(0);  // PDU status
  w.u8(0);  // padding
  w.u16(s.id.site);
  w.u16(s.id.application);
  w.u16(s.id.entity);
  w.u8(s.force);
  w.u8(0);  // number of variable parameter records
  w.type(s.type);
  w.type(s.type);  // alternative entity type: the same
  for (int i = 0; i < 3; ++i) w.f32(s.velocity[i]);
  for (int i = 0; i < 3; ++i) w.f64(s.location[i]);
  const geo::Euler321 e = geo::euler321(s.body_to_ecef);
  w.f32(e.psi);
  w.f32(e.theta);
  w.f32(e.phi);
  w.u32(0);  // appearance: an air platform, undamaged, no lights
  w.u8(kDrmRvw);
  for (int i = 0; i < 15; ++i) w.u8(0);  // other dead-reckoning parameters: none
  for (int i = 0; i < 3; ++i) w.f32(s.acceleration[i]);
  for (int i = 0; i < 3; ++i) w.f32(s.angular_velocity[i]);
  w.u8(1);  // marking character set: ASCII
  for (std::size_t i = 0; i < 11; ++i)
    w.u8(i < s.marking.size() ? static_cast<std::uint8_t>(s.marking[i]) : 0);
  w.u32(0);  // capabilities
  return out;
}

EntityState entity_state(const geo::GlobePose& pose, const Eigen::Vector3d& velocity_body,
                         const Eigen::Vector3d& rates_body,
                         const Eigen::Vector3d& velocity_dot_body, double time_s) {
  EntityState s;
  const Eigen::Matrix3d n2e = geo::ned_to_ecef(pose.position.latitude, pose.position.longitude);
  s.time_s = time_s;
  s.location = geo::ecef_from_geodetic(pose.position);
  s.velocity = n2e * pose.velocity_ned;
  // The inertial acceleration in the run's flat earth (the rate of the body components plus
  // the turn of the axes), in ECEF axes.
  s.acceleration = n2e * (pose.body_to_ned * (velocity_dot_body + rates_body.cross(velocity_body)));
  s.angular_velocity = rates_body;
  s.body_to_ecef = n2e * pose.body_to_ned;
  return s;
}

Extrapolated extrapolate(const EntityState& s, double dt) {
  Extrapolated x;
  x.location = s.location + s.velocity * dt + 0.5 * s.acceleration * dt * dt;
  const Eigen::Vector3d turn = s.angular_velocity * dt;
  const double angle = turn.norm();
  const Eigen::Matrix3d step = angle > 1e-12
                                   ? Eigen::AngleAxisd(angle, turn / angle).toRotationMatrix()
                                   : Eigen::Matrix3d(Eigen::Matrix3d::Identity() + skew(turn));
  x.body_to_ecef = s.body_to_ecef * step;
  return x;
}

bool DeadReckoningSender::must_send(const EntityState& now) const {
  if (!last_) return true;
  const double dt = now.time_s - last_->time_s;
  if (dt < 0 || dt >= kHeartbeatS) return true;
  const Extrapolated x = extrapolate(*last_, dt);
  if ((x.location - now.location).norm() > kPositionThresholdM) return true;
  const Eigen::AngleAxisd off(Eigen::Matrix3d(x.body_to_ecef.transpose() * now.body_to_ecef));
  return std::abs(off.angle()) > kOrientationThresholdRad;
}

}  // namespace heliflex::dis
