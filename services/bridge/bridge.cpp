// heliflex-bridge (heliflex/bridge.hpp).
#include "heliflex/bridge.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <numbers>
#include <thread>

#include "heliflex/dds/convert.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/scenario.hpp"

namespace heliflex::dds {
namespace {

constexpr double kRad = std::numbers::pi / 180;
constexpr double kSeaLevelDensity = 1.225;  // kg/m^3, ISA (ICAO Doc 7488)

Eigen::Vector3d eig(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

// A UDP socket to one destination. A destination that is not listening is no error here (an
// unconnected socket gets no ICMP refusals); a send that fails is logged once per kind of
// failure, and once more when sending works again, never per packet.
class UdpSender {
 public:
  UdpSender(const UdpTarget& t, const std::string& option, bool broadcast) : label_(option) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const std::string port = std::to_string(t.port);
    if (const int rc = getaddrinfo(t.host.c_str(), port.c_str(), &hints, &res); rc != 0 || !res)
      throw ConfigError("(command line)", option,
                        "'" + t.host +
                            "' is not an IPv4 address or a host name this host "
                            "resolves (" +
                            gai_strerror(rc) + ")");
    std::memcpy(&addr_, res->ai_addr, sizeof(addr_));
    freeaddrinfo(res);
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0)
      throw std::runtime_error("cannot open a UDP socket: " + std::string(strerror(errno)));
    const int yes = 1;
    if (broadcast) setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &yes, sizeof(yes));
    label_ += " " + t.host + ":" + port;
  }
  ~UdpSender() {
    if (fd_ >= 0) close(fd_);
  }
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  template <std::size_t N>
  void send(const std::array<std::uint8_t, N>& bytes) {
    const ssize_t n = sendto(fd_, bytes.data(), N, MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&addr_), sizeof(addr_));
    if (n == static_cast<ssize_t>(N)) {
      ++sent_;
      if (failing_ != 0) spdlog::info("{}: sending again", label_);
      failing_ = 0;
      return;
    }
    const int e = n < 0 ? errno : EMSGSIZE;
    if (e != failing_)
      spdlog::warn("{}: cannot send ({}); keeps trying, said once", label_, strerror(e));
    failing_ = e;
    ++failed_;
  }
  unsigned long long sent() const { return sent_; }
  unsigned long long failed() const { return failed_; }

 private:
  std::string label_;
  sockaddr_in addr_{};
  int fd_ = -1;
  int failing_ = 0;
  unsigned long long sent_ = 0, failed_ = 0;
};

class Bridge {
 public:
  Bridge(const CommonCli& cli, const BridgeOptions& o)
      : o_(o),
        node_(observer_dds(cli.dds), "heliflex-bridge"),
        status_(node_, kObserverService, o.name),
        config_r_(node_, topic::kRunConfig, QosClass::kState),
        airframe_r_(node_, topic::kAirframeState, QosClass::kData, true, 1.0 / o.read_rate_hz),
        controls_r_(node_, topic::kControlInputs, QosClass::kData, true, 1.0 / o.read_rate_hz),
        trim_r_(node_, topic::kTrimResult, QosClass::kState) {
    for (const auto& t : o.fg) {
      fg_.push_back(std::make_unique<UdpSender>(t, "--fg", false));
      fg_period_.push_back(1.0 / t.rate_hz);
      fg_next_.push_back(SteadyClock::now());
    }
    if (o.dis) dis_ = std::make_unique<UdpSender>(*o.dis, "--dis", true);
    std::string note = "bridge:";
    for (const auto& t : o.fg)
      note += " FlightGear " + t.host + ":" + std::to_string(t.port) + "@" + fmt_rate(t.rate_hz);
    if (o.dis) note += " DIS " + o.dis->host + ":" + std::to_string(o.dis->port);
    status_.set_note(note);
    spdlog::info("{}", note);
  }

  int run() {
    double tick_hz = o_.read_rate_hz;
    for (const auto& t : o_.fg) tick_hz = std::max(tick_hz, t.rate_hz);
    const auto period = std::chrono::duration<double>(1.0 / tick_hz);
    auto next = SteadyClock::now();
    while (!g_stop_requested) {
      next += std::chrono::duration_cast<SteadyClock::duration>(period);
      std::this_thread::sleep_until(next);
      if (SteadyClock::now() > next + std::chrono::milliseconds(500)) next = SteadyClock::now();
      drain();
      send_flightgear();
    }
    spdlog::info("stopped: {} FlightGear packets, {} DIS PDUs sent", fg_sent(),
                 dis_ ? dis_->sent() : 0ULL);
    status_.set_state(heliflex::SERVICE_DONE);
    return exit_code::kSignal;
  }

 private:
  static std::string fmt_rate(double hz) {
    char b[32];
    std::snprintf(b, sizeof b, "%g Hz", hz);
    return b;
  }
  unsigned long long fg_sent() const {
    unsigned long long n = 0;
    for (const auto& s : fg_) n += s->sent();
    return n;
  }

  void drain() {
    heliflex::RunConfig c;
    while (config_r_.take(c)) {
      if (c.run_id() == run_id_) continue;
      run_id_ = c.run_id();
      airframe_.reset();
      controls_.reset();
      dr_ = dis::DeadReckoningSender{};
      status_.set_run(run_id_);
      status_.set_state(heliflex::SERVICE_RUNNING);
      try {
        run_ = bridge_run(parse_scenario(c.scenario_yaml(), c.scenario_name()));
      } catch (const std::exception& e) {
        run_.reset();
        spdlog::warn("run {}: its scenario gives no place on the globe ({}); not sent", run_id_,
                     e.what());
        continue;
      }
      if (!run_->controls.problem.empty())
        spdlog::info("no stick positions for the control surfaces: {}", run_->controls.problem);
      spdlog::info("sending run {} (origin {:.6f} {:.6f} deg, heading {:.1f} deg)", run_id_,
                   run_->origin.latitude / kRad, run_->origin.longitude / kRad,
                   run_->origin.heading / kRad);
    }
    heliflex::TrimResult trim;
    while (trim_r_.take(trim))
      if (run_ && trim.run_id() == run_id_ && trim.converged() && run_->controls.trim)
        trimmed_controls(trim, *run_->controls.trim);
    ControlSample cs;
    while (controls_r_.take(controls_msg_)) {
      if (controls_msg_.run_id() != run_id_) continue;
      from_idl(controls_msg_, cs);
      if (!controls_ || cs.step > controls_->step) controls_ = cs;
    }
    AirframeSample a;
    while (airframe_r_.take(airframe_msg_)) {
      if (airframe_msg_.run_id() != run_id_ || !run_) continue;
      from_idl(airframe_msg_, a);
      // A later step, or an earlier one after a rollback (restart_on_fault) or a new trim.
      airframe_ = a;
      sample_ = aircraft_sample(*run_, a, controls_ ? &*controls_ : nullptr);
      send_dis(a);
    }
  }

  void send_dis(const AirframeSample& a) {
    if (!dis_ || !sample_) return;
    dis::EntityState s = dis::entity_state(sample_->pose, sample_->velocity_body,
                                           sample_->rates_body, sample_->velocity_dot_body, a.t);
    const dis::EntityState& k = o_.dis_template;
    s.exercise = k.exercise;
    s.id = k.id;
    s.force = k.force;
    s.type = k.type;
    s.marking = k.marking;
    if (!dr_.must_send(s)) return;
    dis_->send(dis::encode(s));
    dr_.sent(s);
    status_.set_step(a.step, a.t);
  }

  void send_flightgear() {
    if (!sample_) return;
    const auto now = SteadyClock::now();
    const auto packet =
        fg::encode(fg::net_fdm(*sample_, static_cast<std::uint32_t>(std::time(nullptr))));
    for (std::size_t i = 0; i < fg_.size(); ++i) {
      if (now < fg_next_[i]) continue;
      fg_next_[i] += std::chrono::duration_cast<SteadyClock::duration>(
          std::chrono::duration<double>(fg_period_[i]));
      if (now > fg_next_[i] + std::chrono::milliseconds(500)) fg_next_[i] = now;
      fg_[i]->send(packet);
    }
    if (airframe_) status_.set_step(airframe_->step, airframe_->t);
  }

  BridgeOptions o_;
  Node node_;
  StatusPublisher status_;
  Reader<heliflex::RunConfig, heliflex::RunConfigPubSubType> config_r_;
  Reader<heliflex::AirframeState, heliflex::AirframeStatePubSubType> airframe_r_;
  Reader<heliflex::ControlInputs, heliflex::ControlInputsPubSubType> controls_r_;
  Reader<heliflex::TrimResult, heliflex::TrimResultPubSubType> trim_r_;
  heliflex::AirframeState airframe_msg_;
  heliflex::ControlInputs controls_msg_;
  std::vector<std::unique_ptr<UdpSender>> fg_;
  std::vector<double> fg_period_;
  std::vector<SteadyClock::time_point> fg_next_;
  std::unique_ptr<UdpSender> dis_;
  dis::DeadReckoningSender dr_;
  std::string run_id_;
  std::optional<BridgeRun> run_;
  std::optional<AirframeSample> airframe_;
  std::optional<ControlSample> controls_;
  std::optional<fg::AircraftSample> sample_;
};

}  // namespace

std::string default_bridge_name() {
  return default_observer_name("bridge");
}

UdpTarget parse_udp_target(const std::string& text, const std::string& option, double default_rate,
                           bool rate_allowed) {
  const auto bad = [&](const std::string& why) {
    return ConfigError("(command line)", option, "'" + text + "': " + why);
  };
  UdpTarget t;
  std::string addr = text;
  t.rate_hz = default_rate;
  if (const auto at = text.find('@'); at != std::string::npos) {
    if (!rate_allowed) throw bad("takes no rate (HOST:PORT)");
    addr = text.substr(0, at);
    const std::string r = text.substr(at + 1);
    char* end = nullptr;
    const double hz = std::strtod(r.c_str(), &end);
    if (r.empty() || *end != '\0' || !(hz >= 1 && hz <= 240))
      throw bad("the rate after '@' must be 1 to 240 (packets a second)");
    t.rate_hz = hz;
  }
  parse_host_port(addr, option, text,
                  rate_allowed ? "expected HOST:PORT[@HZ], e.g. 127.0.0.1:5500@60"
                               : "expected HOST:PORT, e.g. 127.0.0.1:3000",
                  t.host, t.port);
  return t;
}

BridgeRun bridge_run(const Scenario& s) {
  BridgeRun r;
  r.origin = {s.origin.latitude_deg * kRad, s.origin.longitude_deg * kRad,
              s.origin.heading_deg * kRad, s.origin.elevation_m};
  if (s.system == "bo105") {
    r.density_ratio = flight_atmosphere(s).density_kg_m3 / kSeaLevelDensity;
    r.controls = control_reference(s);
  } else {
    r.controls.problem = "system " + s.system + " has no helicopter controls";
  }
  return r;
}

fg::AircraftSample aircraft_sample(const BridgeRun& run, const AirframeSample& a,
                                   const ControlSample* controls) {
  fg::AircraftSample s;
  const Eigen::Quaterniond q(a.quaternion[0], a.quaternion[1], a.quaternion[2], a.quaternion[3]);
  s.velocity_body = eig(a.velocity);
  s.rates_body = eig(a.rates);
  s.velocity_dot_body = eig(a.velocity_dot);
  s.pose = geo::globe_pose(run.origin, eig(a.position), q, q * s.velocity_body);
  s.density_ratio = run.density_ratio;
  if (controls && run.controls.travel && run.controls.trim) {
    const PilotSample p = stick_positions(*run.controls.travel, *run.controls.trim, *controls);
    s.longitudinal = p.longitudinal;
    s.lateral = p.lateral;
    s.pedals = p.pedals;
  }
  return s;
}

int run_bridge(const CommonCli& cli, const BridgeOptions& options) {
  Bridge b(cli, options);
  return b.run();
}

}  // namespace heliflex::dds
