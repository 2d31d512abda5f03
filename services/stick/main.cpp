// heliflex-stick: a pilot on the DDS domain. Reads a joystick or game controller (SDL2) or plays
// a stick script, and publishes PilotInput at a set rate for a run whose controls are live
// (controls.source: live). It writes nothing else and needs no run to start.
#include <spdlog/spdlog.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include "heliflex/build_id.hpp"
#include "heliflex/config_cli.hpp"
#include "heliflex/control_travel.hpp"
#include "heliflex/data_dir.hpp"
#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/program.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/stick.hpp"
#include "heliflex/stick_device.hpp"

using namespace heliflex;
using namespace heliflex::dds;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  std::string script, device = "0", mapping, source;
  double rate_hz = 250, duration_s = 0, wait_reader_s = 60;
  bool list = false, calibrate = false;
};

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// PilotInput.source when --source is not given: script:<file name> or stick:<device>, in the
// characters --source allows, at most 64.
std::string default_source(const Options& o) {
  std::string s = o.script.empty()
                      ? "stick:" + o.device
                      : "script:" + std::filesystem::path(o.script).filename().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.' &&
        c != ':')
      c = '-';
  if (s.size() > 64) s.resize(64);
  return s;
}

int list_devices() {
  stick::Devices d;
  const auto all = d.list();
  if (all.empty()) std::printf("no joystick or game controller found\n");
  for (const auto& x : all)
    std::printf("%d: %s (%d axes, %d buttons)\n", x.index, x.name.c_str(), x.axes, x.buttons);
  return exit_code::kOk;
}

// Prints the device's raw axes and buttons and what the mapping makes of them, 10 times a
// second, for --duration-s (0: until Ctrl-C). Publishes nothing.
int calibrate(const Options& o, const stick::StickMapping& m) {
  stick::Devices d;
  d.want(o.device);
  stick::StickState st(m);
  std::vector<double> axes;
  std::vector<std::uint8_t> buttons;
  std::string changed;
  const auto t0 = Clock::now();
  while (!g_stop_requested && (o.duration_s <= 0 || since(t0) < o.duration_s)) {
    const bool open = d.poll(changed);
    if (!changed.empty()) spdlog::info("{} {}", open ? "opened" : "lost", changed);
    if (open) {
      d.read(axes, buttons);
      const PilotSample p = st.update(axes, buttons);
      std::string raw;
      for (std::size_t i = 0; i < axes.size(); ++i) raw += fmt::format(" a{}={:+.3f}", i, axes[i]);
      for (std::size_t i = 0; i < buttons.size(); ++i)
        raw += fmt::format(" b{}={}", i, buttons[i] ? 1 : 0);
      std::printf(
          "%s | collective %.3f longitudinal %+.3f lateral %+.3f pedals %+.3f trim %d "
          "scas %d\n",
          raw.c_str(), p.collective, p.longitudinal, p.lateral, p.pedals, p.trim_release ? 1 : 0,
          p.scas_on ? 1 : 0);
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return exit_code::kOk;
}

int publish(const CommonCli& cli, const Options& o) {
  std::optional<std::vector<stick::ScriptRow>> script;
  std::optional<stick::StickMapping> mapping;
  if (!o.script.empty())
    script = stick::load_script(o.script);
  else
    mapping = stick::load_mapping(o.mapping);
  Node node(cli.dds, "heliflex-stick");
  std::optional<Writer<heliflex::PilotInput, heliflex::PilotInputPubSubType>> pilot_w;
  try {
    pilot_w.emplace(node, topic::kPilotInput, QosClass::kPilot);
  } catch (const std::runtime_error& e) {
    if (cli.dds.security_dir.empty()) throw;
    // DDS Security's access control refuses the writer to an identity without the permission.
    throw ConfigError(cli.dds.security_dir, "--identity",
                      "identity '" + cli.dds.identity + "' may not write " + topic::kPilotInput +
                          " (" + e.what() +
                          "; deploy/security/make-certs.sh gives that "
                          "permission to the identity 'pilot')");
  }
  auto& w = *pilot_w;
  const std::string source = !o.source.empty() ? o.source : default_source(o);
  heliflex::PilotInput msg;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate_hz));
  if (script) {
    // A script plays from when a reader (the controls service of a live run) is there.
    const auto t0 = Clock::now();
    while (w.matched() == 0) {
      if (g_stop_requested) return exit_code::kSignal;
      if (since(t0) > o.wait_reader_s) {
        spdlog::error(
            "no PilotInput reader within {} s (is a run with controls.source: live "
            "on domain {}?)",
            o.wait_reader_s, cli.dds.domain_id);
        return exit_code::kPeerFault;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    spdlog::info("playing {} ({} rows, {} s) at {} Hz", o.script, script->size(),
                 script->back().t_s, o.rate_hz);
  }
  std::optional<stick::Devices> devices;
  std::optional<stick::StickState> state;
  if (mapping) {
    devices.emplace();
    devices->want(o.device);
    state.emplace(*mapping);
  }
  std::vector<double> axes;
  std::vector<std::uint8_t> buttons;
  std::string changed;
  std::uint64_t sequence = 0;
  const auto t0 = Clock::now();
  auto next = t0;
  bool waiting_logged = false;
  while (!g_stop_requested) {
    const double t = since(t0);
    if (o.duration_s > 0 && t >= o.duration_s) break;
    if (script && o.duration_s <= 0 && t > script->back().t_s) break;
    PilotSample p;
    bool have = true;
    if (script) {
      p = stick::script_at(*script, t);
      p.sequence = ++sequence;
    } else {
      have = devices->poll(changed);
      if (!changed.empty()) {
        if (have)
          spdlog::info("flying device '{}'", changed);
        else
          spdlog::warn("device '{}' gone: publishing nothing until it is back", changed);
      }
      if (!have && !waiting_logged) spdlog::info("waiting for device '{}'", o.device);
      waiting_logged = !have;
      if (have) {
        devices->read(axes, buttons);
        p = state->update(axes, buttons);
      }
    }
    if (have) {
      to_idl(p, source, msg);
      w.write(msg);
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  w.wait_acked(1.0);  // the last position reaches the controls service before we go
  spdlog::info("published {} samples", script ? sequence : 0);
  return g_stop_requested ? exit_code::kSignal : exit_code::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "heliflex stick: publishes a pilot's controls (PilotInput) from a joystick or "
      "a script"};
  app.set_version_flag("--version", version_line());
  heliflex::add_config_tools(app);
  CommonCli cli;
  cli.add(app);
  Options o;
  o.mapping = (heliflex::data_path("sticks") / "default.yaml").string();
  app.add_option("--script", o.script,
                 "play this stick time history (CSV: t_s,collective,longitudinal,lateral,pedals"
                 "[,trim_release,scas_on]) in wall-clock time instead of reading a device");
  app.add_option("--device", o.device, "the device to fly: its index or part of its name")
      ->capture_default_str();
  app.add_option("--mapping", o.mapping, "axis and button mapping (YAML)")->capture_default_str();
  app.add_option("--source", o.source,
                 "PilotInput.source (1 to 64 characters; default stick:DEVICE or script:FILE)");
  app.add_option("--rate", o.rate_hz, "samples per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--duration-s", o.duration_s,
                 "stop after this long (s; 0: a script stops at its end, a device runs until "
                 "Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--wait-reader-s", o.wait_reader_s,
                 "a script starts when a PilotInput reader is there; give up after this long")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 86400.0));
  app.add_flag("--list", o.list, "list the joysticks and game controllers and exit");
  app.add_flag("--calibrate", o.calibrate,
               "print the device's raw axes and buttons and the mapped controls (no DDS)");
  return program_main(
      app, argc, argv, "stick", cli.log_level,
      [&]() -> int {
        if (!o.source.empty()) require_run_name(o.source, "--source");
        if (!o.script.empty() && (o.list || o.calibrate))
          throw ConfigError("(command line)", "--script", "not with --list or --calibrate");
        if (o.list) return list_devices();
        if (o.calibrate) return calibrate(o, stick::load_mapping(o.mapping));
        if (cli.dds.identity.empty()) cli.dds.identity = "pilot";  // DDS Security: the pilot's
        validate(cli.dds);
        cli.place();
        const int rc = publish(cli, o);
        arm_exit_watchdog(rc);
        return rc;
      },
      "");
}
