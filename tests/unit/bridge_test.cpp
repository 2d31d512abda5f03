// heliflex-bridge's pure parts: geodesy against published reference points, the FlightGear
// native-FDM v24 packet and the DIS Entity State PDU against golden bytes written by a second,
// independent encoder here (field offsets from the formats' own layouts, not the bridge's
// sequential writers), the DIS Euler angles, and the sender's dead reckoning.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "heliflex/dis.hpp"
#include "heliflex/fg_net_fdm.hpp"
#include "heliflex/geodesy.hpp"

namespace heliflex::test {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using geo::Geodetic;

// ---- geodesy ---------------------------------------------------------------------------------

// WGS-84's defining axes (NIMA TR8350.2, Table 3.1 and 3.3: b = 6356752.3142 m).
TEST(Geodesy, AxesOfTheEllipsoid) {
  const Vector3d eq = geo::ecef_from_geodetic({0, 0, 0});
  EXPECT_NEAR(eq.x(), 6378137.0, 1e-6);
  EXPECT_NEAR(eq.y(), 0, 1e-6);
  EXPECT_NEAR(eq.z(), 0, 1e-6);
  const Vector3d pole = geo::ecef_from_geodetic({90 * kDeg, 0, 0});
  EXPECT_NEAR(pole.z(), 6356752.3142, 1e-4);
  EXPECT_NEAR(std::hypot(pole.x(), pole.y()), 0, 1e-6);
}

// GeographicLib's CartConvert examples (its manual page): "33.3 44.4 6000" gives the geocentric
// "3816209.60 3737108.55 3485109.57" and, local to the origin "33 44 20", the east-north-up
// "37288.97 33374.29 5783.64"; printed to 0.01 m.
TEST(Geodesy, GeographicLibCartConvertExamples) {
  const Geodetic g{33.3 * kDeg, 44.4 * kDeg, 6000};
  const Vector3d x = geo::ecef_from_geodetic(g);
  EXPECT_NEAR(x.x(), 3816209.60, 0.01);
  EXPECT_NEAR(x.y(), 3737108.55, 0.01);
  EXPECT_NEAR(x.z(), 3485109.57, 0.01);
  const Vector3d o = geo::ecef_from_geodetic({33 * kDeg, 44 * kDeg, 20});
  const Vector3d ned = geo::ned_to_ecef(33 * kDeg, 44 * kDeg).transpose() * (x - o);
  EXPECT_NEAR(ned.y(), 37288.97, 0.01);  // east
  EXPECT_NEAR(ned.x(), 33374.29, 0.01);  // north
  EXPECT_NEAR(-ned.z(), 5783.64, 0.01);  // up
  const Geodetic back = geo::geodetic_from_ecef(x);
  EXPECT_NEAR(back.latitude, g.latitude, 1e-12);
  EXPECT_NEAR(back.longitude, g.longitude, 1e-12);
  EXPECT_NEAR(back.height, g.height, 1e-6);
}

// Round trips over the globe, from below the sea to orbit, and the local axes orthonormal.
TEST(Geodesy, GeodeticFromEcefInvertsEcefFromGeodetic) {
  for (double lat : {-89.0, -60.0, -10.0, 0.0, 0.001, 37.6, 85.0})
    for (double lon : {-179.9, -122.4, 0.0, 44.4, 180.0})
      for (double h : {-500.0, 0.0, 8848.0, 400e3}) {
        const Geodetic g{lat * kDeg, lon * kDeg, h};
        const Geodetic b = geo::geodetic_from_ecef(geo::ecef_from_geodetic(g));
        EXPECT_NEAR(b.latitude, g.latitude, 1e-12) << lat << " " << lon << " " << h;
        EXPECT_NEAR(std::remainder(b.longitude - g.longitude, 2 * std::numbers::pi), 0, 1e-12);
        EXPECT_NEAR(b.height, g.height, 1e-6);
        const Matrix3d r = geo::ned_to_ecef(g.latitude, g.longitude);
        EXPECT_LT((r.transpose() * r - Matrix3d::Identity()).norm(), 1e-14);
        EXPECT_NEAR(r.determinant(), 1, 1e-14);
      }
}

// The length of a degree on WGS-84 at 45 deg (the standard tables, e.g. NGA's: 111.132 km of
// latitude, 78.847 km of longitude): the flat earth's north and east metres per degree.
TEST(Geodesy, DegreeLengthsAt45Degrees) {
  EXPECT_NEAR(geo::meridian_radius(45 * kDeg) * kDeg, 111132, 0.5);
  EXPECT_NEAR(geo::prime_vertical_radius(45 * kDeg) * std::cos(45 * kDeg) * kDeg, 78847, 0.5);
  // The run 1 km north and 1 km east of an origin at 45 deg, 100 m up.
  const geo::Origin o{45 * kDeg, 10 * kDeg, 0, 0};
  const auto p =
      geo::globe_pose(o, {1000, 1000, -100}, Eigen::Quaterniond::Identity(), Vector3d::Zero());
  EXPECT_NEAR((p.position.latitude - o.latitude) / kDeg * (geo::meridian_radius(o.latitude) + 100),
              1000 / kDeg, 1e-6);
  EXPECT_NEAR(p.position.height, 100, 1e-12);
}

// The origin's heading turns the run's axes: heading 90 deg puts the run's x axis east, and a
// body yawed 10 deg in the run heads 100 deg true; the run's z = 0 lies at the elevation.
TEST(Geodesy, OriginHeadingAndElevation) {
  const geo::Origin o{37.6 * kDeg, -122.4 * kDeg, 90 * kDeg, 12};
  const Eigen::Quaterniond yaw10(Eigen::AngleAxisd(10 * kDeg, Vector3d::UnitZ()));
  const auto p = geo::globe_pose(o, {1000, 0, -500}, yaw10, {40, 0, 0});
  EXPECT_NEAR(p.position.latitude, o.latitude, 1e-12);
  EXPECT_GT(p.position.longitude, o.longitude);
  EXPECT_NEAR((p.position.longitude - o.longitude) *
                  (geo::prime_vertical_radius(o.latitude) + 512) * std::cos(o.latitude),
              1000, 1e-6);
  EXPECT_NEAR(p.position.height, 512, 1e-12);
  EXPECT_NEAR(geo::euler321(p.body_to_ned).psi, 100 * kDeg, 1e-12);
  EXPECT_NEAR(p.velocity_ned.y(), 40, 1e-12);  // the run's north is east
  EXPECT_NEAR(p.velocity_ned.x(), 0, 1e-12);
}

// ---- an independent big-endian writer at fixed offsets ---------------------------------------

struct Golden {
  std::vector<std::uint8_t> bytes;
  explicit Golden(std::size_t n) : bytes(n, 0) {}
  void u8(std::size_t at, std::uint8_t v) { bytes.at(at) = v; }
  void u16(std::size_t at, std::uint16_t v) {
    const std::uint16_t be = __builtin_bswap16(v);
    std::memcpy(&bytes.at(at + 1) - 1, &be, 2);
  }
  void u32(std::size_t at, std::uint32_t v) {
    const std::uint32_t be = __builtin_bswap32(v);
    std::memcpy(&bytes.at(at + 3) - 3, &be, 4);
  }
  void f32(std::size_t at, float v) {
    std::uint32_t raw;
    std::memcpy(&raw, &v, 4);
    u32(at, raw);
  }
  void f64(std::size_t at, double v) {
    std::uint64_t raw;
    std::memcpy(&raw, &v, 8);
    const std::uint64_t be = __builtin_bswap64(raw);
    std::memcpy(&bytes.at(at + 7) - 7, &be, 8);
  }
};

template <std::size_t N>
void expect_bytes(const std::array<std::uint8_t, N>& got, const Golden& want) {
  ASSERT_EQ(want.bytes.size(), N);
  for (std::size_t i = 0; i < N; ++i) EXPECT_EQ(got[i], want.bytes[i]) << "byte " << i;
}

// ---- FlightGear native FDM -----------------------------------------------------------------

// FGNetFDM v24 (net_fdm.hxx): offsets of the fields heliflex fills; the rest stays 0.
TEST(FlightGearNetFdm, GoldenPacketVersion24) {
  fg::NetFdm f;
  f.longitude = -2.1358;
  f.latitude = 0.6565;
  f.altitude = 512.25;
  f.agl = -9999;
  f.phi = 0.01f, f.theta = -0.02f, f.psi = 3.0f, f.alpha = 0.03f, f.beta = -0.04f;
  f.phidot = 0.05f, f.thetadot = -0.06f, f.psidot = 0.07f;
  f.vcas = 78.5f, f.climb_rate = -1.5f;
  f.v_north = 130.1f, f.v_east = -2.2f, f.v_down = 3.3f;
  f.v_body_u = 131.0f, f.v_body_v = 0.4f, f.v_body_w = -5.5f;
  f.a_x_pilot = 0.6f, f.a_y_pilot = -0.7f, f.a_z_pilot = -32.2f;
  f.cur_time = 1766372400u;
  f.visibility = 20000;
  f.elevator = 0.11f, f.left_aileron = -0.22f, f.right_aileron = 0.22f, f.rudder = 0.33f;
  Golden g(408);
  g.u32(0, 24);  // version; padding at 4
  g.f64(8, f.longitude);
  g.f64(16, f.latitude);
  g.f64(24, f.altitude);
  const float floats[] = {f.agl,        f.phi,      f.theta,     f.psi,       f.alpha,
                          f.beta,       f.phidot,   f.thetadot,  f.psidot,    f.vcas,
                          f.climb_rate, f.v_north,  f.v_east,    f.v_down,    f.v_body_u,
                          f.v_body_v,   f.v_body_w, f.a_x_pilot, f.a_y_pilot, f.a_z_pilot};
  for (std::size_t i = 0; i < 20; ++i) g.f32(32 + 4 * i, floats[i]);  // agl 32 .. A_Z_pilot 108
  // stall_warning 112, slip_deg 116, num_engines 120 (0), eng_state 124, engine floats 140..283,
  // num_tanks 284, fuel_quantity 288, num_wheels 304, wow 308, gear 320..355: all 0.
  g.u32(356, f.cur_time);
  // warp 360 = 0
  g.f32(364, f.visibility);
  g.f32(368, f.elevator);
  // elevator_trim_tab 372, left_flap 376, right_flap 380
  g.f32(384, f.left_aileron);
  g.f32(388, f.right_aileron);
  g.f32(392, f.rudder);
  // nose_wheel 396, speedbrake 400, spoilers 404
  expect_bytes(fg::encode(f), g);
}

// A level aircraft heading north at 80 kt in sea-level air: the packet's units and signs.
TEST(FlightGearNetFdm, LevelFlightValues) {
  fg::AircraftSample s;
  const double v = 80 * 0.514444;
  s.pose = geo::globe_pose({37.6 * kDeg, -122.4 * kDeg, 0, 0}, {0, 0, -500},
                           Eigen::Quaterniond::Identity(), {v, 0, 0});
  s.velocity_body = {v, 0, 0};
  s.density_ratio = 0.5;
  s.longitudinal = 0.25;
  const fg::NetFdm f = fg::net_fdm(s, 0);
  EXPECT_NEAR(f.altitude, 500, 1e-9);
  EXPECT_FLOAT_EQ(f.agl, -9999.0f);  // FlightGear's terrain gives it
  EXPECT_NEAR(f.vcas, 80 * std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(f.v_north, v / 0.3048, 1e-3);
  EXPECT_NEAR(f.climb_rate, 0, 1e-6);
  EXPECT_NEAR(f.psi, 0, 1e-7);
  // Unaccelerated: the specific force is -g along body z (up), in ft/s^2.
  EXPECT_NEAR(f.a_z_pilot, -9.80665 / 0.3048, 1e-4);
  EXPECT_NEAR(f.a_x_pilot, 0, 1e-6);
  EXPECT_FLOAT_EQ(f.elevator, 0.25f);  // stick forward: FlightGear's elevator, nose down
}

// ---- DIS -----------------------------------------------------------------------------------

// IEEE 1278.1-2012 Entity State PDU (7.2.2, Table 152): 144 bytes with no variable parameters.
TEST(DisEntityState, GoldenPdu) {
  dis::EntityState s;
  s.exercise = 7;
  s.id = {11, 22, 33};
  s.force = 1;
  s.time_s = 1800;  // half past: 2^30 units, relative
  s.location = {-2700000.25, -4290000.5, 3870000.75};
  s.velocity = {1.5, -2.5, 3.5};
  s.acceleration = {0.1, 0.2, -0.3};
  s.angular_velocity = {0.01, -0.02, 0.03};
  s.body_to_ecef =
      (Eigen::AngleAxisd(0.3, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.2, Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.1, Vector3d::UnitX()))
          .toRotationMatrix();
  s.marking = "BO105";
  Golden g(144);
  g.u8(0, 7);          // protocol version
  g.u8(1, 7);          // exercise
  g.u8(2, 1);          // PDU type: entity state
  g.u8(3, 1);          // protocol family: entity information/interaction
  g.u32(4, 1u << 31);  // timestamp: 1800 s of 3600 in units of 2^-31 hours, shifted, relative
  g.u16(8, 144);
  g.u16(12, 11);
  g.u16(14, 22);
  g.u16(16, 33);
  g.u8(18, 1);                         // force
  g.u8(19, 0);                         // variable parameters
  for (std::size_t at : {20u, 28u}) {  // entity type and alternative type: 1.2.78.20.1.0.0
    g.u8(at, 1);
    g.u8(at + 1, 2);
    g.u16(at + 2, 78);
    g.u8(at + 4, 20);
    g.u8(at + 5, 1);
  }
  for (int i = 0; i < 3; ++i) g.f32(36 + 4 * i, static_cast<float>(s.velocity[i]));
  for (int i = 0; i < 3; ++i) g.f64(48 + 8 * i, s.location[i]);
  g.f32(72, 0.3f);   // psi
  g.f32(76, -0.2f);  // theta
  g.f32(80, 0.1f);   // phi
  // appearance 84 = 0
  g.u8(88, 4);  // DRM(R, V, W); other parameters 89..103 = 0
  for (int i = 0; i < 3; ++i) g.f32(104 + 4 * i, static_cast<float>(s.acceleration[i]));
  for (int i = 0; i < 3; ++i) g.f32(116 + 4 * i, static_cast<float>(s.angular_velocity[i]));
  g.u8(128, 1);  // ASCII
  const char* m = "BO105";
  for (int i = 0; i < 5; ++i) g.u8(129 + i, static_cast<std::uint8_t>(m[i]));
  // capabilities 140 = 0
  const auto got = dis::encode(s);
  // The angles go through float: compare those 12 bytes as floats, the rest exactly.
  for (std::size_t i = 0; i < 144; ++i) {
    if (i < 72 || i >= 84) {
      EXPECT_EQ(got[i], g.bytes[i]) << "byte " << i;
    }
  }
  for (std::size_t at = 72; at < 84; at += 4) {
    std::uint32_t a = 0, b = 0;
    for (int k = 0; k < 4; ++k) {
      a = (a << 8) | got[at + k];
      b = (b << 8) | g.bytes[at + k];
    }
    EXPECT_NEAR(std::bit_cast<float>(a), std::bit_cast<float>(b), 1e-6) << "byte " << at;
  }
}

// The standard's orientation: psi, theta, phi of the body relative to ECEF. At 0 N 0 E, level
// and heading east, the body's x is ECEF +Y, its y (right: south) -Z, its z (down) -X: psi 90,
// theta 0, phi -90 deg. And for any attitude and place the angles rebuild the body axes
// (Rz(psi) Ry(theta) Rx(phi)).
TEST(DisEntityState, EulerAnglesRelativeToEcef) {
  const Eigen::Quaterniond east(Eigen::AngleAxisd(90 * kDeg, Vector3d::UnitZ()));
  const auto pose = geo::globe_pose({0, 0, 0, 0}, {0, 0, -100}, east, Vector3d::Zero());
  const auto s = dis::entity_state(pose, Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), 0);
  const geo::Euler321 e = geo::euler321(s.body_to_ecef);
  EXPECT_NEAR(e.psi, 90 * kDeg, 1e-12);
  EXPECT_NEAR(e.theta, 0, 1e-12);
  EXPECT_NEAR(e.phi, -90 * kDeg, 1e-12);
  for (double lat : {-50.0, 10.0, 37.6})
    for (double yaw : {-170.0, 15.0, 200.0}) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw * kDeg, Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(8 * kDeg, Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(-25 * kDeg, Vector3d::UnitX()));
      const auto p =
          geo::globe_pose({lat * kDeg, 20 * kDeg, 0, 0}, {0, 0, -300}, q, Vector3d::Zero());
      const auto st = dis::entity_state(p, Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero(), 0);
      const geo::Euler321 a = geo::euler321(st.body_to_ecef);
      const Matrix3d rebuilt = (Eigen::AngleAxisd(a.psi, Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(a.theta, Vector3d::UnitY()) *
                                Eigen::AngleAxisd(a.phi, Vector3d::UnitX()))
                                   .toRotationMatrix();
      EXPECT_LT((rebuilt - st.body_to_ecef).norm(), 1e-12) << lat << " " << yaw;
      // The body's down axis is the local down: -(ECEF position direction) nearly (geodetic).
      const Vector3d down =
          st.body_to_ecef * (q.toRotationMatrix().transpose() * Vector3d::UnitZ());
      EXPECT_NEAR(down.dot(-st.location.normalized()), 1, 1e-5);
    }
}

// DRM(R, V, W) extrapolation: second order in position, the body turned by omega dt.
TEST(DisDeadReckoning, ExtrapolationClosedForm) {
  dis::EntityState s;
  s.location = {1, 2, 3};
  s.velocity = {10, 0, -2};
  s.acceleration = {0, 1, 0};
  s.angular_velocity = {0, 0, 0.1};  // yaw rate about the body z
  const auto x = dis::extrapolate(s, 2.0);
  EXPECT_NEAR((x.location - Vector3d(21, 4, -1)).norm(), 0, 1e-12);
  EXPECT_NEAR(geo::euler321(x.body_to_ecef).psi, 0.2, 1e-12);
}

// The sender: the first PDU, then only past a threshold (1 m, 3 deg) or on the 5 s heartbeat,
// or when the time goes back.
TEST(DisDeadReckoning, SendsPastThresholdsAndOnHeartbeat) {
  dis::DeadReckoningSender dr;
  dis::EntityState s;
  s.velocity = {40, 0, 0};
  EXPECT_TRUE(dr.must_send(s));
  dr.sent(s);
  dis::EntityState n = s;
  n.time_s = 1.0;
  n.location = {40.9, 0, 0};  // 0.9 m off the extrapolation
  EXPECT_FALSE(dr.must_send(n));
  n.location = {41.1, 0, 0};  // 1.1 m
  EXPECT_TRUE(dr.must_send(n));
  n.location = {40, 0, 0};
  n.body_to_ecef = Eigen::AngleAxisd(2.9 * kDeg, Vector3d::UnitX()).toRotationMatrix();
  EXPECT_FALSE(dr.must_send(n));
  n.body_to_ecef = Eigen::AngleAxisd(3.1 * kDeg, Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(dr.must_send(n));
  n.body_to_ecef = Matrix3d::Identity();
  n.time_s = 4.99;
  n.location = {40 * 4.99, 0, 0};
  EXPECT_FALSE(dr.must_send(n));
  n.time_s = 5.0;
  n.location = {200, 0, 0};
  EXPECT_TRUE(dr.must_send(n));  // heartbeat
  n.time_s = -0.5;
  n.location = {-20, 0, 0};
  EXPECT_TRUE(dr.must_send(n));  // a rollback or a new run
}

TEST(DisEntityState, TimestampIsRelativeTimePastTheHour) {
  EXPECT_EQ(dis::timestamp(0), 0u);
  EXPECT_EQ(dis::timestamp(1800), 1u << 31);
  EXPECT_EQ(dis::timestamp(3600 + 1800), 1u << 31);
  EXPECT_EQ(dis::timestamp(900) & 1u, 0u);
}

}  // namespace
}  // namespace heliflex::test
