// DDS plumbing shared by every heliflex process: participant creation from a deployment
// profile, the topic names and QoS of the public contract (idl/README.md "Topics and QoS"), typed
// readers/writers, and conversion between the plain model structs and the IDL types.
#pragma once

#include <algorithm>
#include <cstring>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "heliflex.h"
#include "heliflex/dds/topology.hpp"
#include "heliflex/shm_files.hpp"
#include "heliflexPubSubTypes.h"

namespace heliflex::dds {

namespace fdds = eprosima::fastdds::dds;

struct DdsOptions {
  int domain_id = 0;         // 0..232
  std::string profile_file;  // Fast DDS XML profile; "" = built-in local profile
  // Built-in profile only: udp (loopback) or shm (shared memory + loopback UDP). UDP is the
  // default: with Fast DDS 2.9.1's shared memory, a process frozen while it held a port's lock
  // stalls every process that sends to it for 1 s per message (docs/DESIGN.md §3).
  std::string transport = "udp";
  // DDS Security (deploy/README.md "Security"): folder made by deploy/security/make-certs.sh; "" =
  // off.
  std::string security_dir;
  // Identity in security_dir (sub-folder with cert.pem, key.pem, permissions.p7s); "" = the
  // participant's role (participant name without "heliflex-").
  std::string identity;
  std::string dds_log = "error";  // Fast DDS's own log verbosity: error, warning, info
  // Participant lease: the others drop this participant (and stop sending to it) when they
  // have heard nothing from it for this long; announced every lease_s / 4 (at most 1 s).
  double lease_s = 5.0;
};

// Files of one identity in a security folder.
struct SecurityFiles {
  std::string ca, governance, cert, key, permissions;
};
SecurityFiles security_files(const std::string& dir, const std::string& identity);
// Checks an identity before Fast DDS sees it, so that a refusal has a clear reason: every file
// exists, the certificate is signed by the CA and is within its validity period, the key
// matches it. Throws ConfigError naming the file and the reason.
void check_identity(const SecurityFiles& f);

// Reads HELIFLEX_DOMAIN_ID / HELIFLEX_PROFILE / HELIFLEX_TRANSPORT as defaults for the CLI.
DdsOptions options_from_env();
// Throws ConfigError if the domain id is out of range or the profile cannot be loaded.
void validate(const DdsOptions& o);

// The participants whose readers a writer has matched (Fast DDS 2.9.1 has no
// DataWriter::get_matched_subscriptions: it returns RETCODE_UNSUPPORTED, measured).
class MatchTracker final : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& st) override {
    eprosima::fastrtps::rtps::GUID_t g;
    eprosima::fastrtps::rtps::iHandle2GUID(g, st.last_subscription_handle);
    std::lock_guard<std::mutex> lk(mu_);
    if (st.current_count_change > 0) readers_.insert(g);
    if (st.current_count_change < 0) readers_.erase(g);
  }
  bool has_participant(const eprosima::fastrtps::rtps::GuidPrefix_t& p) const {
    std::lock_guard<std::mutex> lk(mu_);
    for (const auto& g : readers_)
      if (g.guidPrefix == p) return true;
    return false;
  }

 private:
  mutable std::mutex mu_;
  std::set<eprosima::fastrtps::rtps::GUID_t> readers_;
};

// heliflex's QoS of a class set on `q` (the publisher's or subscriber's default): what every
// Node writer and reader of that class has (node.cpp tells why each value is what it is).
fdds::DataWriterQos writer_qos(fdds::DataWriterQos q, QosClass qos, bool asynchronous = false);
fdds::DataReaderQos reader_qos(fdds::DataReaderQos q, QosClass qos, bool best_effort = false);

class Node {
 public:
  Node(const DdsOptions& opt, const std::string& participant_name);
  ~Node();  // deletes all entities and the participant (clean exit leaves no shm files)
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // asynchronous: samples are sent by Fast DDS's own thread (test tools only; the services
  // publish synchronously, which is the low-latency path).
  fdds::DataWriter* writer(const std::string& topic_name, const fdds::TypeSupport& type,
                           QosClass qos, bool asynchronous = false);
  // min_separation_s > 0: a decimated reader (a sample at most every min_separation_s, filtered
  // by the writers: heliflex/dds/min_separation_filter.hpp), for observers only.
  fdds::DataReader* reader(const std::string& topic_name, const fdds::TypeSupport& type,
                           QosClass qos, bool best_effort = false, double min_separation_s = 0);
  fdds::DomainParticipant* participant() { return participant_; }
  // A MatchTracker listening to `w`, owned here so that it outlives the writer (deleted with
  // the participant's entities before the trackers go).
  const MatchTracker* track_matches(fdds::DataWriter* w);

 private:
  fdds::Topic* topic(const std::string& name, const fdds::TypeSupport& type);
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  int filtered_ = 0;  // decimated topics made (their names are unique in the participant)
  std::vector<std::unique_ptr<MatchTracker>> trackers_;
};

// A generated PubSubType whose getKey gives one instance per key, from any thread. fastddsgen's
// getKey (Fast DDS 2.9.1) serialises the key into a buffer of the type object (m_keyBuffer) and
// hashes it (MD5) with its alignment padding, which fast-cdr skips without writing: the padding
// keeps the bytes of the key serialised before. A participant registers one type object per type
// name, which its writers and readers share, and a reader computes the key of every sample it
// receives (a writer sends the key hash only to readers that expect inline QoS). So after a
// sample of another key the same key hashed differently: a ServiceStatus writer's own samples
// went under a new instance now and then, its KEEP_LAST history kept one sample per instance,
// and every heartbeat carried a GAP over the holes between them (sequence numbers 2 to N, N
// growing with the run), which Fast DDS's readers walk number by number: a paced run fell
// further behind every minute (docs/DESIGN.md §3). Readers filed samples of one service under
// several instances. Here the buffer is zeroed before each key (so the padding is always 0, the
// hash fastddsgen's own with a fresh type object), and getKey is serialised.
template <class PST>
class KeySafe : public PST {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override {
    std::lock_guard<std::mutex> lk(mu_);
    using Data = typename PST::type;
    std::memset(this->m_keyBuffer, 0,
                std::max<std::size_t>(Data::getKeyMaxCdrSerializedSize(), 16));
    return PST::getKey(data, handle, force_md5);
  }

 private:
  std::mutex mu_;
};

// Typed access. T is the IDL type, PST its generated PubSubType.
template <class T, class PST>
class Writer {
 public:
  Writer() = default;
  Writer(Node& n, const char* topic_name, QosClass q, bool asynchronous = false)
      : type_(new KeySafe<PST>()), w_(n.writer(topic_name, type_, q, asynchronous)), node_(&n) {}
  // Remembers which participants' readers match from now on (matched_participant).
  void track_matches() { tracker_ = node_->track_matches(w_); }
  bool matched_participant(const eprosima::fastrtps::rtps::GuidPrefix_t& p) const {
    return tracker_ && tracker_->has_participant(p);
  }
  bool write(T& sample) { return w_->write(&sample); }
  // The Fast DDS return code of a write (RETCODE_OK = 0), for diagnostics.
  int write_code(T& sample) { return w_->write(&sample, fdds::HANDLE_NIL)(); }
  // Waits until every matched reader acknowledged what was written (at most timeout_s).
  bool wait_acked(double timeout_s) {
    const auto sec = static_cast<int>(timeout_s);
    const auto ns = static_cast<unsigned>((timeout_s - sec) * 1e9);
    return w_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(sec, ns)) ==
           ReturnCode_t::RETCODE_OK;
  }
  int matched() const {
    fdds::PublicationMatchedStatus st;
    w_->get_publication_matched_status(st);
    return st.current_count;
  }

 private:
  fdds::TypeSupport type_;
  fdds::DataWriter* w_ = nullptr;
  Node* node_ = nullptr;
  const MatchTracker* tracker_ = nullptr;
};

template <class T, class PST>
class Reader {
 public:
  Reader() = default;
  Reader(Node& n, const char* topic_name, QosClass q, bool best_effort = false,
         double min_separation_s = 0)
      : type_(new KeySafe<PST>()),
        r_(n.reader(topic_name, type_, q, best_effort, min_separation_s)) {
    r_->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  }
  // Takes the next valid sample; false when none is left. `from`: the writer's participant.
  bool take(T& sample, eprosima::fastrtps::rtps::GuidPrefix_t* from = nullptr) {
    fdds::SampleInfo info;
    while (r_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (from) *from = info.sample_identity.writer_guid().guidPrefix;
      return true;
    }
    return false;
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus st;
    r_->get_subscription_matched_status(st);
    return st.current_count;
  }
  // Samples this reader will never get (a reliable reader: the writer's history moved past them
  // before they were repaired), counted since it was made.
  long long lost() const {
    fdds::SampleLostStatus st;
    r_->get_sample_lost_status(st);
    return st.total_count;
  }
  fdds::Condition& condition() { return r_->get_statuscondition(); }
  // Calls l->on_data_available on Fast DDS's receiving thread for every new sample; nullptr
  // removes it (before the listener goes away).
  void set_listener(fdds::DataReaderListener* l) {
    r_->set_listener(l, l ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
  }

 private:
  fdds::TypeSupport type_;
  fdds::DataReader* r_ = nullptr;
};

// Every Node calls it before its participant exists (heliflex/shm_files.hpp).
using heliflex::remove_stale_shm_files;

// host:pid:nonce, unique per process.
std::string make_instance_id();

}  // namespace heliflex::dds
