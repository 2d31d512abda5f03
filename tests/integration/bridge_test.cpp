// heliflex-bridge (deploy/README.md "FlightGear and DIS") beside a real-time run: what it sends
// to FlightGear and to DIS, received here on loopback UDP and decoded by the test's own
// decoder (offsets of the formats' layouts), by Debian's tshark (Wireshark's DIS dissector) and
// by the Open-DIS project's JavaScript decoder (npm open-dis), against the run's recording. And:
// a bridge whose FlightGear is not listening stays quiet; bad options are refused naming them.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "heliflex/dis.hpp"
#include "heliflex/geodesy.hpp"
#include "run_fixture.hpp"

namespace heliflex::test {
namespace {

using namespace std::chrono_literals;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Every datagram that arrives on a loopback UDP port, from start to stop.
class UdpCapture {
 public:
  explicit UdpCapture(int port) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const int yes = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    const int big = 4 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot bind UDP port " + std::to_string(port));
    thread_ = std::thread([this] {
      std::vector<std::uint8_t> buf(65536);
      while (!stop_) {
        pollfd p{fd_, POLLIN, 0};
        if (poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
        if (n < 0) continue;
        std::lock_guard<std::mutex> lk(mu_);
        packets_.emplace_back(buf.begin(), buf.begin() + n);
      }
    });
  }
  ~UdpCapture() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    close(fd_);
  }
  std::vector<std::vector<std::uint8_t>> packets() {
    std::lock_guard<std::mutex> lk(mu_);
    return packets_;
  }

 private:
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::vector<std::vector<std::uint8_t>> packets_;
  std::thread thread_;
};

// Big-endian reads at a byte offset.
std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}
std::uint16_t be16(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8) | b[at + 1]);
}
float bef(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::bit_cast<float>(be32(b, at));
}
double bed(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::bit_cast<double>((std::uint64_t{be32(b, at)} << 32) | be32(b, at + 4));
}

// A recorded airframe state row on the globe (the bridge's geodesy, checked in bridge_test.cpp
// against published points).
struct Recorded {
  double t;
  geo::GlobePose pose;
  Vector3d ecef;
  Matrix3d body_to_ecef;
};

std::vector<Recorded> recorded(const std::filesystem::path& csv, const geo::Origin& o) {
  std::vector<Recorded> out;
  for (const auto& v : csv_numbers(csv)) {
    const Eigen::Quaterniond q(v[11], v[12], v[13], v[14]);
    Recorded r;
    r.t = v[1];
    r.pose = geo::globe_pose(o, {v[2], v[3], v[4]}, q, q * Vector3d(v[5], v[6], v[7]));
    r.ecef = geo::ecef_from_geodetic(r.pose.position);
    r.body_to_ecef =
        geo::ned_to_ecef(r.pose.position.latitude, r.pose.position.longitude) * r.pose.body_to_ned;
    out.push_back(r);
  }
  return out;
}

double angle_between(const Matrix3d& a, const Matrix3d& b) {
  return std::abs(Eigen::AngleAxisd(Matrix3d(a.transpose() * b)).angle());
}

// The PDUs as a capture file (pcap, link type raw IPv4) that tshark reads: each payload in an
// IPv4 and UDP header to the DIS port.
void write_pcap(const std::filesystem::path& file, const std::vector<std::vector<std::uint8_t>>& p,
                int port) {
  std::ofstream out(file, std::ios::binary);
  const auto put = [&](const void* d, std::size_t n) {
    out.write(static_cast<const char*>(d), static_cast<std::streamsize>(n));
  };
  const std::uint32_t magic = 0xa1b2c3d4, snap = 65535, link = 101;  // LINKTYPE_RAW
  const std::uint16_t major = 2, minor = 4;
  const std::int32_t zone = 0;
  const std::uint32_t sig = 0;
  put(&magic, 4), put(&major, 2), put(&minor, 2), put(&zone, 4), put(&sig, 4), put(&snap, 4),
      put(&link, 4);
  std::uint32_t sec = 1766372400;
  for (const auto& pdu : p) {
    std::vector<std::uint8_t> pkt(28 + pdu.size(), 0);
    const std::uint16_t total = static_cast<std::uint16_t>(pkt.size());
    pkt[0] = 0x45;
    pkt[2] = static_cast<std::uint8_t>(total >> 8), pkt[3] = static_cast<std::uint8_t>(total);
    pkt[8] = 64, pkt[9] = 17;  // TTL, UDP
    pkt[12] = 127, pkt[15] = 1, pkt[16] = 127, pkt[19] = 1;
    std::uint32_t sum = 0;  // the IPv4 header checksum
    for (int i = 0; i < 20; i += 2) sum += (pkt[i] << 8) | pkt[i + 1];
    while (sum >> 16) sum = (sum & 0xffff) + (sum >> 16);
    pkt[10] = static_cast<std::uint8_t>(~sum >> 8), pkt[11] = static_cast<std::uint8_t>(~sum);
    const std::uint16_t ulen = static_cast<std::uint16_t>(8 + pdu.size());
    pkt[20] = 0xc3, pkt[21] = 0x50;  // source port 50000
    pkt[22] = static_cast<std::uint8_t>(port >> 8), pkt[23] = static_cast<std::uint8_t>(port);
    pkt[24] = static_cast<std::uint8_t>(ulen >> 8), pkt[25] = static_cast<std::uint8_t>(ulen);
    std::copy(pdu.begin(), pdu.end(), pkt.begin() + 28);  // UDP checksum 0: none
    const std::uint32_t usec = 0, len = static_cast<std::uint32_t>(pkt.size());
    ++sec;
    put(&sec, 4), put(&usec, 4), put(&len, 4), put(&len, 4);
    put(pkt.data(), pkt.size());
  }
}

std::string run_command(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (const std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  return out;
}

class Bridge : public RunFixture {
 protected:
  // A Bo 105 trimmed at 60 kt and flown 20 s in real time at the live fidelity (3 modes, uniform
  // inflow) with the SCAS: a doublet in each cyclic and a pedal step turn it about.
  static std::string scenario(double duration_s) {
    return "system: bo105\naircraft: bo105.yaml\n"
           "flight: {speed_kt: 60, altitude_m: 300, origin: {latitude_deg: 37.5, "
           "longitude_deg: -122.25, heading_deg: 280, elevation_m: 4}}\n"
           "fidelity: {modes_per_dof: 3, elements: 12}\n"
           "trim: {type: free_flight}\n"
           "run: {dt_s: 0.002, duration_s: " +
           std::to_string(duration_s) +
           ", pacing: real_time}\n"
           "controls:\n  scas: true\n  inputs:\n"
           "    - {control: theta1c, shape: doublet, start_s: 0.5, width_s: 1, amplitude_deg: 2}\n"
           "    - {control: theta1s, shape: doublet, start_s: 4, width_s: 1, amplitude_deg: 1}\n"
           "    - {control: theta0tr, shape: step, start_s: 8, amplitude_deg: 2}\n";
  }
  static geo::Origin origin() {
    constexpr double d = std::numbers::pi / 180;
    return {37.5 * d, -122.25 * d, 280 * d, 4};
  }
  int fg_port() const { return 19000 + domain_; }
  int dis_port() const { return 19300 + domain_; }
};

// 20 s of flight: every FlightGear packet is v24, 408 bytes, and one of the recorded states
// (position within 1 cm, attitude within float precision); every DIS PDU decodes (ours, tshark
// with none malformed, open-dis) to the ids, type and marking asked for and to the recorded
// state at its timestamp; a receiver dead reckoning from the PDUs stays within the standard's
// thresholds of every recorded state.
TEST_F(Bridge, FlightGearAndDisCarryTheRecordedFlight) {
  init(170);
  UdpCapture fg(fg_port()), dis(dis_port());
  auto bridge =
      start("bridge", {"--fg", "127.0.0.1:" + std::to_string(fg_port()) + "@60", "--dis",
                       "127.0.0.1:" + std::to_string(dis_port()), "--dis-exercise", "3",
                       "--dis-site", "11", "--dis-application", "22", "--dis-entity", "33",
                       "--dis-marking", "HELIFLEX-1", "--rate", "120", "--name", "bridge-test"});
  const auto sc = write_scenario("s.yaml", scenario(20.0));
  FullRun r = start_all(sc, dir_ / "run");
  expect_all_exit(r, 0, 120);
  std::this_thread::sleep_for(300ms);
  bridge->signal(SIGTERM);
  ASSERT_TRUE(bridge->wait_for(10));
  EXPECT_EQ(*bridge->exit_code(), 130) << log("bridge");
  const auto rows = recorded(dir_ / "run" / "airframe_state.csv", origin());
  ASSERT_GT(rows.size(), 9000u);
  const double dt = rows[1].t - rows[0].t;

  // FlightGear.
  const auto fgp = fg.packets();
  EXPECT_GT(fgp.size(), 20u * 60 * 8 / 10) << "at 60 Hz over 20 s";
  std::size_t matched = 0;
  for (const auto& p : fgp) {
    ASSERT_EQ(p.size(), 408u);
    ASSERT_EQ(be32(p, 0), 24u);
    const double lon = bed(p, 8), lat = bed(p, 16), alt = bed(p, 24);
    const geo::Euler321 e{bef(p, 36), bef(p, 40), bef(p, 44)};
    const Vector3d x = geo::ecef_from_geodetic({lat, lon, alt});
    const Recorded* best = nullptr;
    double dmin = 1e30;
    for (const auto& row : rows)
      if (const double d = (row.ecef - x).norm(); d < dmin) dmin = d, best = &row;
    if (dmin > 0.01) continue;  // a state of the trim's evaluations, before the flight
    ++matched;
    const geo::Euler321 want = geo::euler321(best->pose.body_to_ned);
    EXPECT_NEAR(e.phi, want.phi, 2e-6);
    EXPECT_NEAR(e.theta, want.theta, 2e-6);
    EXPECT_NEAR(std::remainder(e.psi - want.psi, 2 * std::numbers::pi), 0, 2e-6);
  }
  EXPECT_GT(matched, fgp.size() * 9 / 10) << matched << " of " << fgp.size();

  // DIS: our decoding against the recording at each PDU's timestamp.
  const auto pdus = dis.packets();
  ASSERT_GE(pdus.size(), 3u);
  std::vector<dis::EntityState> sent;
  for (const auto& p : pdus) {
    ASSERT_EQ(p.size(), 144u);
    EXPECT_EQ(p[0], 7);
    EXPECT_EQ(p[1], 3);
    EXPECT_EQ(p[2], 1);
    EXPECT_EQ(p[3], 1);
    EXPECT_EQ(be16(p, 8), 144);
    EXPECT_EQ(be16(p, 12), 11);
    EXPECT_EQ(be16(p, 14), 22);
    EXPECT_EQ(be16(p, 16), 33);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(&p[129]), 10), "HELIFLEX-1");
    EXPECT_EQ(p[88], 4);  // DRM(R, V, W)
    const std::uint32_t ts = be32(p, 4);
    EXPECT_EQ(ts & 1u, 0u);
    dis::EntityState s;
    s.time_s = (ts >> 1) * 3600.0 / 2147483648.0;
    s.location = {bed(p, 48), bed(p, 56), bed(p, 64)};
    s.velocity = {bef(p, 36), bef(p, 40), bef(p, 44)};
    s.body_to_ecef = (Eigen::AngleAxisd(bef(p, 72), Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(bef(p, 76), Vector3d::UnitY()) *
                      Eigen::AngleAxisd(bef(p, 80), Vector3d::UnitX()))
                         .toRotationMatrix();
    s.acceleration = {bef(p, 104), bef(p, 108), bef(p, 112)};
    s.angular_velocity = {bef(p, 116), bef(p, 120), bef(p, 124)};
    const auto k = static_cast<std::size_t>(std::llround((s.time_s - rows[0].t) / dt));
    if (k >= rows.size() || std::abs(rows[k].t - s.time_s) > 1e-5) continue;  // a trim state
    EXPECT_LT((rows[k].ecef - s.location).norm(), 1e-3) << "t " << s.time_s;
    EXPECT_LT(angle_between(rows[k].body_to_ecef, s.body_to_ecef), 1e-5) << "t " << s.time_s;
    sent.push_back(s);
  }
  ASSERT_GE(sent.size(), 3u);
  // A receiver's extrapolation from the newest PDU at every recorded state after the first one.
  double worst_m = 0, worst_rad = 0, worst_gap = 0, worst_t = 0, worst_from = 0;
  std::size_t j = 0;
  for (const auto& row : rows) {
    if (row.t < sent.front().time_s) continue;
    while (j + 1 < sent.size() && sent[j + 1].time_s <= row.t + 1e-9) ++j;
    const auto x = dis::extrapolate(sent[j], row.t - sent[j].time_s);
    worst_m = std::max(worst_m, (x.location - row.ecef).norm());
    const double a = angle_between(x.body_to_ecef, row.body_to_ecef);
    if (a > worst_rad) worst_t = row.t, worst_from = sent[j].time_s;
    worst_rad = std::max(worst_rad, a);
  }
  for (std::size_t i = 1; i < sent.size(); ++i)
    worst_gap = std::max(worst_gap, sent[i].time_s - sent[i - 1].time_s);
  std::printf(
      "DIS: %zu PDUs over %.1f s (longest gap %.2f s); dead reckoning: worst %.3f m, "
      "%.3f deg (at t %.3f s, from the PDU of %.3f s)\n",
      sent.size(), rows.back().t - rows.front().t, worst_gap, worst_m,
      worst_rad * 180 / std::numbers::pi, worst_t, worst_from);
  // The sender checks each state it reads (--rate 120: 120 a second of wall-clock time): between
  // two checks the error may grow past the threshold by what a check interval adds, most in the
  // doublet's roll acceleration. Measured at 60 a second: 1.01-1.04 m and 3.14-3.44 deg.
  EXPECT_LT(worst_m, dis::kPositionThresholdM * 1.15);
  EXPECT_LT(worst_rad, dis::kOrientationThresholdRad * 1.15);
  EXPECT_LE(worst_gap, dis::kHeartbeatS + 0.1);

  // tshark (Wireshark's DIS dissector): every PDU decoded, none malformed, the same values.
  if (!std::filesystem::exists("/usr/bin/tshark")) {
    ADD_FAILURE() << "tshark is not installed (deploy/setup.sh installs it for the tests)";
  } else {
    const auto pcap = dir_ / "dis.pcap";
    write_pcap(pcap, pdus, dis_port());
    const std::string decode = "-d udp.port==" + std::to_string(dis_port()) + ",dis";
    const std::string fields = run_command(
        "tshark -r " + pcap.string() + " " + decode +
        " -T fields -E separator=, -e dis.proto_ver -e dis.entity_id_site"
        " -e dis.entity_id_application -e dis.entity_id_entity -e dis.entity_location.x"
        " -e dis.entity_location.y -e dis.entity_location.z -e dis.entity_orientation.psi"
        " -e dis.entity_marking 2>/dev/null");
    std::stringstream ss(fields);
    std::string line;
    std::size_t n = 0;
    while (std::getline(ss, line)) {
      ASSERT_LT(n, pdus.size()) << fields;
      const auto& p = pdus[n++];
      std::vector<std::string> c;
      std::stringstream ls(line);
      std::string cell;
      while (std::getline(ls, cell, ',')) c.push_back(cell);
      ASSERT_EQ(c.size(), 9u) << line;
      EXPECT_EQ(c[0], "7");
      EXPECT_EQ(c[1], "11");
      EXPECT_EQ(c[2], "22");
      EXPECT_EQ(c[3], "33");
      EXPECT_NEAR(std::stod(c[4]), bed(p, 48), 1e-3);
      EXPECT_NEAR(std::stod(c[5]), bed(p, 56), 1e-3);
      EXPECT_NEAR(std::stod(c[6]), bed(p, 64), 1e-3);
      EXPECT_NEAR(std::stod(c[7]), bef(p, 72), 1e-5);
      EXPECT_EQ(c[8], "HELIFLEX-1");
    }
    EXPECT_EQ(n, pdus.size()) << fields;
    const std::string bad = run_command("tshark -r " + pcap.string() + " " + decode +
                                        " -Y '_ws.malformed || _ws.expert.severity >= error' "
                                        "2>/dev/null | wc -l");
    EXPECT_EQ(std::stoi(bad), 0) << "malformed PDUs";
  }

  // open-dis (npm): the Open-DIS project's decoder.
  const std::filesystem::path js = HELIFLEX_DIS_JS_DIR;
  {
    std::ofstream hex(dir_ / "pdus.hex");
    for (const auto& p : pdus) {
      for (auto b : p) hex << std::hex << std::setw(2) << std::setfill('0') << int(b);
      hex << "\n";
    }
  }
  const auto j_out = nlohmann::json::parse(
      run_command("node " + (js / "decode.js").string() + " < " + (dir_ / "pdus.hex").string()),
      nullptr, false);
  ASSERT_TRUE(j_out.is_array()) << "open-dis decoder failed";
  ASSERT_EQ(j_out.size(), pdus.size());
  for (std::size_t i = 0; i < pdus.size(); ++i) {
    const auto& d = j_out[i];
    const auto& p = pdus[i];
    EXPECT_EQ(d["version"], 7);
    EXPECT_EQ(d["exercise"], 3);
    EXPECT_EQ(d["length"], 144);
    EXPECT_EQ(d["site"], 11);
    EXPECT_EQ(d["application"], 22);
    EXPECT_EQ(d["entity"], 33);
    EXPECT_EQ(d["kind"], 1);
    EXPECT_EQ(d["domain"], 2);
    EXPECT_EQ(d["country"], 78);
    EXPECT_EQ(d["category"], 20);
    EXPECT_EQ(d["subcategory"], 1);
    EXPECT_EQ(d["algorithm"], 4);
    EXPECT_EQ(d["marking"], "HELIFLEX-1");
    EXPECT_DOUBLE_EQ(d["x"].get<double>(), bed(p, 48));
    EXPECT_DOUBLE_EQ(d["z"].get<double>(), bed(p, 64));
    EXPECT_FLOAT_EQ(d["phi"].get<float>(), bef(p, 80));
  }
}

// FlightGear not listening: the bridge sends anyway (an unconnected socket gets no refusals) and
// logs nothing per packet; a FlightGear that starts late gets the stream at once.
TEST_F(Bridge, QuietWhileFlightGearIsNotListening) {
  init(171);
  auto bridge =
      start("bridge", {"--fg", "127.0.0.1:" + std::to_string(fg_port()), "--name", "quiet"});
  const auto sc = write_scenario("s.yaml", scenario(6.0));
  FullRun r = start_all(sc, dir_ / "run");
  // Nobody on the port for the first seconds of the flight, then a listener.
  std::this_thread::sleep_for(6s);
  std::size_t late = 0;
  {
    UdpCapture fg(fg_port());
    std::this_thread::sleep_for(1s);
    late = fg.packets().size();
  }
  expect_all_exit(r, 0, 120);
  bridge->signal(SIGTERM);
  ASSERT_TRUE(bridge->wait_for(10));
  EXPECT_EQ(*bridge->exit_code(), 130);
  EXPECT_GT(late, 30u) << "a late listener gets packets at once";
  const std::string text = log("bridge");
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_LT(lines, 12u) << text;  // start-up, the run, the end: never a line per packet
  EXPECT_EQ(text.find("[warning]"), std::string::npos) << text;
  EXPECT_EQ(text.find("[error]"), std::string::npos) << text;
}

// Bad options: each refused with exit code 2 naming the option.
TEST_F(Bridge, BadOptionsAreRefusedNamingThem) {
  init(172);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "--fg/--dis: nothing to send"},
      {{"--fg", "127.0.0.1"}, "--fg: '127.0.0.1': expected HOST:PORT[@HZ]"},
      {{"--fg", "127.0.0.1:99999"}, "the port must be 1 to 65535"},
      {{"--fg", "127.0.0.1:5500@0"}, "the rate after '@' must be 1 to 240"},
      {{"--dis", "127.0.0.1:3000@10"}, "--dis: '127.0.0.1:3000@10': takes no rate"},
      {{"--dis", "no.such.host.invalid:3000"}, "--dis: 'no.such.host.invalid' is not an IPv4"},
      {{"--dis", "127.0.0.1:3000", "--dis-marking", "A-MARKING-TOO-LONG"}, "1 to 11 characters"},
  };
  int i = 0;
  for (const auto& [args, want] : cases) {
    const std::string name = "bad" + std::to_string(i++);
    auto p = start("bridge", args, name);
    ASSERT_TRUE(p->wait_for(kProcessDeadline));
    EXPECT_EQ(*p->exit_code(), 2) << name;
    EXPECT_NE(log(name).find(want), std::string::npos) << log(name);
  }
}

}  // namespace
}  // namespace heliflex::test
