// The real FlightGear (label visual): fgfs started as a user starts it for heliflex-bridge
// (deploy/README.md "FlightGear and DIS": --fdm=null, --native-fdm on UDP, under xvfb-run and
// dbus-run-session), a short real-time run with the bridge, and FlightGear's own position and
// attitude properties (its HTTP property server) against the recorded airframe state; then a
// screenshot. Without fgfs the test is skipped, saying how to install it.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "heliflex/geodesy.hpp"
#include "run_fixture.hpp"

// Last: cpp-httplib brings <resolv.h>, whose macro _res breaks Eigen's headers after it.
#include <httplib.h>

namespace heliflex::test {
namespace {

using namespace std::chrono_literals;
constexpr double kDeg = std::numbers::pi / 180;
constexpr const char* kFgfs = "/usr/games/fgfs";

class FlightGear : public RunFixture {
 protected:
  int fdm_port() const { return 19600 + domain_; }
  int http_port() const { return 19700 + domain_; }
  void TearDown() override {
    // fgfs under xvfb-run under dbus-run-session: ended by its unique command line.
    const std::string cmd = std::string("pkill -TERM -f 'native-fdm=socket,in,60,,") +
                            std::to_string(fdm_port()) + ",udp'";
    [[maybe_unused]] const int rc = std::system(cmd.c_str());
    if (fg_ && !fg_->wait_for(15)) fg_->signal(SIGKILL);
    fg_.reset();
    RunFixture::TearDown();
  }
  // FlightGear's position and attitude in one reading of its property tree (one request is
  // served within one of its frames, so the two belong to the same packet), or none.
  struct Seen {
    double lat, lon, alt_m, roll, pitch, heading;  // deg, deg, m, deg
  };
  std::optional<Seen> seen() const {
    httplib::Client c("127.0.0.1", http_port());
    c.set_connection_timeout(2);
    c.set_read_timeout(5);
    const auto res = c.Get("/json/?d=2");
    if (!res || res->status != 200) return std::nullopt;
    const auto j = nlohmann::json::parse(res->body, nullptr, false);
    if (!j.is_object() || !j.contains("children")) return std::nullopt;
    std::map<std::string, double> v;
    for (const auto& node : j["children"])
      if (node["name"] == "position" || node["name"] == "orientation")
        for (const auto& ch : node.value("children", nlohmann::json::array()))
          if (ch.contains("value") && ch["value"].is_number()) v[ch["name"]] = ch["value"];
    for (const char* k :
         {"latitude-deg", "longitude-deg", "altitude-ft", "roll-deg", "pitch-deg", "heading-deg"})
      if (!v.count(k)) return std::nullopt;
    return Seen{v["latitude-deg"], v["longitude-deg"], v["altitude-ft"] * 0.3048,
                v["roll-deg"],     v["pitch-deg"],     v["heading-deg"]};
  }
  std::unique_ptr<Process> fg_;
};

TEST_F(FlightGear, FollowsTheBridgeAndMatchesTheRecording) {
  if (!std::filesystem::exists(kFgfs))
    GTEST_SKIP() << "fgfs is not installed: HELIFLEX_WITH_FLIGHTGEAR=1 deploy/setup.sh installs "
                    "it (Debian's flightgear, xvfb, dbus)";
  init(137);
  std::filesystem::create_directories(dir_ / "fg-home");
  fg_ = std::make_unique<Process>(
      "/usr/bin/timeout",
      std::vector<std::string>{"-k",
                               "5",
                               "200",
                               "/usr/bin/env",
                               "FG_HOME=" + (dir_ / "fg-home").string(),
                               "dbus-run-session",
                               "--",
                               "xvfb-run",
                               "-a",
                               "-s",
                               "-screen 0 1024x768x24",
                               kFgfs,
                               "--fdm=null",
                               "--native-fdm=socket,in,60,," + std::to_string(fdm_port()) + ",udp",
                               "--aircraft=ufo",
                               "--airport=KSFO",
                               "--httpd=" + std::to_string(http_port()),
                               "--disable-sound",
                               "--disable-ai-traffic",
                               "--disable-real-weather-fetch",
                               "--timeofday=noon",
                               "--disable-terrasync"},
      (dir_ / "fgfs.log").string());
  const auto t0 = std::chrono::steady_clock::now();
  while (!seen()) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, 150s) << read_file(dir_ / "fgfs.log");
    ASSERT_FALSE(fg_->wait_for(0)) << "fgfs exited: " << read_file(dir_ / "fgfs.log");
    std::this_thread::sleep_for(1s);
  }
  std::printf("FlightGear answered after %.0f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  auto bridge = start(
      "bridge", {"--fg", "127.0.0.1:" + std::to_string(fdm_port()) + "@60", "--name", "bridge-fg"});
  const auto sc = write_scenario(
      "s.yaml",
      "system: bo105\naircraft: bo105.yaml\n"
      "flight: {speed_kt: 60, altitude_m: 300, origin: {heading_deg: 280}}\n"
      "fidelity: {modes_per_dof: 3, elements: 12}\n"
      "trim: {type: free_flight}\nrun: {dt_s: 0.002, duration_s: 8, pacing: real_time}\n"
      "controls:\n  scas: true\n  inputs:\n"
      "    - {control: theta1c, shape: doublet, start_s: 0.5, width_s: 1.5, amplitude_deg: 3}\n");
  FullRun r = start_all(sc, dir_ / "run");
  std::vector<Seen> during;
  while (!r.supervisor->wait_for(0.5))
    if (const auto s = seen()) during.push_back(*s);
  expect_all_exit(r, 0, 120);
  std::this_thread::sleep_for(1s);  // the last state, sent on at 60 Hz, drawn
  const auto end = seen();
  ASSERT_TRUE(end);
  const Seen last = *end;
  // The screenshot, as FlightGear renders it (software GL under Xvfb).
  {
    httplib::Client c("127.0.0.1", http_port());
    c.set_read_timeout(30);
    const auto res = c.Get("/screenshot?type=png");
    ASSERT_TRUE(res && res->status == 200);
    std::ofstream(dir_ / "flightgear.png", std::ios::binary) << res->body;
    EXPECT_GT(res->body.size(), 10000u);
    EXPECT_EQ(res->body.substr(1, 3), "PNG");
  }
  bridge->signal(SIGTERM);
  ASSERT_TRUE(bridge->wait_for(10));

  // The recording on the globe.
  const geo::Origin origin{37.618972 * kDeg, -122.374889 * kDeg, 280 * kDeg, 0};
  std::vector<std::pair<Eigen::Vector3d, Seen>> rows;
  {
    for (const auto& v : csv_numbers(dir_ / "run" / "airframe_state.csv")) {
      const Eigen::Quaterniond q(v[11], v[12], v[13], v[14]);
      const auto pose = geo::globe_pose(origin, {v[2], v[3], v[4]}, q, Eigen::Vector3d::Zero());
      const geo::Euler321 e = geo::euler321(pose.body_to_ned);
      rows.push_back({geo::ecef_from_geodetic(pose.position),
                      {pose.position.latitude / kDeg, pose.position.longitude / kDeg,
                       pose.position.height, e.phi / kDeg, e.theta / kDeg, e.psi / kDeg}});
    }
  }
  ASSERT_GT(rows.size(), 3000u);
  // FlightGear keeps the geodetic position as 32-bit floats of radians (measured by hand-made
  // packets: one at 37.5 N 122.25 W comes back 0.22 m south and 0.62 m east, one at 60 N 10 E
  // 0.33 m south, one at 0 N 0 E exactly; 37.5 and 122.25 are exact in a float of degrees, not
  // of radians). The tolerance is 0.5 m plus that float's spacing at the place, in metres (0.38 m
  // north and 1.20 m east at KSFO).
  const auto tolerance_m = [](const Seen& s) {
    const auto ulp = [](double rad) {
      const float f = std::abs(static_cast<float>(rad));
      return static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
    };
    const double lat = s.lat * kDeg, lon = s.lon * kDeg;
    return 0.5 + std::hypot(ulp(lat) * geo::meridian_radius(lat),
                            ulp(lon) * geo::prime_vertical_radius(lat) * std::cos(lat));
  };
  // The recorded state a reading shows: among those within the position tolerance, the one whose
  // attitude is nearest; its attitude must be within 0.2 deg. None: FlightGear not yet driven.
  const auto shown = [&](const Seen& s, double& att_err_deg) -> std::optional<std::size_t> {
    const Eigen::Vector3d x = geo::ecef_from_geodetic({s.lat * kDeg, s.lon * kDeg, s.alt_m});
    const double tol = tolerance_m(s);
    std::optional<std::size_t> best;
    att_err_deg = 1e9;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if ((rows[k].first - x).norm() > tol) continue;
      const Seen& w = rows[k].second;
      const double e = std::max({std::abs(s.roll - w.roll), std::abs(s.pitch - w.pitch),
                                 std::abs(std::remainder(s.heading - w.heading, 360.0))});
      if (e < att_err_deg) att_err_deg = e, best = k;
    }
    return best;
  };
  // At the end FlightGear shows the last state the bridge read (the writers send it the newest
  // state once per 1/60 s: the last is at most that before the run's last step).
  double err = 0;
  const auto end_k = shown(last, err);
  ASSERT_TRUE(end_k) << "FlightGear's last position is no recorded state's";
  EXPECT_LT(err, 0.2);
  EXPECT_GE(*end_k + 25, rows.size())
      << "FlightGear's last is step " << *end_k << " of " << rows.size();
  std::printf(
      "FlightGear at the end: %.6f %.6f %.2f m, roll %.3f pitch %.3f heading %.3f deg; "
      "recorded step %zu of %zu: %.6f %.6f %.2f m, %.3f %.3f %.3f (tolerance %.2f m)\n",
      last.lat, last.lon, last.alt_m, last.roll, last.pitch, last.heading, *end_k, rows.size(),
      rows[*end_k].second.lat, rows[*end_k].second.lon, rows[*end_k].second.alt_m,
      rows[*end_k].second.roll, rows[*end_k].second.pitch, rows[*end_k].second.heading,
      tolerance_m(last));
  // During the flight every reading (once FlightGear is driven) shows a recorded state, later
  // ones later states.
  std::size_t last_k = 0, moving = 0;
  for (const auto& s : during) {
    const auto k = shown(s, err);
    if (!k) continue;
    EXPECT_LT(err, 0.2) << "step " << *k;
    EXPECT_GE(*k, last_k);
    moving += *k > last_k;
    last_k = *k;
  }
  EXPECT_GE(moving, 5u) << during.size() << " readings";
}

}  // namespace
}  // namespace heliflex::test
