// The floor under the lockstep: Fast DDS round trips between two processes with heliflex's own
// participant setup (built-in local profile, shared memory) and its lockstep-data QoS
// (QosClass::kData), one AirframeState-sized sample each way, no model and no supervisor.
// A lockstep step is two such hops (rotor loads to the airframe, airframe state back), so a
// round trip here is what a step cannot go below. Two ways of waking for the sample: a WaitSet
// on the reader's status condition in the main thread (as the services do), and answering from
// the reader's listener on Fast DDS's receiving thread (one thread wake-up less per hop).
//
//   dds_pingpong_bench [--round-trips N] [--domain D]     prints a table (domains D, D + 1)
//   dds_pingpong_bench --pong waitset|listener --domain D (the echo process, started by the bench)
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "heliflex/dds/node.hpp"
#include "process.hpp"

using namespace heliflex::dds;
using Clock = std::chrono::steady_clock;

namespace {

using StateWriter = Writer<heliflex::AirframeState, heliflex::AirframeStatePubSubType>;
using StateReader = Reader<heliflex::AirframeState, heliflex::AirframeStatePubSubType>;
constexpr const char* kPing = "bench/Ping";
constexpr const char* kPong = "bench/Pong";

DdsOptions options(int domain) {
  DdsOptions o;
  o.domain_id = domain;
  o.transport = "shm";
  return o;
}

// Waits (bounded) until the writer and the reader have matched their peer.
bool matched(StateWriter& w, StateReader& r, double timeout_s) {
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < until) {
    if (w.matched() > 0 && r.matched() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

struct Echo final : fdds::DataReaderListener {
  StateReader* in = nullptr;
  StateWriter* out = nullptr;
  heliflex::AirframeState s;
  std::atomic<bool> done{false};
  void on_data_available(fdds::DataReader*) override {
    while (in->take(s)) {
      out->write(s);
      if (s.step() == -1) done = true;
    }
  }
};

int pong(const std::string& mode, int domain) {
  Node node(options(domain), "bench-pong");
  StateReader in(node, kPing, QosClass::kData);
  StateWriter out(node, kPong, QosClass::kData);
  if (!matched(out, in, 20)) return 1;
  heliflex::AirframeState s;
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  if (mode == "listener") {
    Echo echo;
    echo.in = &in;
    echo.out = &out;
    in.set_listener(&echo);
    while (!echo.done && Clock::now() < deadline)  // step -1 ends the run
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    in.set_listener(nullptr);
    return 0;
  }
  fdds::WaitSet ws;
  ws.attach_condition(in.condition());
  while (Clock::now() < deadline) {
    fdds::ConditionSeq active;
    ws.wait(active, eprosima::fastrtps::Duration_t(0, 50'000'000));
    while (in.take(s)) {
      out.write(s);
      if (s.step() == -1) return 0;
    }
  }
  return 1;
}

struct Result {
  double median_us = 0, p99_us = 0;
};

Result ping(const std::string& mode, int domain, int n) {
  const std::string bin = HELIFLEX_BIN_DIR;
  heliflex::test::Process echo(bin + "/dds_pingpong_bench",
                               {"--pong", mode, "--domain", std::to_string(domain)},
                               "/tmp/heliflex-pingpong-" + mode + ".log");
  Node node(options(domain), "bench-ping");
  StateWriter out(node, kPing, QosClass::kData);
  StateReader in(node, kPong, QosClass::kData);
  Result r;
  if (!matched(out, in, 20)) {
    std::fprintf(stderr, "%s: not matched\n", mode.c_str());
    return r;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery settle
  fdds::WaitSet ws;
  ws.attach_condition(in.condition());
  heliflex::AirframeState s, back;
  s.run_id("bench");
  std::vector<double> rtt;
  rtt.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n + 200; ++k) {  // the first 200 warm up
    s.step(k);
    const auto t0 = Clock::now();
    out.write(s);
    bool got = false;
    const auto until = t0 + std::chrono::seconds(2);
    while (!got && Clock::now() < until) {
      fdds::ConditionSeq active;
      ws.wait(active, eprosima::fastrtps::Duration_t(0, 50'000'000));
      while (in.take(back))
        if (back.step() == k) got = true;
    }
    if (!got) {
      std::fprintf(stderr, "%s: round trip %d lost\n", mode.c_str(), k);
      break;
    }
    if (k >= 200)
      rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  s.step(-1);
  out.write(s);
  echo.wait_for(10);
  if (rtt.empty()) return r;
  std::sort(rtt.begin(), rtt.end());
  r.median_us = rtt[rtt.size() / 2];
  r.p99_us = rtt[rtt.size() * 99 / 100];
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);  // stdout is the table
  int n = 5000, domain = 152;
  std::string pong_mode;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--round-trips") n = std::atoi(argv[i + 1]);
    if (a == "--domain") domain = std::atoi(argv[i + 1]);
    if (a == "--pong") pong_mode = argv[i + 1];
  }
  if (!pong_mode.empty()) return pong(pong_mode, domain);
  std::printf("Fast DDS round trip, two processes, shared memory, lockstep-data QoS, %d trips\n",
              n);
  std::printf("| echo wakes by | round trip median (us) | p99 (us) |\n|---|---|---|\n");
  int d = domain;
  for (const char* mode : {"waitset", "listener"}) {
    const Result r = ping(mode, d++, n);  // a domain each: no leftovers of the last pair
    std::printf("| %s | %.1f | %.1f |\n", mode, r.median_us, r.p99_us);
  }
  for (int k = domain; k < d; ++k) heliflex::test::remove_stale_shm(k);
  return 0;
}
