// From the run's flat earth to the globe: WGS-84 geodetic coordinates and Earth-centred,
// Earth-fixed (ECEF) positions, for the outputs that place the aircraft on the Earth
// (heliflex-bridge: FlightGear's native FDM, DIS entity state). Pure: no DDS, no sockets.
//
// WGS-84: NIMA TR8350.2 (3rd ed., 2000), a = 6378137 m, 1/f = 298.257223563. Geodetic <-> ECEF
// by the closed form and a fixed-point iteration (Heiskanen & Moritz, Physical Geodesy, 5-3).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace heliflex::geo {

inline constexpr double kWgs84A = 6378137.0;                 // m, semi-major axis
inline constexpr double kWgs84F = 1.0 / 298.257223563;       // flattening
inline constexpr double kWgs84E2 = kWgs84F * (2 - kWgs84F);  // first eccentricity squared

struct Geodetic {
  double latitude = 0;   // rad, geodetic
  double longitude = 0;  // rad, east positive
  double height = 0;     // m above the ellipsoid
};

Eigen::Vector3d ecef_from_geodetic(const Geodetic& g);
// Converges to 1e-12 rad and 1e-6 m anywhere off the Earth's centre.
Geodetic geodetic_from_ecef(const Eigen::Vector3d& ecef);

// Radii of curvature at a latitude: in the meridian (M) and in the prime vertical (N).
double meridian_radius(double latitude);
double prime_vertical_radius(double latitude);

// Columns: the local north, east and down unit vectors in ECEF (a vector's NED components to
// its ECEF components).
Eigen::Matrix3d ned_to_ecef(double latitude, double longitude);

// Euler angles (3-2-1: yaw psi, pitch theta, roll phi) of a body whose axes `body_to_frame`
// maps into a frame (columns: the body's x, y, z in the frame). phi and psi in (-pi, pi].
struct Euler321 {
  double phi = 0, theta = 0, psi = 0;  // rad
};
Euler321 euler321(const Eigen::Matrix3d& body_to_frame);

// Where the run's flat earth lies (scenario flight.origin): its origin's geodetic latitude and
// longitude, the true heading of its x axis, and the height above the ellipsoid of its z = 0
// (the run's sea level).
struct Origin {
  double latitude = 0;   // rad
  double longitude = 0;  // rad
  double heading = 0;    // rad, true heading of the run's x axis (0: the run's north is true north)
  double elevation = 0;  // m
};

// The aircraft on the globe: position, attitude and velocity in the local north-east-down frame
// at that position.
struct GlobePose {
  Geodetic position;
  Eigen::Matrix3d body_to_ned = Eigen::Matrix3d::Identity();  // columns: body axes in local NED
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();     // m/s
};

// The run's earth-axes position (x, y along the run's north and east, z down, m), attitude
// (quaternion body -> run earth axes) and earth-axes velocity on the globe. Approximation named:
// the flat earth is laid on the ellipsoid by the radii of curvature at the origin (north
// distance / (M + h) of latitude, east distance / ((N + h) cos lat0) of longitude, height
// elevation - z), and the run's "down" is the local down wherever the aircraft is. Distances
// along the origin's meridian and parallel are kept; the attitude is relative to the local
// horizon. Valid for a run that stays within tens of kilometres of the origin (its gravity is
// one direction) and away from the poles (|latitude| <= 85 deg, flight.origin's range).
GlobePose globe_pose(const Origin& o, const Eigen::Vector3d& run_position,
                     const Eigen::Quaterniond& body_to_run, const Eigen::Vector3d& run_velocity);

}  // namespace heliflex::geo
