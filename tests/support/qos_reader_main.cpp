// heliflex-qos-reader: a foreign Fast DDS subscriber with the QoS an outside reader may choose,
// for the observer tests (idl/README.md "Attaching your own subscriber"). It reads the run's data
// and state topics over loopback UDP with the given reliability, durability and history, takes the
// samples or never takes them (with --multicast GROUP:PORT its readers also announce that UDP
// multicast locator, so that writers with several such readers send each sample once), and
// prints one JSON line: {"matched": {topic: writers matched, ...},
// "read": {topic: n, ...}}. Exit 0 when it ran, 2 on a bad command line, 1 when Fast DDS refused an
// entity.
#include <fastdds/rtps/common/Locator.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "heliflex/dds/service_base.hpp"
#include "heliflex/errors.hpp"

using namespace heliflex::dds;

namespace {

struct Options {
  std::string reliability = "reliable", durability = "volatile";
  int history = 1;  // KEEP_LAST depth; 0 = KEEP_ALL
  bool take = true;
  double listen_s = 5;
  std::optional<eprosima::fastrtps::rtps::Locator_t> multicast;  // --multicast GROUP:PORT
};

// --multicast's value as a UDPv4 locator into `loc`; "" or what is wrong with it.
std::string parse_multicast(const std::string& v, eprosima::fastrtps::rtps::Locator_t& loc) {
  using eprosima::fastrtps::rtps::IPLocator;
  const auto colon = v.rfind(':');
  if (colon == std::string::npos) return "GROUP:PORT, e.g. 239.255.0.1:7900";
  const std::string group = v.substr(0, colon), port = v.substr(colon + 1);
  loc.kind = LOCATOR_KIND_UDPv4;
  if (!IPLocator::isIPv4(group) || !IPLocator::setIPv4(loc, group) || !IPLocator::isMulticast(loc))
    return "the group must be an IPv4 multicast address (224.0.0.0 to 239.255.255.255)";
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoul(port) < 1024 ||
      std::stoul(port) > 65535)
    return "the port must be 1024 to 65535";
  loc.port = static_cast<std::uint32_t>(std::stoul(port));
  return "";
}

// One topic: a reader of type T with the chosen QoS and a count of what it took.
struct AnyReader {
  virtual ~AnyReader() = default;
  virtual long long drain() = 0;
  fdds::DataReader* reader = nullptr;
  std::string name;
  long long count = 0;
};

template <class T, class PST>
struct TypedReader : AnyReader {
  TypedReader(fdds::DomainParticipant* p, fdds::Subscriber* sub, const char* topic_name,
              const Options& o) {
    name = std::string(topic_name).substr(std::string("heliflex/").size());
    fdds::TypeSupport type(new PST());
    type.register_type(p);
    fdds::Topic* t = p->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReaderQos q = sub->get_default_datareader_qos();
    q.reliability().kind = o.reliability == "reliable" ? fdds::RELIABLE_RELIABILITY_QOS
                                                       : fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = o.durability == "transient_local" ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                            : fdds::VOLATILE_DURABILITY_QOS;
    if (o.history == 0) {
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      // A small reader that fills up and stays full when it never takes.
      q.resource_limits().max_samples_per_instance = 100;
      q.resource_limits().max_instances = 64;
      q.resource_limits().max_samples = 100 * 64;
    } else {
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = o.history;
      q.resource_limits().max_instances = 64;
      q.resource_limits().max_samples_per_instance = o.history;
      q.resource_limits().max_samples = o.history * 64;
    }
    q.data_sharing().off();
    if (o.multicast) q.endpoint().multicast_locator_list.push_back(*o.multicast);
    reader = sub->create_datareader(t, q);
    if (!reader) throw std::runtime_error("cannot create reader for " + name);
  }
  long long drain() override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) ++count;
    return count;
  }
  T sample;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heliflex-qos-reader: a foreign subscriber with a chosen reader QoS"};
  CommonCli cli;
  cli.dds.transport = "udp";
  cli.add(app);
  Options o;
  app.add_option("--reliability", o.reliability)->check(CLI::IsMember({"reliable", "best_effort"}));
  app.add_option("--durability", o.durability)
      ->check(CLI::IsMember({"volatile", "transient_local"}));
  app.add_option("--history", o.history, "KEEP_LAST depth, 0 = KEEP_ALL")
      ->check(CLI::Range(0, 4096));
  app.add_option("--take", o.take, "take the samples (false: never take, the history fills)");
  app.add_option("--listen-s", o.listen_s)->check(CLI::Range(0.1, 600.0));
  std::string multicast;
  app.add_option("--multicast", multicast,
                 "also a UDP multicast locator GROUP:PORT, e.g. 239.255.0.1:7900")
      ->check([](const std::string& v) {
        eprosima::fastrtps::rtps::Locator_t loc;
        return parse_multicast(v, loc);
      });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (!multicast.empty()) parse_multicast(multicast, o.multicast.emplace());  // checked above
  setup_logging("qos-reader", "warn");
  try {
    cli.place();
  } catch (const heliflex::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  install_signal_handlers();
  try {
    Node node(cli.dds, "heliflex-qos-reader");
    fdds::DomainParticipant* p = node.participant();
    fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    std::vector<std::unique_ptr<AnyReader>> readers;
    auto add = [&]<class T, class PST>(const char* topic_name) {
      readers.push_back(std::make_unique<TypedReader<T, PST>>(p, sub, topic_name, o));
    };
    using namespace heliflex;
    add.operator()<ControlInputs, ControlInputsPubSubType>(topic::kControlInputs);
    add.operator()<AirframeState, AirframeStatePubSubType>(topic::kAirframeState);
    add.operator()<RotorLoads, RotorLoadsPubSubType>(topic::kRotorLoads);
    add.operator()<RotorState, RotorStatePubSubType>(topic::kRotorState);
    add.operator()<StepGrant, StepGrantPubSubType>(topic::kStepGrant);
    add.operator()<RunConfig, RunConfigPubSubType>(topic::kRunConfig);
    add.operator()<ServiceStatus, ServiceStatusPubSubType>(topic::kServiceStatus);
    const auto until = SteadyClock::now() + std::chrono::duration<double>(o.listen_s);
    while (SteadyClock::now() < until && !g_stop_requested) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (o.take)
        for (auto& r : readers) r->drain();
    }
    nlohmann::json out{{"read", nlohmann::json::object()}, {"matched", nlohmann::json::object()}};
    for (auto& r : readers) {
      fdds::SubscriptionMatchedStatus st;
      r->reader->get_subscription_matched_status(st);
      out["read"][r->name] = r->count;
      out["matched"][r->name] = st.current_count;
      sub->delete_datareader(r->reader);
    }
    p->delete_subscriber(sub);
    std::cout << out.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "heliflex-qos-reader: " << e.what() << std::endl;
    return 1;
  }
}
