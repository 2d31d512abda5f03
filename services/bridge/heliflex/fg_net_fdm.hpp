// FlightGear's native flight-dynamics packet, FGNetFDM version 24 (FlightGear's
// src/Network/net_fdm.hxx, the version of every released FlightGear including Debian's
// 2020.3): 408 bytes, big-endian (network order), sent over UDP to
// `fgfs --native-fdm=socket,in,RATE,,PORT,udp --fdm=null`. FlightGear refuses a packet of
// another size or version. Pure: the encoding and the values from an airframe state.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "heliflex/geodesy.hpp"

namespace heliflex::fg {

inline constexpr std::uint32_t kNetFdmVersion = 24;
inline constexpr std::size_t kNetFdmSize = 408;

// The fields heliflex fills, in the packet's own units (net_fdm.hxx's comments). Everything
// else of the packet (engines, tanks, wheels, flaps, spoilers) is sent as zero counts or zero.
struct NetFdm {
  double longitude = 0, latitude = 0;  // rad, geodetic
  double altitude = 0;                 // m above sea level (FlightGear's: the ellipsoid)
  float agl = -9999;                   // m; below -9000: FlightGear computes it from its terrain
  float phi = 0, theta = 0, psi = 0;   // rad, roll, pitch, true heading
  float alpha = 0, beta = 0;           // rad, angle of attack, sideslip
  float phidot = 0, thetadot = 0, psidot = 0;         // rad/s, Euler angle rates
  float vcas = 0;                                     // kt, calibrated airspeed
  float climb_rate = 0;                               // ft/s
  float v_north = 0, v_east = 0, v_down = 0;          // ft/s, local frame
  float v_body_u = 0, v_body_v = 0, v_body_w = 0;     // ft/s, body axes
  float a_x_pilot = 0, a_y_pilot = 0, a_z_pilot = 0;  // ft/s^2, specific force, body axes
  std::uint32_t cur_time = 0;                         // unix time (FlightGear ignores it)
  float visibility = 20000;                           // m
  // Normalised control positions (-1..1): FlightGear's /surface-positions/*-pos-norm.
  float elevator = 0, left_aileron = 0, right_aileron = 0, rudder = 0;
};

std::array<std::uint8_t, kNetFdmSize> encode(const NetFdm& f);

// What the bridge knows of the aircraft at one step.
struct AircraftSample {
  geo::GlobePose pose;
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();      // m/s, u v w (still air)
  Eigen::Vector3d rates_body = Eigen::Vector3d::Zero();         // rad/s, p q r
  Eigen::Vector3d velocity_dot_body = Eigen::Vector3d::Zero();  // m/s^2, rate of u v w
  double density_ratio = 1;  // rho / rho_0 of the run's air (the calibrated airspeed)
  // Stick positions (-1..1: longitudinal forward +, lateral right +, pedals right +), when the
  // aircraft's control travel is known; else 0.
  double longitudinal = 0, lateral = 0, pedals = 0;
};

// The packet's values for a sample. Approximations named: calibrated = equivalent airspeed
// (no compressibility correction, under 0.3 % at 120 kt); still air (the airspeed is the
// speed over the ground). The stick as FlightGear's surfaces: elevator = stick forward
// (FlightGear's elevator is positive nose down), aileron = stick right, rudder = right pedal; the
// collective has no field in version 24.
NetFdm net_fdm(const AircraftSample& s, std::uint32_t unix_time);

}  // namespace heliflex::fg
