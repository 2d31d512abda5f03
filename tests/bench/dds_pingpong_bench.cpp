// The floor under the lockstep: a two-process ping-pong with a pipe (the machine's floor) and
// with Fast DDS 2.9.1 in every configuration its documentation offers for this path, in the
// same run, interleaved: reliable or best-effort readers (the writer always RELIABLE, as
// heliflex keeps it), shared memory, loopback UDP or data-sharing, the echo answering from the
// reader's listener (on Fast DDS's receiving thread, as rotor and airframe compute their step)
// or from a user thread woken by a WaitSet, and a best-effort writer. One AirframeState sample
// (a bounded type: data-sharing can carry it) each way, no model and no supervisor.
//
// A lockstep step is one such round trip (the rotor's loads to the airframe, the airframe's
// state back), so the best row here is what a step cannot go below on this machine.
//
// Both sides answer in listeners: the pinging side writes ping k + 1 from its listener when
// pong k arrives, and a round trip is the time between two pongs (as the supervisor times a
// step, from one completion to the next). A best-effort sample that is lost stalls the chain;
// the main thread then writes the ping again after 100 ms, and the row counts it.
//
// Then the writer's cost per matched reader (an observer's cost, whatever the reader does):
// the writing process's CPU per write with none, one and two readers of each kind (kSinks).
//
//   dds_pingpong_bench [--round-trips N] [--repeats R] [--writes W] [--domain D]    prints the
//       tables (domains D to D + 7); exits 1 if a configuration failed
//   dds_pingpong_bench --pong CONFIG --domain D          the echo process (started by the bench)
//   dds_pingpong_bench --sink KIND --domain D            a reader of the writer-cost table (idem)
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "heliflex/dds/node.hpp"
#include "heliflex/report.hpp"
#include "pipe_floor.hpp"
#include "process.hpp"

using namespace heliflex::dds;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kPing = "bench/Ping";
constexpr const char* kPong = "bench/Pong";

struct Config {
  const char* name;
  const char* transport;  // Node's built-in profile: "shm" (shared memory + loopback UDP), "udp"
  bool reliable_reader;
  bool data_sharing;
  bool waitset_echo;  // the echo answers from a WaitSet thread instead of its listener
  bool best_effort_writer = false;
};

// What heliflex's lockstep uses is the second row (docs/DESIGN.md §3).
const Config kConfigs[] = {
    {"reliable reader, shm, listener", "shm", true, false, false},
    {"best-effort reader, shm, listener (heliflex --transport shm)", "shm", false, false, false},
    {"best-effort reader, shm, WaitSet echo", "shm", false, false, true},
    {"best-effort reader, udp, listener (heliflex default)", "udp", false, false, false},
    {"best-effort reader, data-sharing, listener", "shm", false, true, false},
    {"reliable reader, data-sharing, listener", "shm", true, true, false},
    {"best-effort writer and reader, shm, listener", "shm", false, false, false, true},
};

const Config& config_named(const std::string& n) {
  for (const Config& c : kConfigs)
    if (n == c.name) return c;
  throw std::invalid_argument("unknown configuration '" + n + "'");
}

// A writer and a reader with the configuration's QoS, on a participant of heliflex's built-in
// profile (Node).
class Endpoints {
 public:
  using Sample = heliflex::AirframeState;
  Endpoints(const Config& c, int domain, const char* out_topic, const char* in_topic,
            const char* name)
      : node_(options(c, domain), name), type_(new heliflex::AirframeStatePubSubType()) {
    fdds::DomainParticipant* p = node_.participant();
    type_.register_type(p);
    pub_ = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub_ = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::Topic* out = p->create_topic(out_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Topic* in = p->create_topic(in_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!pub_ || !sub_ || !out || !in) throw std::runtime_error("cannot create the topics");
    // heliflex's lockstep data QoS (QosClass::kData), with this configuration's reliability
    // and data-sharing (on(): no writer where data-sharing cannot be used).
    fdds::DataWriterQos wq = writer_qos(pub_->get_default_datawriter_qos(), QosClass::kData);
    if (c.best_effort_writer) wq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    if (c.data_sharing) wq.data_sharing().on("");
    writer_ = pub_->create_datawriter(out, wq);
    fdds::DataReaderQos rq =
        reader_qos(sub_->get_default_datareader_qos(), QosClass::kData, !c.reliable_reader);
    if (c.data_sharing) rq.data_sharing().on("");
    reader_ = sub_->create_datareader(in, rq);
    if (!writer_ || !reader_)
      throw std::runtime_error(std::string("Fast DDS refused the endpoints of '") + c.name + "'");
    reader_->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  }
  ~Endpoints() {
    reader_->set_listener(nullptr);
    // Node's destructor deletes every entity and the participant.
  }
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;

  bool matched(double timeout_s) const {
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < until) {
      fdds::PublicationMatchedStatus w;
      fdds::SubscriptionMatchedStatus r;
      writer_->get_publication_matched_status(w);
      reader_->get_subscription_matched_status(r);
      if (w.current_count > 0 && r.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  int writer_matches() const {
    fdds::PublicationMatchedStatus w;
    writer_->get_publication_matched_status(w);
    return w.current_count;
  }
  bool take(Sample& s) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) return true;
    return false;
  }
  void write(Sample& s) { writer_->write(&s); }
  void listen(fdds::DataReaderListener* l) {
    reader_->set_listener(l, l ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
  }
  fdds::Condition& condition() { return reader_->get_statuscondition(); }

 private:
  static DdsOptions options(const Config& c, int domain) {
    DdsOptions o;
    o.domain_id = domain;
    o.transport = c.transport;
    return o;
  }
  Node node_;
  fdds::TypeSupport type_;
  fdds::Publisher* pub_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

struct Echo final : fdds::DataReaderListener {
  Endpoints* e = nullptr;
  Endpoints::Sample s;
  std::atomic<bool> done{false};
  void on_data_available(fdds::DataReader*) override {
    while (e->take(s)) {
      e->write(s);
      if (s.step() == -1) done = true;
    }
  }
};

int pong(const Config& c, int domain) {
  Endpoints e(c, domain, kPong, kPing, "bench-pong");
  if (!e.matched(20)) return 1;
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  if (!c.waitset_echo) {
    Echo echo;
    echo.e = &e;
    e.listen(&echo);
    while (!echo.done && Clock::now() < deadline)  // step -1 ends the run
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    e.listen(nullptr);
    return echo.done ? 0 : 1;
  }
  fdds::WaitSet ws;
  ws.attach_condition(e.condition());
  Endpoints::Sample s;
  while (Clock::now() < deadline) {
    fdds::ConditionSeq active;
    ws.wait(active, eprosima::fastrtps::Duration_t(0, 50'000'000));
    while (e.take(s)) {
      e.write(s);
      if (s.step() == -1) return 0;
    }
  }
  return 1;
}

// The pinging side: its listener writes ping k + 1 when pong k comes back and times the gaps.
struct Chain final : fdds::DataReaderListener {
  Endpoints* e = nullptr;
  int n = 0;  // round trips to time, after kWarmUp
  static constexpr int kWarmUp = 500;
  Endpoints::Sample in, out;
  std::mutex mu;
  std::condition_variable cv;
  int next = 0;  // the ping awaited back
  Clock::time_point last;
  std::vector<double> rtt_us;
  void on_data_available(fdds::DataReader*) override {
    std::lock_guard<std::mutex> lk(mu);
    while (e->take(in)) {
      if (in.step() != next) continue;  // a duplicate after a re-send
      const auto now = Clock::now();
      if (next > kWarmUp)
        rtt_us.push_back(std::chrono::duration<double, std::micro>(now - last).count());
      last = now;
      ++next;
      if (next <= kWarmUp + n) {
        out.step(next);
        e->write(out);
      }
      cv.notify_one();
    }
  }
};

struct Result {
  double median_us = 0, p99_us = 0;
  int resent = 0;
  bool ok = false;
};

Result ping(const Config& c, int domain, int n) {
  const std::string bin = HELIFLEX_BIN_DIR;
  heliflex::test::Process echo(bin + "/dds_pingpong_bench",
                               {"--pong", c.name, "--domain", std::to_string(domain)},
                               "/tmp/heliflex-pingpong-" + std::to_string(domain) + ".log");
  Endpoints e(c, domain, kPing, kPong, "bench-ping");
  Result r;
  if (!e.matched(20)) {
    std::fprintf(stderr, "%s: not matched\n", c.name);
    return r;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery settle
  Chain chain;
  chain.e = &e;
  chain.n = n;
  chain.out.run_id("bench");
  chain.rtt_us.reserve(static_cast<std::size_t>(n));
  e.listen(&chain);
  {
    std::unique_lock<std::mutex> lk(chain.mu);
    chain.last = Clock::now();
    chain.out.step(0);
    e.write(chain.out);
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (chain.next <= Chain::kWarmUp + n && Clock::now() < deadline) {
      const int before = chain.next;
      if (!chain.cv.wait_for(lk, std::chrono::milliseconds(100),
                             [&] { return chain.next != before; })) {
        chain.out.step(chain.next);  // lost on the way: ask again
        e.write(chain.out);
        ++r.resent;
      }
    }
  }
  e.listen(nullptr);
  Endpoints::Sample end;
  end.run_id("bench");
  end.step(-1);
  e.write(end);
  echo.wait_for(10);
  if (chain.rtt_us.size() < static_cast<std::size_t>(n)) {
    std::fprintf(stderr, "%s: only %zu of %d round trips in 60 s\n", c.name, chain.rtt_us.size(),
                 n);
    return r;
  }
  const auto st = heliflex::latency_stats(chain.rtt_us);
  r.median_us = st.median_us;
  r.p99_us = st.p99_us;
  r.ok = true;
  return r;
}

// The machine's floor: a pipe ping-pong between two processes.
Result pipe_floor(int n) {
  const heliflex::test::PipeFloor f = heliflex::test::pipe_floor_round_trips(n);
  Result r;
  if (f.rtt_us.size() < static_cast<std::size_t>(n)) return r;
  const auto st = heliflex::latency_stats(f.rtt_us);
  r.median_us = st.median_us;
  r.p99_us = st.p99_us;
  r.ok = true;
  return r;
}

// This process's CPU time so far, all its threads (getrusage: user + system, µs).
double process_cpu_us() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  auto us = [](const timeval& t) {
    return 1e6 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec);
  };
  return us(r.ru_utime) + us(r.ru_stime);
}

// What a writer pays per sample for each reader it reaches over loopback UDP (a monitor, an
// outside subscriber): the sender's CPU time per sendto of a `bytes` datagram to another
// process that reads them, over `n` datagrams (getrusage: user + system, µs).
double udp_send_cpu_us(int n, int bytes) {
  const int rx = socket(AF_INET, SOCK_DGRAM, 0);
  const int tx = socket(AF_INET, SOCK_DGRAM, 0);
  if (rx < 0 || tx < 0) return 0;
  const int big = 4 << 20;
  setsockopt(rx, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (bind(rx, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(rx, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    return 0;
  const pid_t child = fork();
  if (child == 0) {
    std::vector<char> buf(65536);
    timeval tv{1, 0};  // ends a second after the last datagram
    setsockopt(rx, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    while (recv(rx, buf.data(), buf.size(), 0) > 0) {
    }
    _exit(0);
  }
  close(rx);
  std::vector<char> msg(static_cast<std::size_t>(bytes), 'x');
  const double c0 = process_cpu_us();
  for (int i = 0; i < n; ++i) {
    sendto(tx, msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    if (i % 64 == 63) std::this_thread::sleep_for(std::chrono::microseconds(200));  // let it read
  }
  const double c1 = process_cpu_us();
  close(tx);
  waitpid(child, nullptr, 0);
  return (c1 - c0) / n;
}

// What one more matched reader costs a heliflex writer per sample (an observer's cost, issue
// 14): the writing process's CPU time, all its threads (the write, and Fast DDS's own threads
// sending heartbeats and taking acknowledgements), per write of one AirframeState, one write
// every 100 us, over loopback UDP (heliflex's default), with K sink processes matched that
// read as the row says. The writer's QoS is the lockstep data QoS (RELIABLE, KEEP_LAST 1024).
struct Sink {
  const char* name;
  bool reliable;
  bool stopped;  // SIGSTOPped once matched: it neither takes nor acknowledges
};
const Sink kSinks[] = {
    {"best-effort reader, takes", false, false},
    {"reliable reader, takes", true, false},
    {"reliable reader, stopped", true, true},
};
constexpr const char* kSinkWriterConfig = "best-effort reader, udp, listener (heliflex default)";

Config sink_config(const Sink& k) {
  return {k.name, "udp", k.reliable, false, false};
}

struct Drain final : fdds::DataReaderListener {
  Endpoints* e = nullptr;
  Endpoints::Sample s;
  void on_data_available(fdds::DataReader*) override {
    while (e->take(s)) {
    }
  }
};

// A sink process: takes every sample in its listener until the bench ends it (at most 120 s).
int sink(const Sink& k, int domain) {
  Endpoints e(sink_config(k), domain, "bench/SinkUnused", kPing, "bench-sink");
  Drain d;
  d.e = &e;
  e.listen(&d);
  std::this_thread::sleep_for(std::chrono::seconds(120));
  e.listen(nullptr);
  return 0;
}

// The writing process's CPU per write with `readers` sinks of kind k (none: k unused);
// NaN if they did not match within 20 s.
double write_cpu_us(const Sink& k, int readers, int domain, int writes) {
  const std::string bin = HELIFLEX_BIN_DIR;
  std::vector<std::unique_ptr<heliflex::test::Process>> sinks;
  for (int i = 0; i < readers; ++i)
    sinks.push_back(std::make_unique<heliflex::test::Process>(
        bin + "/dds_pingpong_bench",
        std::vector<std::string>{"--sink", k.name, "--domain", std::to_string(domain)},
        "/tmp/heliflex-pingpong-sink-" + std::to_string(domain) + ".log"));
  Endpoints e(config_named(kSinkWriterConfig), domain, kPing, "bench/WriterUnused", "bench-writer");
  const auto until = Clock::now() + std::chrono::seconds(20);
  while (e.writer_matches() < readers && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (e.writer_matches() < readers) return std::nan("");
  if (k.stopped)
    for (auto& p : sinks) p->signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery settle
  Endpoints::Sample s;
  s.run_id("bench");
  for (int i = 0; i < 1000; ++i) {  // warm up: the writer's history full, as in a run
    s.step(i);
    e.write(s);
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  const double c0 = process_cpu_us();
  const auto t0 = Clock::now();
  for (int i = 0; i < writes; ++i) {
    s.step(1000 + i);
    e.write(s);
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(100) * (i + 1));
  }
  return (process_cpu_us() - c0) / writes;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);  // stdout is the table
  int n = 5000, repeats = 3, domain = 152;
  int writes = 5000;
  std::string pong_config, sink_kind;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--round-trips")
      n = std::atoi(argv[i + 1]);
    else if (a == "--repeats")
      repeats = std::atoi(argv[i + 1]);
    else if (a == "--domain")
      domain = std::atoi(argv[i + 1]);
    else if (a == "--pong")
      pong_config = argv[i + 1];
    else if (a == "--sink")
      sink_kind = argv[i + 1];
    else if (a == "--writes")
      writes = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "dds_pingpong_bench: unknown argument '%s' (see the file's header)\n",
                   a.c_str());
      return 2;
    }
  }
  if (!pong_config.empty()) {
    if (domain < 0 || domain > 232) return 2;
    return pong(config_named(pong_config), domain);
  }
  if (!sink_kind.empty()) {
    if (domain < 0 || domain > 232) return 2;
    for (const Sink& k : kSinks)
      if (sink_kind == k.name) return sink(k, domain);
    std::fprintf(stderr, "dds_pingpong_bench: unknown --sink '%s'\n", sink_kind.c_str());
    return 2;
  }
  if (n < 100 || n > 1'000'000 || repeats < 1 || repeats > 20 || domain < 0 || domain > 225 ||
      writes < 100 || writes > 1'000'000) {
    std::fprintf(stderr,
                 "dds_pingpong_bench: --round-trips in [100, 1000000], --repeats in [1, 20], "
                 "--writes in [100, 1000000], --domain in [0, 225] (it uses D to D + 7)\n");
    return 2;
  }

  // Interleaved: every repeat runs the pipe and each configuration once, on a domain of its own
  // (no leftovers of the last pair).
  std::map<std::string, std::vector<double>> med, p99;
  std::map<std::string, int> resent, failed;
  int d = domain;
  for (int rep = 0; rep < repeats; ++rep) {
    const Result p = pipe_floor(n);
    med["pipe"].push_back(p.median_us);
    p99["pipe"].push_back(p.p99_us);
    for (const Config& c : kConfigs) {
      Result r;
      try {
        r = ping(c, d, n);
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "%s: %s\n", c.name, ex.what());
      }
      heliflex::test::remove_stale_shm(d);
      d = domain + (d - domain + 1) % 8;  // domains D to D + 7
      if (!r.ok) {
        ++failed[c.name];
        continue;
      }
      med[c.name].push_back(r.median_us);
      p99[c.name].push_back(r.p99_us);
      resent[c.name] += r.resent;
    }
  }
  const double pipe = median(med["pipe"]);
  std::printf(
      "Round trip between two processes, %d trips each, %d interleaved repeats (median of the "
      "repeats' medians; range)\n",
      n, repeats);
  std::printf(
      "| configuration | median (us) | range (us) | p99 (us) | over the pipe | lost, re-sent |\n");
  std::printf("|---|---|---|---|---|---|\n");
  auto row = [&](const std::string& name) {
    const auto& m = med[name];
    if (m.empty()) {
      std::printf("| %s | failed in %d of %d repeats | | | | |\n", name.c_str(), failed[name],
                  repeats);
      return;
    }
    const auto [lo, hi] = std::minmax_element(m.begin(), m.end());
    std::printf("| %s | %.1f | %.1f-%.1f | %.1f | %.2f | %d |\n", name.c_str(), median(m), *lo, *hi,
                median(p99[name]), median(m) / pipe, resent[name]);
  };
  row("pipe");
  for (const Config& c : kConfigs) row(c.name);
  std::printf(
      "\nsender CPU per loopback UDP datagram to another process (per sample per UDP reader):");
  for (const int bytes : {200, 1000, 4000})
    std::printf(" %d B %.1f us;", bytes, udp_send_cpu_us(20000, bytes));
  std::printf("\n");

  // The writer's cost per matched reader, interleaved: every repeat measures no reader, then
  // one and two of each kind.
  std::map<std::string, std::vector<double>> cost;
  int wd = 0;  // domains D to D + 6, in turn
  bool cost_failed = false;
  for (int rep = 0; rep < repeats; ++rep) {
    cost["none"].push_back(write_cpu_us(kSinks[0], 0, domain + wd++ % 7, writes));
    for (const Sink& k : kSinks)
      for (const int readers : {1, 2}) {
        const double c = write_cpu_us(k, readers, domain + wd++ % 7, writes);
        if (std::isnan(c)) {
          std::fprintf(stderr, "%s x %d: the sinks did not match in 20 s\n", k.name, readers);
          cost_failed = true;
          continue;
        }
        cost[std::string(k.name) + " x " + std::to_string(readers)].push_back(c);
      }
  }
  const double none = median(cost["none"]);
  std::printf(
      "\nThe writing process's CPU per write (all its threads), one AirframeState every 100 us "
      "over loopback UDP, %d writes, %d interleaved repeats (median)\n",
      writes, repeats);
  std::printf("| matched readers | CPU per write (us) | more than none (us) |\n|---|---|---|\n");
  std::printf("| none | %.1f | 0 |\n", none);
  for (const Sink& k : kSinks)
    for (const int readers : {1, 2}) {
      const std::string name = std::string(k.name) + " x " + std::to_string(readers);
      if (cost[name].empty()) continue;
      std::printf("| %s | %.1f | %+.1f |\n", name.c_str(), median(cost[name]),
                  median(cost[name]) - none);
    }
  return failed.empty() && !cost_failed ? 0 : 1;
}
