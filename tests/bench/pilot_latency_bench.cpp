// Pilot input latency of a live run: from a PilotInput write to (a) the first ControlInputs
// sample that flies it and (b) the first AirframeState computed with those controls (step k+1
// for the controls of step k), as Fast DDS's reception timestamps on this host say. It is the
// run's pilot: it moves the collective by 2 % of its travel every --period-s (a stick at 250 Hz
// in between) and reads both topics best effort (it costs the run nothing but its CPU).
//   pilot_latency_bench --domain D [--changes N] [--period-s P] [--wait-s W]
// Start it beside a live run on domain D (tests/bench/pilot_latency.sh does both).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/node.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/report.hpp"

using namespace heliflex;
using namespace heliflex::dds;

namespace {

double now_s() {  // the clock Fast DDS stamps samples with
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double seconds(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<double>(t.seconds()) + 1e-9 * static_cast<double>(t.nanosec());
}

struct Change {
  double written = 0;   // s, first write of the new position
  double theta0 = NAN;  // rad flown before
  long long step = -1;  // first ControlInputs step with the new collective
  double controls = 0;  // s, its reception
  double airframe = 0;  // s, reception of AirframeState step + 1
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pilot input latency of a live run (PilotInput -> ControlInputs -> AirframeState)"};
  CommonCli cli;
  cli.add(app);
  int changes = 40;
  double period_s = 0.25, wait_s = 120;
  app.add_option("--changes", changes, "collective changes to time")->check(CLI::Range(1, 100000));
  app.add_option("--period-s", period_s, "time between changes (s)")->check(CLI::Range(0.02, 60.0));
  app.add_option("--wait-s", wait_s, "how long to wait for the live run's controls (s)");
  CLI11_PARSE(app, argc, argv);
  setup_logging("latency", cli.log_level);
  install_signal_handlers();
  Node node(cli.dds, "heliflex-latency");
  Writer<heliflex::PilotInput, heliflex::PilotInputPubSubType> w(node, topic::kPilotInput,
                                                                 QosClass::kPilot);
  fdds::TypeSupport ct(new KeySafe<heliflex::ControlInputsPubSubType>());
  fdds::TypeSupport at(new KeySafe<heliflex::AirframeStatePubSubType>());
  fdds::DataReader* cr = node.reader(topic::kControlInputs, ct, QosClass::kData, true);
  fdds::DataReader* ar = node.reader(topic::kAirframeState, at, QosClass::kData, true);
  const double t_wait = now_s();
  while (w.matched() == 0) {
    if (g_stop_requested || now_s() - t_wait > wait_s) {
      std::fprintf(stderr, "no live run's controls on domain %d within %.0f s\n", cli.dds.domain_id,
                   wait_s);
      return exit_code::kPeerFault;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::vector<Change> done;
  Change cur;
  bool high = false;
  // Changes start 1 s after the run's first ControlInputs (after its trim, if any).
  double last_theta0 = NAN, next_change = INFINITY;
  heliflex::PilotInput msg;
  PilotSample p;
  p.collective = 0.5;
  heliflex::ControlInputs cm;
  heliflex::AirframeState am;
  fdds::SampleInfo info;
  std::vector<std::pair<long long, double>> airframe_seen;  // step, reception (recent)
  while (!g_stop_requested && static_cast<int>(done.size()) < changes) {
    const double t = now_s();
    if (t >= next_change && cur.written == 0) {
      high = !high;
      p.collective = high ? 0.52 : 0.5;
      cur = Change{};
      cur.written = t;
      cur.theta0 = last_theta0;
      next_change = t + period_s;
    }
    ++p.sequence;
    to_idl(p, "latency-bench", msg);
    w.write(msg);
    while (cr->take_next_sample(&cm, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const double r = seconds(info.reception_timestamp);
      if (cur.written > 0 && cur.step < 0 && !std::isnan(cur.theta0) &&
          std::abs(cm.theta0() - cur.theta0) > 1e-9 && r >= cur.written)
        cur.step = cm.step(), cur.controls = r;
      if (std::isnan(last_theta0)) next_change = r + 1.0;
      last_theta0 = cm.theta0();
    }
    while (ar->take_next_sample(&am, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      airframe_seen.emplace_back(am.step(), seconds(info.reception_timestamp));
      if (airframe_seen.size() > 4096)
        airframe_seen.erase(airframe_seen.begin(), airframe_seen.begin() + 2048);
    }
    if (cur.step >= 0) {
      for (const auto& [k, r] : airframe_seen)
        if (k == cur.step + 1) cur.airframe = r;
      if (cur.airframe > 0) {
        done.push_back(cur);
        cur = Change{};
      } else if (t - cur.written > 5.0) {
        cur = Change{};  // lost on the best-effort path: not timed
      }
    } else if (cur.written > 0 && t - cur.written > 5.0) {
      std::fprintf(stderr, "a change was not flown within 5 s (is controls.source live?)\n");
      return exit_code::kPeerFault;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(4));  // a 250 Hz stick
  }
  // latency_stats (report.hpp) takes microseconds: the ms values below are its output / 1e3.
  std::vector<double> lc, la;
  for (const auto& c : done) {
    lc.push_back(1e6 * (c.controls - c.written));
    la.push_back(1e6 * (c.airframe - c.written));
  }
  const LatencyStats sc = latency_stats(lc), sa = latency_stats(la);
  std::printf("pilot input latency over %zu changes (ms)\n", done.size());
  std::printf("| from the PilotInput write to | p50 | p99 | max |\n|---|---|---|---|\n");
  std::printf("| the ControlInputs that fly it | %.2f | %.2f | %.2f |\n", sc.median_us / 1e3,
              sc.p99_us / 1e3, sc.max_us / 1e3);
  std::printf("| the AirframeState computed with them | %.2f | %.2f | %.2f |\n", sa.median_us / 1e3,
              sa.p99_us / 1e3, sa.max_us / 1e3);
  return exit_code::kOk;
}
