// heliflex-relay: outside readers at the cost of one (issue "observers at constant cost"). It
// reads a run's per-step recorded topics (the topic list: ControlInputs, AirframeState,
// RotorLoads, RotorState, BladeLoads) on the run's domain as one best-effort reader each, and
// writes every sample again, unchanged, on the same topics of another domain (--to-domain),
// where any number of outside readers take them. The run's writers send each sample to the relay
// once, whatever the number of readers behind it; the relay's sends to them are on the relay's
// CPU, off the step's path (it is placed with the other non-critical processes). Optionally
// decimated (--rate: the run's writers send at most that many samples a second per topic).
// Readers on the relay's domain get the samples as the relay got them: a best-effort sample the
// relay missed is missed there too. It is an observer of nothing else: no status, no run config.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <tuple>

#include "heliflex/build_id.hpp"
#include "heliflex/dds/node.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/dds/topics.hpp"
#include "heliflex/errors.hpp"

using namespace heliflex;
using namespace heliflex::dds;

namespace {

// One recorded topic's way through the relay: its reader on the run's domain, its writer on the
// relay's, the sample in between and how many went through.
template <class Topic>
struct Leg {
  Reader<typename Topic::idl_type, typename Topic::pubsub_type> reader;
  Writer<typename Topic::idl_type, typename Topic::pubsub_type> writer;
  typename Topic::idl_type msg;
  unsigned long long relayed = 0;
};
using Legs = PerDataTopic<Leg>;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "heliflex relay: re-publishes a run's per-step topics on another domain, so that any "
      "number of outside readers there cost the run one reader"};
  app.set_version_flag("--version", version_line());
  CommonCli cli;
  cli.dds.transport = "udp";  // as the monitor: a stopped relay must not hold shared memory
  cli.add(app);
  int to_domain = -1;
  app.add_option("--to-domain", to_domain,
                 "the domain the samples are written again on (0..232, not the run's)")
      ->required();
  double rate_hz = 0;
  app.add_option("--rate", rate_hz,
                 "at most this many samples a second per topic, decimated by the run's writers "
                 "(0: every sample)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  double duration_s = 0;
  app.add_option("--duration-s", duration_s, "stop after this long (0: until a signal)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  return program_main(app, argc, argv, "relay", cli.log_level, [&]() -> int {
    validate(cli.dds);
    DdsOptions out_dds = cli.dds;
    out_dds.domain_id = to_domain;
    validate(out_dds);
    if (to_domain == cli.dds.domain_id)
      throw ConfigError("(command line)", "--to-domain",
                        std::to_string(to_domain) +
                            " is the run's domain: give another (0..232), or the relay's "
                            "writers would be the run's second writers of its topics");
    cli.place();
    int rc = exit_code::kOk;
    {
      Node in(cli.dds, "heliflex-relay");
      Node out(out_dds, "heliflex-relay");
      Legs legs;
      fdds::WaitSet ws;
      for_each_per_topic(legs, [&](auto& leg, const auto& t) {
        leg.reader = {in, t.topic, QosClass::kData, /*best_effort=*/true,
                      rate_hz > 0 ? 1.0 / rate_hz : 0.0};
        leg.writer = {out, t.topic, QosClass::kData};
        ws.attach_condition(leg.reader.condition());
      });
      spdlog::info("relaying domain {} to domain {}{}", cli.dds.domain_id, to_domain,
                   rate_hz > 0 ? fmt::format(" at most {} samples/s per topic", rate_hz) : "");
      // "ControlInputs 1200 (readers 2), ...": each topic's samples relayed so far.
      const auto counts = [&](bool with_readers) {
        std::string out;
        for_each_per_topic(legs, [&](auto& leg, const auto& t) {
          out += fmt::format("{}{} {}", out.empty() ? "" : ", ", t.recorded.idl, leg.relayed);
          if (with_readers) out += fmt::format(" (readers {})", leg.writer.matched());
        });
        return out;
      };
      const auto start = SteadyClock::now();
      auto last_line = start;
      while (!g_stop_requested && (duration_s <= 0 || seconds_since(start) < duration_s)) {
        fdds::ConditionSeq active;
        ws.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000));
        for_each_per_topic(legs, [](auto& leg, const auto&) {
          while (leg.reader.take(leg.msg)) {
            leg.writer.write(leg.msg);
            ++leg.relayed;
          }
        });
        if (SteadyClock::now() - last_line >= std::chrono::seconds(5)) {
          last_line = SteadyClock::now();
          spdlog::info("relayed {}", counts(true));
        }
      }
      spdlog::info("relayed {}", counts(false));
      rc = g_stop_requested ? exit_code::kSignal : exit_code::kOk;
      arm_exit_watchdog(rc);
    }
    return rc;
  });
}
