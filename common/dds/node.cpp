#include "heliflex/dds/node.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fcntl.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

#include "heliflex/dds/min_separation_filter.hpp"
#include "heliflex/errors.hpp"

namespace heliflex::dds {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

DdsOptions options_from_env() {
  DdsOptions o;
  if (const char* d = std::getenv("HELIFLEX_DOMAIN_ID")) o.domain_id = std::atoi(d);
  if (const char* p = std::getenv("HELIFLEX_PROFILE")) o.profile_file = p;
  if (const char* t = std::getenv("HELIFLEX_TRANSPORT")) o.transport = t;
  if (const char* d = std::getenv("HELIFLEX_SECURITY")) o.security_dir = d;
  return o;
}

void validate(const DdsOptions& o) {
  // Fast DDS computes ports as 7400 + 250 * domain; above 232 they overflow.
  if (o.domain_id < 0 || o.domain_id > 232) {
    throw ConfigError(
        "(command line)", "--domain",
        "domain id " + std::to_string(o.domain_id) + " out of range; allowed [0, 232]");
  }
  if (!o.profile_file.empty() && !std::filesystem::exists(o.profile_file)) {
    throw ConfigError(o.profile_file, "--profile", "profile file does not exist");
  }
  if (o.dds_log != "error" && o.dds_log != "warning" && o.dds_log != "info") {
    throw ConfigError("(command line)", "--dds-log",
                      "'" + o.dds_log + "' is not allowed; one of: error, warning, info");
  }
  if (o.transport != "shm" && o.transport != "udp") {
    throw ConfigError("(command line)", "--transport",
                      "'" + o.transport + "' is not allowed; one of: shm, udp");
  }
}

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  // Absolute paths: Fast DDS takes them as file:// URIs.
  const std::filesystem::path d = std::filesystem::absolute(dir);
  return {(d / "ca" / "ca.pem").string(), (d / "governance.p7s").string(),
          (d / identity / "cert.pem").string(), (d / identity / "key.pem").string(),
          (d / identity / "permissions.p7s").string()};
}

namespace {

// Lease and its announcement period (a quarter of the lease, at most 1 s).
void set_lease(fdds::DomainParticipantQos& q, double lease_s) {
  const auto d = [](double s) {
    const auto sec = static_cast<std::int32_t>(s);
    return eprosima::fastrtps::Duration_t(sec, static_cast<std::uint32_t>((s - sec) * 1e9));
  };
  q.wire_protocol().builtin.discovery_config.leaseDuration = d(lease_s);
  q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      d(std::min(1.0, lease_s / 4));
}
template <class T, void (*Free)(T*)>
struct SslPtr {
  T* p = nullptr;
  ~SslPtr() {
    if (p) Free(p);
  }
};

X509* read_cert(const std::string& file) {
  FILE* f = std::fopen(file.c_str(), "r");
  if (!f) throw ConfigError(file, "certificate", "cannot be opened");
  X509* c = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  if (!c) throw ConfigError(file, "certificate", "is not a PEM X.509 certificate");
  return c;
}

void add_security_properties(const SecurityFiles& f, fdds::DomainParticipantQos& q) {
  auto& props = q.properties().properties();
  auto add = [&](const char* name, const std::string& value) { props.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.cert);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}
}  // namespace

void check_identity(const SecurityFiles& f) {
  for (const auto& [file, what] : {std::pair{f.ca, "CA certificate"},
                                   {f.governance, "signed governance"},
                                   {f.cert, "identity certificate"},
                                   {f.key, "private key"},
                                   {f.permissions, "signed permissions"}}) {
    if (!std::filesystem::exists(file))
      throw ConfigError(file, what, "does not exist (make it with deploy/security/make-certs.sh)");
  }
  SslPtr<X509, X509_free> ca{read_cert(f.ca)}, cert{read_cert(f.cert)};
  SslPtr<X509_STORE, X509_STORE_free> store{X509_STORE_new()};
  SslPtr<X509_STORE_CTX, X509_STORE_CTX_free> ctx{X509_STORE_CTX_new()};
  X509_STORE_add_cert(store.p, ca.p);
  X509_STORE_CTX_init(ctx.p, store.p, cert.p, nullptr);
  if (X509_verify_cert(ctx.p) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.p);
    throw ConfigError(f.cert, "identity certificate",
                      std::string("refused: ") + X509_verify_cert_error_string(err) +
                          " (checked against " + f.ca + ")");
  }
  FILE* kf = std::fopen(f.key.c_str(), "r");
  if (!kf) throw ConfigError(f.key, "private key", "cannot be opened");
  SslPtr<EVP_PKEY, EVP_PKEY_free> key{PEM_read_PrivateKey(kf, nullptr, nullptr, nullptr)};
  std::fclose(kf);
  if (!key.p) throw ConfigError(f.key, "private key", "is not a PEM private key");
  if (X509_check_private_key(cert.p, key.p) != 1)
    throw ConfigError(f.key, "private key", "does not belong to certificate " + f.cert);
  ERR_clear_error();
}

Node::Node(const DdsOptions& opt, const std::string& name) {
  validate(opt);
  using eprosima::fastdds::dds::Log;
  Log::SetVerbosity(opt.dds_log == "info"      ? Log::Kind::Info
                    : opt.dds_log == "warning" ? Log::Kind::Warning
                                               : Log::Kind::Error);
  if (const int n = remove_stale_shm_files(); n > 0)
    spdlog::info("removed {} shared-memory files in /dev/shm of processes that no longer run", n);
  std::optional<SecurityFiles> sec;
  if (!opt.security_dir.empty()) {
    std::string id = opt.identity;
    if (id.empty()) id = name.rfind("heliflex-", 0) == 0 ? name.substr(9) : name;
    sec = security_files(opt.security_dir, id);
    check_identity(*sec);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Never pick up a DEFAULT_FASTRTPS_PROFILES.xml from the working directory by accident: the
  // profile is always explicit (fastdds-notes.md, pitfall 5).
  fdds::DomainParticipantFactoryQos fq;
  factory->get_qos(fq);
  fq.entity_factory().autoenable_created_entities = true;
  factory->set_qos(fq);
  if (!opt.profile_file.empty()) {
    if (factory->load_XML_profiles_file(opt.profile_file) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError(opt.profile_file, "--profile", "Fast DDS could not load this XML profile");
    }
    fdds::DomainParticipantQos q;
    if (factory->get_participant_qos_from_profile("heliflex_participant", q) !=
        ReturnCode_t::RETCODE_OK) {
      throw ConfigError(opt.profile_file, "participant profile",
                        "no <participant profile_name=\"heliflex_participant\"> in the file");
    }
    q.name(name);
    set_lease(q, opt.lease_s);
    if (sec) add_security_properties(*sec, q);
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(opt.domain_id), q);
  } else {
    fdds::DomainParticipantQos q;
    q.name(name);
    q.transport().use_builtin_transports = false;
    if (opt.transport == "shm") {
      auto shm = std::make_shared<SharedMemTransportDescriptor>();
      // Secure discovery and handshake messages are large: with the default 512 kB segment,
      // Fast DDS 2.9.1 invalidated buffers and some endpoints never got their key material
      // (measured: airframe and monitor never matched). 4 MB cured it.
      if (sec) shm->segment_size(4 * 1024 * 1024);
      q.transport().user_transports.push_back(shm);
    }
    // Loopback UDP always, so that a foreign DDS implementation on this host can attach.
    auto udp = std::make_shared<UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    q.transport().user_transports.push_back(udp);
    set_lease(q, opt.lease_s);
    if (sec) add_security_properties(*sec, q);
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(opt.domain_id), q);
  }
  if (!participant_) {
    if (sec)
      throw std::runtime_error("Fast DDS security refused the participant (identity " + sec->cert +
                               ", permissions " + sec->permissions + ", governance " +
                               sec->governance + "; see the Fast DDS log lines above)");
    throw std::runtime_error("Fast DDS could not create the participant");
  }
  spdlog::info("DDS domain {}: {}{}", opt.domain_id,
               !opt.profile_file.empty() ? "profile " + opt.profile_file
               : opt.transport == "shm"  ? std::string("shared memory and loopback UDP")
                                         : std::string("loopback UDP"),
               sec ? ", DDS Security on" : "");
  // Writers filter for decimated readers (heliflex/dds/min_separation_filter.hpp).
  if (participant_->register_content_filter_factory(kMinSeparationFilter,
                                                    &MinSeparationFilterFactory::instance()) !=
      ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot register the content filter " +
                             std::string(kMinSeparationFilter));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create publisher/subscriber");
}

Node::~Node() {
  if (participant_) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

const MatchTracker* Node::track_matches(fdds::DataWriter* w) {
  trackers_.push_back(std::make_unique<MatchTracker>());
  w->set_listener(trackers_.back().get(), fdds::StatusMask::publication_matched());
  return trackers_.back().get();
}

fdds::Topic* Node::topic(const std::string& name, const fdds::TypeSupport& type) {
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  fdds::TypeSupport t = type;
  t.register_type(participant_);
  fdds::Topic* tp = participant_->create_topic(name, t.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!tp) throw std::runtime_error("cannot create topic " + name);
  topics_[name] = tp;
  return tp;
}

namespace {
int depth_of(QosClass q) {
  switch (q) {
    case QosClass::kState:
    case QosClass::kPilot:
      return 1;
    case QosClass::kGrant:
      return 4;
    case QosClass::kData:
      return 1024;
    case QosClass::kBatch:
      return 32;  // the same 1024 steps as kData, RECORD_BATCH_STEPS to a sample
    case QosClass::kTrim:
    case QosClass::kRepair:
      return 16;
  }
  return 1;
}
}  // namespace

fdds::DataWriterQos writer_qos(fdds::DataWriterQos q, QosClass qc, bool asynchronous) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind =
      qc == QosClass::kState ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth_of(qc);
  // Explicit limits (the defaults allow only 10 instances; fastdds-notes.md pitfall 1).
  q.resource_limits().max_instances = qc == QosClass::kState ? 64 : 1;
  q.resource_limits().max_samples_per_instance = depth_of(qc);
  q.resource_limits().max_samples = depth_of(qc) * (qc == QosClass::kState ? 64 : 1);
  // A batch's largest serialised size is 32 of its steps' (the blade loads': 138 KB), and the
  // history's payloads are allocated at that size: 4 at first, more only when readers lag.
  if (qc == QosClass::kBatch) q.resource_limits().allocated_samples = 4;
  // Fast heartbeats so a lost sample is repaired in milliseconds, not seconds (pitfall 2).
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 20'000'000);
  q.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  q.publish_mode().kind =
      asynchronous ? fdds::ASYNCHRONOUS_PUBLISH_MODE : fdds::SYNCHRONOUS_PUBLISH_MODE;
  q.data_sharing().off();
  if (qc == QosClass::kData || qc == QosClass::kBatch) {
    // Lockstep data and its recording batches. Positive acknowledgements stay on: with
    // disable_positive_acks, a matched best-effort reader (any outside subscriber may choose one)
    // aborts this process in Fast DDS 2.9.1 (StatefulWriter.cpp:446; fastdds-notes.md). KEEP_LAST
    // never blocks the writer: a stopped reliable reader only loses what falls out of the 1024
    // samples (256 were too few for a secure monitor on a loaded machine: it lost 71 AirframeState
    // samples of 10000 in a full ctest run, 2026-12-16). The depth is a trade-off in Fast
    // DDS 2.9.1: a matched reader that acknowledges nothing (stopped, killed, until its lease runs
    // out) costs every write in proportion to it (observer_bench.sh, 2026-12-16, 5 s runs, two
    // pairs: CTR with a stopped monitor 0.29-0.31 at 1024, 0.62-0.66 at 4096; none 0.17-0.27). Fast
    // DDS restarts a reliable reader's NACK-suppression timer on every sample sent to it; with the
    // default duration (0) the timer has always fired already, so every sample wakes the event
    // thread, which then contends for this writer's mutex (perf, 2026-12-16, two-mass with a
    // monitor attached: 5.7 voluntary context switches per step in the rotor; 0.7-1.0 with 10 ms).
    // A NACK for a sample sent in the last 10 ms is ignored: a monitor's repair comes one heartbeat
    // later.
    q.reliable_writer_qos().times.nackSupressionDuration =
        eprosima::fastrtps::Duration_t(0, 10'000'000);
    // No heartbeat piggybacked on each sample (KEEP_LAST keeps the history full, so Fast DDS
    // would add one to every sample, and every reliable reader would answer every sample):
    // monitors acknowledge on the 20 ms periodic heartbeat. With piggybacks a secure monitor,
    // acknowledging every sample of every topic, fell behind and lost RotorState samples (2 of
    // 3 runs of Secure.OutsidersCannotReadOrInject, 2026-12-16; 0 of 3 without, and the test
    // took 20-25 s instead of 30-50 s).
    q.reliable_writer_qos().disable_heartbeat_piggyback = true;
    // No data-sharing: measured 2026-12-16, a data-sharing writer of Fast DDS 2.9.1 ran out of
    // pool for good (every write RETCODE_OUT_OF_RESOURCES) when outside reliable readers joined
    // and left a run (3 of 7 runs of Rejection.ForeignBadStepAndNonFiniteSamplesAreCountedNotUsed,
    // 2 of 5 with extra_samples 256; 0 of 5 without data-sharing). An outside reader must not be
    // able to do that, so the step inputs take the shared-memory transport (the types are
    // bounded, so data-sharing can be switched on with a Fast DDS without the failure).
  }
  return q;
}

fdds::DataWriter* Node::writer(const std::string& topic_name, const fdds::TypeSupport& type,
                               QosClass qc, bool asynchronous) {
  const fdds::DataWriterQos q =
      writer_qos(publisher_->get_default_datawriter_qos(), qc, asynchronous);
  fdds::DataWriter* w = publisher_->create_datawriter(topic(topic_name, type), q);
  if (!w) throw std::runtime_error("cannot create writer for " + topic_name);
  return w;
}

fdds::DataReaderQos reader_qos(fdds::DataReaderQos q, QosClass qc, bool best_effort) {
  q.reliability().kind =
      best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind =
      qc == QosClass::kState ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth_of(qc);
  // State readers: ServiceStatus has one instance per process (service, instance), and every
  // observer that joins is one more; 256 leaves room for a run's services and any plausible
  // number of monitors (an instance whose writer is gone is dropped once taken).
  q.resource_limits().max_instances = qc == QosClass::kState ? 256 : 1;
  q.resource_limits().max_samples_per_instance = depth_of(qc);
  q.resource_limits().max_samples = depth_of(qc) * (qc == QosClass::kState ? 256 : 1);
  if (qc == QosClass::kBatch) q.resource_limits().allocated_samples = 4;  // as the writer's
  q.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
  q.data_sharing().off();
  return q;
}

fdds::DataReader* Node::reader(const std::string& topic_name, const fdds::TypeSupport& type,
                               QosClass qc, bool best_effort, double min_separation_s) {
  // Best effort for the step's own inputs: one wake-up per hop, no acknowledgements.
  const fdds::DataReaderQos q =
      reader_qos(subscriber_->get_default_datareader_qos(), qc, best_effort);
  fdds::TopicDescription* description = topic(topic_name, type);
  if (min_separation_s > 0) {
    // A decimated reader: the writers send it a sample at most every min_separation_s.
    fdds::ContentFilteredTopic* cft = participant_->create_contentfilteredtopic(
        topic_name + "/every-" + std::to_string(filtered_++), topic(topic_name, type),
        kMinSeparationExpression, {std::to_string(min_separation_s)}, kMinSeparationFilter);
    if (!cft) throw std::runtime_error("cannot create the decimated topic of " + topic_name);
    description = cft;
  }
  fdds::DataReader* r = subscriber_->create_datareader(description, q);
  if (!r) throw std::runtime_error("cannot create reader for " + topic_name);
  return r;
}

std::string make_instance_id() {
  char host[128] = {0};
  gethostname(host, sizeof(host) - 1);
  std::mt19937_64 rng(static_cast<std::uint64_t>(
                          std::chrono::high_resolution_clock::now().time_since_epoch().count()) ^
                      static_cast<std::uint64_t>(getpid()));
  char nonce[9];
  static const char* hex = "0123456789abcdef";
  for (int i = 0; i < 8; ++i) nonce[i] = hex[rng() % 16];
  nonce[8] = 0;
  return std::string(host) + ":" + std::to_string(getpid()) + ":" + nonce;
}

}  // namespace heliflex::dds
