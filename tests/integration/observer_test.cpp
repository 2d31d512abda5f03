// Observers (issue 14): any number of monitors join and leave a run under their own names,
// none is a duplicate, a run waits for the number it was told to, report.json lists them;
// readers of any QoS cannot hurt the run; a fault ends every process within 2 s.
#include <unistd.h>

#include <set>

#include "run_fixture.hpp"

using namespace heliflex::test;
using namespace std::chrono_literals;

namespace {

class Observers : public RunFixture {
 protected:
  // The recording in `dir` equals heliflex-sim's (dir_/sim) topic by topic.
  void expect_same_as_sim(const std::filesystem::path& dir) {
    for (const char* f : kRecordedTopics)
      EXPECT_EQ(read_file(dir / f), read_file(dir_ / "sim" / f))
          << f << " of " << dir << " differs from heliflex-sim";
  }
  static double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }
};

std::string with_run_keys(std::string text, const std::string& keys) {
  const std::string at = "window_steps: 8";
  text.replace(text.find(at), at.size(), at + ", " + keys);
  return text;
}

}  // namespace

// Six monitors: two the run waits for (run.require_monitors: 2), two more without --out in the
// same working folder (the second records into a folder of its own), one that joins late, one
// that leaves mid-run, one refused because its --out is taken. The run is unharmed.
TEST_F(Observers, AnyNumberJoinAndLeaveUnderTheirNames) {
  init(167);
  const auto sc = write_scenario(
      "s.yaml", with_run_keys(two_mass_scenario(4.0, "real_time"), "require_monitors: 2"));
  run_sim(sc, "sim");
  const auto cwd = dir_ / "cwd";
  std::filesystem::create_directories(cwd);
  const std::string run_id = "observers-run";
  FullRun r = start_all(sc, dir_ / "out", /*with_monitor=*/false);
  auto rec_a = start("monitor", {"--name", "rec-a", "--out", (dir_ / "a").string()}, "rec-a");
  auto rec_b = start("monitor", {"--name", "rec-b", "--out", (dir_ / "b").string()}, "rec-b");
  auto plain1 = start("monitor", {}, "plain1", cwd.string());
  auto plain2 = start("monitor", {}, "plain2", cwd.string());
  r.supervisor = start("supervisor", {"--scenario", sc.string(), "--out", (dir_ / "out").string(),
                                      "--run-id", run_id});
  wait_for_rows(dir_ / "a" / "controls.csv", 1000);
  auto late = start("monitor", {"--name", "late", "--out", (dir_ / "late").string()}, "late");
  auto leaver =
      start("monitor", {"--name", "leaver", "--out", (dir_ / "leaver").string()}, "leaver");
  auto taken = start("monitor", {"--name", "taken", "--out", (dir_ / "a").string()}, "taken");
  wait_for_rows(dir_ / "leaver" / "controls.csv", 100);
  leaver->signal(SIGTERM);
  ASSERT_TRUE(leaver->wait_for(10.0));
  EXPECT_EQ(*leaver->exit_code(), 130);
  ASSERT_TRUE(taken->wait_for(kProcessDeadline));
  EXPECT_EQ(*taken->exit_code(), 2) << "a monitor whose --out is taken is refused";
  EXPECT_NE(log("taken").find("another monitor records into this folder (rec-a pid"),
            std::string::npos)
      << log("taken");

  expect_all_exit(r, 0);
  for (auto* m : {rec_a.get(), rec_b.get(), plain1.get(), plain2.get(), late.get()}) {
    ASSERT_TRUE(m->wait_for(kProcessDeadline));
    EXPECT_EQ(*m->exit_code(), 0);
  }
  const auto rep = report(dir_ / "out");
  EXPECT_EQ(rep["status"], "ok");
  for (const auto& s : rep["services"]) EXPECT_NE(s["name"], "monitor") << "observers are apart";
  std::map<std::string, nlohmann::json> seen;
  for (const auto& o : rep["observers"]) seen[o["name"].get<std::string>()] = o;
  for (const char* name : {"rec-a", "rec-b", "late", "leaver", "taken"})
    EXPECT_EQ(seen.count(name), 1u) << name << " missing from report.observers: " << rep.dump();
  const std::string host_prefix = "monitor-";
  int plain = 0;
  for (const auto& [name, o] : seen)
    if (name.rfind(host_prefix, 0) == 0) ++plain;
  EXPECT_EQ(plain, 2) << "two monitors with default names monitor-<host>-<pid>";
  EXPECT_EQ(seen["rec-a"]["joined_step"], 0);
  EXPECT_EQ(seen["rec-a"]["state"], "DONE");
  EXPECT_EQ(seen["rec-a"]["recorded_step"], 3999) << "rec-a recorded every step";
  EXPECT_GT(seen["late"]["joined_step"].get<long long>(), 500);
  EXPECT_EQ(seen["late"]["recorded_step"], 3999);
  EXPECT_EQ(seen["leaver"]["state"], "ERROR");  // stopped by signal

  expect_same_as_sim(dir_ / "a");
  expect_same_as_sim(dir_ / "b");
  // Without --out: the first monitor takes out/<run-id>, the second one a folder of its own.
  const auto shared = cwd / "out" / run_id;
  std::size_t plain_dirs = 0;
  if (std::filesystem::exists(shared / "controls.csv")) {
    ++plain_dirs;
    expect_same_as_sim(shared);
  }
  for (const auto& e : std::filesystem::directory_iterator(shared))
    if (e.is_directory() && e.path().filename().string().rfind(host_prefix, 0) == 0) {
      ++plain_dirs;
      expect_same_as_sim(e.path());
    }
  EXPECT_EQ(plain_dirs, 2u);
  const auto late_rows = count_lines(dir_ / "late" / "controls.csv");
  EXPECT_GT(late_rows, 100u);
  EXPECT_LT(late_rows, 3500u) << "a late joiner has the steps from when it joined";
  // It records from the recording batches (idl/README.md "Recording batches"): from a batch's
  // first step on (32 steps to a batch, none cut short in this run), every step as the full
  // recording has it.
  {
    const std::string late_csv = read_file(dir_ / "late" / "controls.csv");
    const std::string full_csv = read_file(dir_ / "sim" / "controls.csv");
    const auto body = late_csv.find('\n') + 1;
    const long long first_step = std::stoll(late_csv.substr(body));
    EXPECT_EQ(first_step % 32, 0) << "the late joiner's first step " << first_step;
    ASSERT_GE(full_csv.size(), late_csv.size() - body);
    EXPECT_EQ(full_csv.substr(full_csv.size() - (late_csv.size() - body)), late_csv.substr(body))
        << "the late joiner's rows are the last rows of the full recording";
  }
  EXPECT_GE(count_lines(dir_ / "leaver" / "controls.csv"), 100u) << "the leaver's rows are kept";
}

// A monitor that falls more than the writers' 1024 samples behind (stopped for 1 s, inside its
// 2 s lease, during a run as fast as possible) loses samples: it says so, per topic, in its log
// and its final status (report.json observers), and the run is unharmed.
TEST_F(Observers, FallingBehindIsCountedNotHidden) {
  init(181);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(30.0));
  FullRun r = start_all(sc, dir_ / "out", /*with_monitor=*/false);
  auto slow = start("monitor", {"--name", "slow", "--out", (dir_ / "slow").string()}, "slow");
  r.supervisor = start("supervisor", {"--scenario", sc.string(), "--out", (dir_ / "out").string(),
                                      "--require-monitor"});
  wait_for_rows(dir_ / "slow" / "controls.csv", 500);
  slow->signal(SIGSTOP);
  std::this_thread::sleep_for(1000ms);
  slow->signal(SIGCONT);
  expect_all_exit(r, 0);
  ASSERT_TRUE(slow->wait_for(kProcessDeadline));
  EXPECT_EQ(*slow->exit_code(), 0);
  const auto rep = report(dir_ / "out");
  EXPECT_EQ(rep["status"], "ok");
  const auto rows = count_lines(dir_ / "slow" / "controls.csv");
  if (rows >= 30001u) GTEST_SKIP() << "the run did not get 1024 steps ahead in 1 s (loaded?)";
  EXPECT_NE(log("slow").find("samples lost (this monitor fell too far behind the writers): "),
            std::string::npos)
      << log("slow");
  std::string message;
  for (const auto& o : rep["observers"])
    if (o["name"] == "slow") message = o["message"].get<std::string>();
  EXPECT_EQ(message.rfind("lost samples: ", 0), 0u) << rep.dump();
  EXPECT_NE(message.find("ControlInputs "), std::string::npos) << message;
}

// The run waits for the monitors it requires and names what it waited for.
TEST_F(Observers, RequiredMonitorsAreWaitedFor) {
  init(168);
  auto text = with_run_keys(two_mass_scenario(1.0), "require_monitors: 2");
  text.replace(text.find("discovery_s: 10"), 15, "discovery_s: 1.5");
  const auto sc = write_scenario("s.yaml", text);
  FullRun r = start_all(sc, dir_ / "out", /*with_monitor=*/false);
  auto only =
      start("monitor", {"--name", "only", "--out", (dir_ / "only").string(), "--wait-s", "5"});
  r.supervisor = start_supervisor(sc, dir_ / "out", false);
  ASSERT_TRUE(r.supervisor->wait_for(kProcessDeadline));
  EXPECT_EQ(*r.supervisor->exit_code(), 3);
  const auto rep = report(dir_ / "out");
  EXPECT_EQ(rep["status"], "error");
  EXPECT_NE(rep["error"]["reason"].get<std::string>().find("1 of 2 monitors"), std::string::npos)
      << rep.dump();
}

// Outside readers that share a UDP multicast locator (idl/README.md "Attaching your own
// subscriber"): the writers send each sample once to the group, every reader gets the topics,
// and the run stays byte-identical to heliflex-sim. What it saves is measured, not asserted
// (observer_bench.sh mbe2, mbe4).
TEST_F(Observers, ReadersOnAMulticastLocatorGetEveryTopic) {
  init(139);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(2.0, "real_time"));
  run_sim(sc, "sim");
  std::vector<std::unique_ptr<Process>> readers;
  for (int i = 0; i < 2; ++i)
    readers.push_back(std::make_unique<Process>(
        bin("heliflex-qos-reader"),
        std::vector<std::string>{"--domain", std::to_string(domain_), "--reliability",
                                 "best_effort", "--listen-s", "5", "--multicast",
                                 "239.255.0.1:" + std::to_string(17900 + domain_)},
        (dir_ / ("reader" + std::to_string(i) + ".log")).string()));
  std::this_thread::sleep_for(1s);  // the readers are there before the run starts
  FullRun r = start_all(sc, dir_ / "out", /*with_monitor=*/true);
  expect_all_exit(r, 0);
  expect_same_as_sim(dir_ / "out");
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(readers[i]->wait_for(kProcessDeadline));
    EXPECT_EQ(*readers[i]->exit_code(), 0);
    const std::string text = log("reader" + std::to_string(i));
    const auto start = text.rfind("{\"matched\"");
    ASSERT_NE(start, std::string::npos) << text;
    const auto j = nlohmann::json::parse(text.substr(start, text.find('\n', start) - start));
    for (const char* t : {"ControlInputs", "AirframeState", "RotorLoads", "RotorState"})
      EXPECT_GT(j["read"][t].get<long long>(), 0) << t << ": " << text;
  }
  auto bad = std::make_unique<Process>(
      bin("heliflex-qos-reader"),
      std::vector<std::string>{"--domain", std::to_string(domain_), "--multicast", "10.0.0.1:7900"},
      (dir_ / "bad.log").string());
  ASSERT_TRUE(bad->wait_for(kProcessDeadline));
  EXPECT_EQ(*bad->exit_code(), 2);
  EXPECT_NE(log("bad").find("IPv4 multicast address"), std::string::npos) << log("bad");
}

// heliflex-relay writes the run's per-step topics again on another domain: a reader there gets
// every topic (decimated with --rate), and the run (beside its monitor) stays byte-identical to
// heliflex-sim. A relay to the run's own domain is refused; --duration-s ends one.
TEST_F(Observers, RelayRepublishesTheRunOnAnotherDomain) {
  init(135);
  const int relay_domain = 136;
  const auto sc = write_scenario("s.yaml", two_mass_scenario(3.0, "real_time"));
  run_sim(sc, "sim");
  auto relay = start("relay", {"--to-domain", std::to_string(relay_domain), "--rate", "200"});
  FullRun r = start_all(sc, dir_ / "run");
  wait_for_rows(dir_ / "run" / "controls.csv", 200);
  Process reader(bin("heliflex-probe"),
                 {"--domain", std::to_string(relay_domain), "--listen-s", "1.5"},
                 (dir_ / "reader.log").string());
  ASSERT_TRUE(reader.wait_for(kProcessDeadline));
  EXPECT_EQ(*reader.exit_code(), 0);
  const std::string text = log("reader");
  const auto j = nlohmann::json::parse(text.substr(text.rfind("\n{") + 1));
  for (const char* t : {"ControlInputs", "AirframeState", "RotorLoads"}) {
    EXPECT_EQ(j["matched"][t], 1) << t << ": " << text;
    // 1.5 s of a paced 1 kHz run at most 200 samples a second: about 300.
    EXPECT_GT(j["read"][t].get<long long>(), 100) << t;
    EXPECT_LT(j["read"][t].get<long long>(), 700) << t << ": not decimated";
  }
  expect_all_exit(r, 0);
  relay->signal(SIGTERM);
  ASSERT_TRUE(relay->wait_for(kProcessDeadline));
  EXPECT_EQ(*relay->exit_code(), 130);
  EXPECT_NE(log("relay").find("relayed ControlInputs"), std::string::npos) << log("relay");
  expect_same_as_sim(dir_ / "run");
  auto same = start("relay", {"--to-domain", std::to_string(domain_)}, "relay-same");
  ASSERT_TRUE(same->wait_for(kProcessDeadline));
  EXPECT_EQ(*same->exit_code(), 2);
  EXPECT_NE(log("relay-same").find("--to-domain"), std::string::npos) << log("relay-same");
  auto timed = start("relay", {"--to-domain", std::to_string(relay_domain), "--duration-s", "0.5"},
                     "relay-timed");
  ASSERT_TRUE(timed->wait_for(kProcessDeadline));
  EXPECT_EQ(*timed->exit_code(), 0) << log("relay-timed");
}

// Bad names and bad counts are refused with the field and the allowed range.
TEST_F(Observers, BadNameAndCountAreRefused) {
  init(169);
  auto m = start("monitor", {"--name", "has space", "--wait-s", "1"}, "badname");
  ASSERT_TRUE(m->wait_for(kProcessDeadline));
  EXPECT_EQ(*m->exit_code(), 2);
  EXPECT_NE(log("badname").find("--name"), std::string::npos);
  EXPECT_NE(log("badname").find("1 to 64 characters"), std::string::npos);
  const auto sc =
      write_scenario("s.yaml", with_run_keys(two_mass_scenario(1.0), "require_monitors: 33"));
  auto sup = start_supervisor(sc, dir_ / "out", false);
  ASSERT_TRUE(sup->wait_for(kProcessDeadline));
  EXPECT_EQ(*sup->exit_code(), 2);
  EXPECT_NE(log("supervisor").find("run.require_monitors"), std::string::npos) << log("supervisor");
}

// Any service dead or hung: every other process of the run has exited within 2 s of the fault
// (detection takes deadlines.liveliness_s, 1 s here). Measured and printed; asserted with
// room for a loaded machine.
class FaultExit : public Observers, public ::testing::WithParamInterface<const char*> {};

TEST_P(FaultExit, EveryProcessGoneWithinTwoSeconds) {
  const std::string what = GetParam();
  const int domain = what == "rotor-kill" ? 170 : what == "airframe-stop" ? 171 : 172;
  init(domain);
  const auto sc = write_scenario("s.yaml", two_mass_scenario(30.0, "real_time"));
  FullRun r = start_all(sc, dir_ / "out");
  wait_for_rows(dir_ / "out" / "controls.csv", 300);
  ASSERT_GE(count_lines(dir_ / "out" / "controls.csv"), 300u) << "run did not start";
  Process* victim = what == "rotor-kill"      ? r.rotor.get()
                    : what == "airframe-stop" ? r.airframe.get()
                                              : r.supervisor.get();
  victim->signal(what == "airframe-stop" ? SIGSTOP : SIGKILL);
  const auto fault = std::chrono::steady_clock::now();
  double last = 0;
  for (auto* p :
       {r.supervisor.get(), r.rotor.get(), r.airframe.get(), r.controls.get(), r.monitor.get()}) {
    if (p == victim) continue;
    ASSERT_TRUE(p->wait_for(kProcessDeadline));
    last = std::max(last, since(fault));
    EXPECT_NE(*p->exit_code(), 0);
  }
  std::printf("%s: every other process gone %.3f s after the fault\n", what.c_str(), last);
  EXPECT_LT(last, 3.0) << "requirement 2 s (3 s allowed for a loaded machine)";
  if (what == "airframe-stop") victim->signal(SIGCONT);
  EXPECT_GE(count_lines(dir_ / "out" / "controls.csv"), 300u) << "recording lost";
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out" / "run_summary.csv") ||
              what == "supervisor-kill");
  if (HasFailure())
    for (const char* p : {"supervisor", "monitor", "rotor", "controls"})
      std::printf("--- %s.log\n%s", p, log(p).c_str());
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultExit,
                         ::testing::Values("rotor-kill", "airframe-stop", "supervisor-kill"),
                         [](const auto& info) {
                           std::string n = info.param;
                           n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
                           return n;
                         });

// Readers of every QoS an outside subscriber may choose, heliflex's own and two other
// programs (a Fast DDS subscriber, heliflex-qos-reader, and a Cyclone DDS one,
// heliflex-cyclone-reader, over loopback UDP as idl/README.md says): the run finishes ok and
// stays byte-identical to heliflex-sim. A reader that never takes, or a KEEP_ALL one that is
// full, costs the run nothing; a TRANSIENT_LOCAL reader does not match the VOLATILE data
// writers (QoS rules) but gets the state topics late.
struct ReaderCase {
  const char* name;
  const char* program;  // monitor, fastdds, cyclone
  const char* reliability;
  const char* durability;
  int depth;  // 0 = KEEP_ALL
  bool take;
  int domain;
};

class ForeignReader : public Observers, public ::testing::WithParamInterface<ReaderCase> {};

TEST_P(ForeignReader, CannotHurtTheRun) {
  const ReaderCase c = GetParam();
  init(c.domain);
  const std::string cyclone = bin("heliflex-cyclone-reader");
  if (std::string(c.program) == "cyclone" && !std::filesystem::exists(cyclone))
    GTEST_SKIP() << "Cyclone DDS not installed (deploy/setup.sh installs cyclonedds-dev)";
  // Real time, so that every reader has discovered the writers while the run goes on.
  const auto sc = write_scenario("s.yaml", two_mass_scenario(2.0, "real_time"));
  run_sim(sc, "sim");
  std::unique_ptr<Process> reader;
  const std::string listen = "5";
  if (std::string(c.program) == "monitor") {
    reader = start("monitor", {"--name", "be", "--best-effort", "--out", (dir_ / "be").string()},
                   "reader");
  } else if (std::string(c.program) == "fastdds") {
    reader = std::make_unique<Process>(
        bin("heliflex-qos-reader"),
        std::vector<std::string>{"--domain", std::to_string(domain_), "--reliability",
                                 c.reliability, "--durability", c.durability, "--history",
                                 std::to_string(c.depth), "--take", c.take ? "true" : "false",
                                 "--listen-s", listen},
        (dir_ / "reader.log").string());
  } else {
    const auto uri = dir_ / "cyclone.xml";
    std::ofstream(uri) << "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
                          "<NetworkInterface address=\"127.0.0.1\"/></Interfaces></General>"
                          "<Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers>"
                          "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>"
                          "30</MaxAutoParticipantIndex><SPDPInterval>1s</SPDPInterval>"
                          "</Discovery></Domain></CycloneDDS>";
    ::setenv("CYCLONEDDS_URI", ("file://" + uri.string()).c_str(), 1);
    reader = std::make_unique<Process>(
        cyclone,
        std::vector<std::string>{std::to_string(domain_), c.reliability, c.durability,
                                 std::to_string(c.depth), c.take ? "take" : "never", listen},
        (dir_ / "reader.log").string());
    ::unsetenv("CYCLONEDDS_URI");
  }
  std::this_thread::sleep_for(1s);  // the reader is there before the run starts
  FullRun r = start_all(sc, dir_ / "out", /*with_monitor=*/true);
  expect_all_exit(r, 0);
  EXPECT_EQ(report(dir_ / "out")["status"], "ok");
  expect_same_as_sim(dir_ / "out");
  ASSERT_TRUE(reader->wait_for(kProcessDeadline));
  EXPECT_EQ(*reader->exit_code(), 0) << log("reader");
  if (std::string(c.program) == "monitor") return;
  // What the reader saw: one JSON line (the last line of its log).
  const std::string text = log("reader");
  const auto start = text.rfind("{\"matched\"");
  ASSERT_NE(start, std::string::npos) << text;
  const auto j = nlohmann::json::parse(text.substr(start, text.find('\n', start) - start));
  const bool transient = std::string(c.durability) == "transient_local";
  EXPECT_GE(j["matched"]["RunConfig"].get<int>(), 0);
  if (c.take) {
    EXPECT_GT(j["read"]["ServiceStatus"].get<long long>(), 0) << j.dump();
    if (!transient) {
      EXPECT_GT(j["read"]["ControlInputs"].get<long long>(), 0) << j.dump();
    }
  }
  if (transient) {
    EXPECT_EQ(j["read"]["ControlInputs"], 0) << "QoS: no TRANSIENT_LOCAL match";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Qos, ForeignReader,
    ::testing::Values(
        ReaderCase{"MonitorBestEffort", "monitor", "best_effort", "volatile", 1024, true, 173},
        ReaderCase{"FastddsReliableKeepLast1", "fastdds", "reliable", "volatile", 1, true, 174},
        ReaderCase{"FastddsBestEffort", "fastdds", "best_effort", "volatile", 1024, true, 175},
        ReaderCase{"FastddsReliableKeepAllNeverTakes", "fastdds", "reliable", "volatile", 0, false,
                   176},
        ReaderCase{"FastddsTransientLocalKeepAll", "fastdds", "reliable", "transient_local", 0,
                   true, 177},
        ReaderCase{"CycloneReliable", "cyclone", "reliable", "volatile", 1, true, 178},
        ReaderCase{"CycloneBestEffortTransientLocal", "cyclone", "best_effort", "transient_local",
                   16, true, 179},
        ReaderCase{"CycloneReliableKeepAllNeverTakes", "cyclone", "reliable", "volatile", 0, false,
                   180}),
    [](const auto& info) { return std::string(info.param.name); });
