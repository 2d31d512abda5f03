// DIS (IEEE 1278.1-2012, protocol version 7) Entity State PDUs for the aircraft, and the
// sender's side of dead reckoning: a PDU goes out when a receiver's extrapolation of the last
// one would drift past the thresholds, or on the heartbeat. Pure: the encoding and the
// decision; heliflex-bridge sends the bytes over UDP.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "heliflex/geodesy.hpp"

namespace heliflex::dis {

inline constexpr std::uint8_t kProtocolVersion = 7;  // IEEE 1278.1-2012
inline constexpr std::uint8_t kEntityStatePdu = 1;   // PDU type
inline constexpr std::uint8_t kEntityInformationFamily = 1;
inline constexpr std::size_t kEntityStateSize = 144;  // bytes, with no variable parameters
inline constexpr std::uint8_t kDrmRvw = 4;  // dead reckoning DRM(R, V, W): rotating, 2nd order
// The standard's defaults (IEEE 1278.1-2012, the symbolic names DRA_POS_THRESH_DFLT,
// DRA_ORIENT_THRESH_DFLT, HBT_ESPDU_DFLT).
inline constexpr double kPositionThresholdM = 1.0;
inline constexpr double kOrientationThresholdRad = 3.0 * 3.14159265358979323846 / 180;
inline constexpr double kHeartbeatS = 5.0;
inline constexpr int kDefaultPort = 3000;  // the port DIS applications listen on by convention

// SISO-REF-010 (v28, 2020-05-07) entity type: platform (1), air (2), Germany (78), attack
// helicopter (20), "Eurocopter BO 105/PAH-1/VBH/BSH-1" (subcategory 1, uid 16354).
struct EntityType {
  std::uint8_t kind = 1, domain = 2;
  std::uint16_t country = 78;
  std::uint8_t category = 20, subcategory = 1, specific = 0, extra = 0;
};

struct EntityId {
  std::uint16_t site = 1, application = 1, entity = 1;
};

// One Entity State PDU's content.
struct EntityState {
  std::uint8_t exercise = 1;
  EntityId id;
  std::uint8_t force = 1;  // 1 friendly, 2 opposing, 3 neutral, 0 other
  EntityType type;
  double time_s = 0;  // the run's simulated time (relative timestamp: its time past the hour)
  Eigen::Vector3d location = Eigen::Vector3d::Zero();          // m, ECEF
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s, ECEF
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();      // m/s^2, ECEF
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s, body axes
  Eigen::Matrix3d body_to_ecef = Eigen::Matrix3d::Identity();  // columns: body axes in ECEF
  std::string marking = "BO105";                               // at most 11 ASCII characters
};

// The PDU timestamp of a time: its fraction of the hour in units of 3600 s / 2^31, the low bit
// 0 (relative: the sender's own clock, here the run's simulated time).
std::uint32_t timestamp(double time_s);

// The PDU's 144 bytes (big-endian). Orientation: the standard's Euler angles psi, theta, phi of
// the body axes relative to the ECEF axes (rotations z, y, x).
std::array<std::uint8_t, kEntityStateSize> encode(const EntityState& s);

// The entity state of an aircraft pose on the globe, with its body rates and the rate of its
// body-axis velocity components (the airframe state's u_dot, v_dot, w_dot).
EntityState entity_state(const geo::GlobePose& pose, const Eigen::Vector3d& velocity_body,
                         const Eigen::Vector3d& rates_body,
                         const Eigen::Vector3d& velocity_dot_body, double time_s);

// A receiver's DRM(R, V, W) extrapolation of `s` by dt: location + v dt + a dt^2 / 2, and the
// body axes turned by the body angular velocity times dt.
struct Extrapolated {
  Eigen::Vector3d location;
  Eigen::Matrix3d body_to_ecef;
};
Extrapolated extrapolate(const EntityState& s, double dt);

// The sender's decision: the last PDU sent, and whether `now` must be sent (the first one; a
// receiver's extrapolation of the last off by more than the position or orientation
// threshold; the heartbeat since the last; a time that went back, as a new run or a rollback).
class DeadReckoningSender {
 public:
  bool must_send(const EntityState& now) const;
  void sent(const EntityState& s) { last_ = s; }
  const std::optional<EntityState>& last() const { return last_; }

 private:
  std::optional<EntityState> last_;
};

}  // namespace heliflex::dis
