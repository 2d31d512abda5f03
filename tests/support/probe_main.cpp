// heliflex-probe: a test participant that tries to read and to write a run's topics, for the
// security and input-rejection tests (and by hand, to check a deployment from outside). It
// joins the domain with the given DDS options (and identity, if any), counts what it can read,
// optionally writes ControlInputs samples, and prints one JSON line with what happened:
//   {"participant": "ok" | "refused", "reason": ..., "writer": "ok" | "refused" | "none",
//    "run_id": ..., "read": {"RunConfig": n, "ControlInputs": n, ...}, "written": n,
//    "matched": {"ControlInputs": writers matched at the end, ...}, "rejoined": n}
// Exit code: 0 it ran (refusals are results, not failures), 2 bad command line.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/node.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/errors.hpp"

using namespace heliflex::dds;

namespace {

// One participant with the probe's readers and (if asked for) its ControlInputs writer.
struct Session {
  Session(const DdsOptions& dds, bool with_writer)
      : node(dds, "heliflex-probe"),
        config_r(node, topic::kRunConfig, QosClass::kState),
        controls_r(node, topic::kControlInputs, QosClass::kData),
        airframe_r(node, topic::kAirframeState, QosClass::kData),
        loads_r(node, topic::kRotorLoads, QosClass::kData) {
    if (!with_writer) return;
    try {
      // Asynchronous: with synchronous publishing this writer, which starts writing as soon
      // as it matches, aborted Fast DDS 2.9.1 (assertion 'interval.count() >= 0' in
      // StatefulWriter with disable_positive_acks: a write blocked for > keep_duration).
      w.emplace(node, topic::kControlInputs, QosClass::kData, true);
      // The same samples as one-step recording batches: what a monitor records from.
      batch_w.emplace(node, "heliflex/batch/ControlInputs", QosClass::kBatch, true);
    } catch (const std::exception& e) {
      writer_refusal = e.what();
    }
  }
  // Writers matched per data topic: ControlInputs, AirframeState, RotorLoads.
  std::array<int, 3> matched() const {
    return {controls_r.matched(), airframe_r.matched(), loads_r.matched()};
  }
  // Some data topic has a writer matched and another has none.
  bool partly_matched() const {
    const auto m = matched();
    const auto none = std::count(m.begin(), m.end(), 0);
    return none > 0 && none < 3;
  }
  Node node;  // first: destroyed last
  Reader<heliflex::RunConfig, heliflex::RunConfigPubSubType> config_r;
  Reader<heliflex::ControlInputs, heliflex::ControlInputsPubSubType> controls_r;
  Reader<heliflex::AirframeState, heliflex::AirframeStatePubSubType> airframe_r;
  Reader<heliflex::RotorLoads, heliflex::RotorLoadsPubSubType> loads_r;
  std::optional<Writer<heliflex::ControlInputs, heliflex::ControlInputsPubSubType>> w;
  std::optional<Writer<heliflex::ControlInputsBatch, heliflex::ControlInputsBatchPubSubType>>
      batch_w;
  std::string writer_refusal;
  std::optional<Writer<heliflex::PilotInput, heliflex::PilotInputPubSubType>> pilot_w;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heliflex probe: tries to read and write a run's topics, prints what happened"};
  CommonCli cli;
  cli.add(app);
  double listen_s = 5.0;
  std::string inject = "none";
  long long until_each = 0;
  app.add_option("--listen-s", listen_s, "how long to listen (and inject), s")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--until-each", until_each,
                 "stop listening early once ControlInputs, AirframeState and RotorLoads have each "
                 "been read this many times (0: listen the whole --listen-s)")
      ->check(CLI::Range(0LL, 1000000LL));
  double rejoin_unmatched_s = 0.0;
  app.add_option(
         "--rejoin-unmatched-s", rejoin_unmatched_s,
         "leave the domain and join again (a new participant, at most 2 times) when a "
         "data topic (ControlInputs, AirframeState, RotorLoads) has had no writer matched "
         "this long while another has (0: never). Fast DDS 2.9.1 with security now and "
         "then never matches one remote participant's endpoints (deploy/README.md \"Security\")")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--inject", inject,
                 "write ControlInputs (and each as a one-step heliflex/batch/ControlInputs): "
                 "none, valid (this run, plausible values), foreign-run, bad-step (steps "
                 "outside the run), nan (this run, non-finite values)")
      ->check(CLI::IsMember({"none", "valid", "foreign-run", "bad-step", "nan"}));
  std::string inject_pilot = "none";
  app.add_option("--inject-pilot", inject_pilot,
                 "write PilotInput: none, or bad (alternately a non-finite collective and a "
                 "lateral stick of 1.5, outside its travel)")
      ->check(CLI::IsMember({"none", "bad"}));
  CLI11_PARSE(app, argc, argv);
  setup_logging("probe", cli.log_level);
  try {
    cli.place();
  } catch (const heliflex::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  install_signal_handlers();

  nlohmann::json out;
  out["writer"] = "none";
  out["written"] = 0;
  out["run_id"] = "";
  try {
    auto session = std::make_unique<Session>(cli.dds, inject != "none");
    out["participant"] = "ok";
    if (inject_pilot != "none")
      session->pilot_w.emplace(session->node, topic::kPilotInput, QosClass::kPilot);
    long long pilot_written = 0;
    heliflex::PilotInput pilot_msg;
    if (inject != "none") {
      out["writer"] = session->w ? "ok" : "refused";
      if (!session->w) out["writer_reason"] = session->writer_refusal;
    }
    int rejoined = 0;
    long long n_config = 0, n_controls = 0, n_airframe = 0, n_loads = 0, written = 0;
    std::string run_id;
    long long n_steps = 0;
    heliflex::RunConfig cfg;
    heliflex::ControlInputs ci;
    heliflex::ControlInputsBatch batch;
    heliflex::AirframeState as;
    heliflex::RotorLoads rl;
    const auto t0 = SteadyClock::now();
    // Since when some data topic has a writer matched and another none (unset: not so now).
    const SteadyClock::time_point unset{};
    SteadyClock::time_point partly_since = unset;
    long long i = 0;
    while (!g_stop_requested && seconds_since(t0) < listen_s) {
      auto& s = *session;
      while (s.config_r.take(cfg)) {
        ++n_config;
        run_id = cfg.run_id();
        n_steps = cfg.n_steps();
      }
      while (s.controls_r.take(ci)) ++n_controls;
      while (s.airframe_r.take(as)) ++n_airframe;
      while (s.loads_r.take(rl)) ++n_loads;
      if (until_each > 0 && n_controls >= until_each && n_airframe >= until_each &&
          n_loads >= until_each)
        break;
      if (rejoin_unmatched_s > 0.0 && rejoined < 2) {
        if (!s.partly_matched()) {
          partly_since = unset;
        } else if (partly_since == unset) {
          partly_since = SteadyClock::now();
        } else if (seconds_since(partly_since) >= rejoin_unmatched_s) {
          const auto m = s.matched();
          spdlog::warn(
              "writers matched for {:.1f} s: ControlInputs {}, AirframeState {}, RotorLoads {}; "
              "leaving the domain and joining again",
              seconds_since(partly_since), m[0], m[1], m[2]);
          session.reset();  // the old participant leaves before the new one joins
          session = std::make_unique<Session>(cli.dds, inject != "none");
          ++rejoined;
          partly_since = unset;
          continue;
        }
      }
      // Writes start once a reader matched (Fast DDS 2.9.1 asserted in the writer with
      // disable_positive_acks when samples were written while readers were being matched).
      if (s.w && s.w->matched() > 0 &&
          (!run_id.empty() || inject == "foreign-run" || inject == "bad-step")) {
        heliflex::ControlSample c;
        c.step = n_steps > 0 ? i % n_steps : i;
        c.t = 0.001 * static_cast<double>(c.step);
        std::string id = run_id;
        if (inject == "foreign-run") id = "not-this-run";
        if (inject == "bad-step") c.step = (i % 2 == 0) ? -1 - i : n_steps + 1000 + i;
        if (inject == "nan") {
          c.theta0 = std::numeric_limits<double>::quiet_NaN();
          c.aux[0] = std::numeric_limits<double>::infinity();
        }
        if (inject == "valid") c.aux[0] = 1.0e3;  // a different force than the scenario's
        to_idl(c, id, ci);
        if (s.w->write(ci)) ++written;
        if (s.batch_w && s.batch_w->matched() > 0) {
          batch.steps().assign(1, ci);
          s.batch_w->write(batch);
        }
        ++i;
      }
      if (s.pilot_w && s.pilot_w->matched() > 0) {
        heliflex::PilotSample p;
        p.sequence = static_cast<std::uint64_t>(pilot_written + 1);
        p.collective = 0.5;
        if (pilot_written % 2 == 0)
          p.collective = std::numeric_limits<double>::quiet_NaN();
        else
          p.lateral = 1.5;
        to_idl(p, "probe", pilot_msg);
        if (s.pilot_w->write(pilot_msg)) ++pilot_written;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    out["pilot_written"] = pilot_written;
    out["run_id"] = run_id;
    out["read"] = {{"RunConfig", n_config},
                   {"ControlInputs", n_controls},
                   {"AirframeState", n_airframe},
                   {"RotorLoads", n_loads}};
    out["written"] = written;
    const auto m = session->matched();
    out["matched"] = {{"ControlInputs", m[0]}, {"AirframeState", m[1]}, {"RotorLoads", m[2]}};
    out["rejoined"] = rejoined;
  } catch (const heliflex::ConfigError& e) {
    out["participant"] = "refused";
    out["reason"] = e.what();
  } catch (const std::exception& e) {
    out["participant"] = "refused";
    out["reason"] = e.what();
  }
  std::cout << out.dump() << std::endl;
  return 0;
}
