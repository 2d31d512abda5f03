// The DDS side of the topic list (heliflex/topic_list.hpp): each recorded topic's name, IDL type,
// generated PubSubType and sample type, as one typed entry per topic. The monitor's readers, the
// conversions it uses and its bookkeeping expand this tuple; the topic table's rows come from the
// same list (topology.hpp).
#pragma once

#include <cstddef>
#include <tuple>
#include <type_traits>

#include "heliflex/dds/topology.hpp"
#include "heliflex/topic_list.hpp"
#include "heliflexPubSubTypes.h"

namespace heliflex::dds {

template <class Idl, class PubSub, class Sample, class Batch, class BatchPubSub>
struct DataTopic {
  using idl_type = Idl;
  using pubsub_type = PubSub;
  using sample_type = Sample;
  using batch_type = Batch;  // <Idl>Batch: RECORD_BATCH_STEPS samples of the topic
  using batch_pubsub_type = BatchPubSub;
  const char* topic;        // "heliflex/<Idl>"
  const char* batch_topic;  // "heliflex/batch/<Idl>"
  RecordedTopic recorded;
  static constexpr std::size_t index = recorded_index<Sample>;
};

#define HELIFLEX_DATA_TOPIC_(Idl, Sample, file, writer, readers, step_input, past, opt) \
  DataTopic<heliflex::Idl, heliflex::Idl##PubSubType, Sample, heliflex::Idl##Batch,     \
            heliflex::Idl##BatchPubSubType>{"heliflex/" #Idl, "heliflex/batch/" #Idl,   \
                                            kRecordedTopics[recorded_index<Sample>]},
inline constexpr auto kDataTopics = std::tuple{HELIFLEX_RECORDED_TOPICS(HELIFLEX_DATA_TOPIC_)};
#undef HELIFLEX_DATA_TOPIC_

// Calls f(entry) for every recorded topic in the list's order.
template <class F>
void for_each_data_topic(F&& f) {
  std::apply([&](const auto&... t) { (f(t), ...); }, kDataTopics);
}

// What a program keeps per recorded topic: std::tuple<Per<Entry>...> over the entries' types
// (the monitor's recordings, the relay's readers and writers).
namespace detail {
template <template <class> class Per, class Tuple>
struct PerTopicOf;
template <template <class> class Per, class... T>
struct PerTopicOf<Per, std::tuple<T...>> {
  using type = std::tuple<Per<T>...>;
};
}  // namespace detail
template <template <class> class Per>
using PerDataTopic =
    typename detail::PerTopicOf<Per, std::remove_cv_t<decltype(kDataTopics)>>::type;

// Calls f(kept, entry) for every element of a PerDataTopic tuple with its topic's entry.
template <class Kept, class F>
void for_each_per_topic(Kept& kept, F&& f) {
  std::apply(
      [&](auto&... k) { std::apply([&](const auto&... t) { (f(k, t), ...); }, kDataTopics); },
      kept);
}

// The topic table's row of each entry is the list's own (topology.hpp expands the same list).
static_assert([] {
  bool ok = true;
  std::apply(
      [&](const auto&... t) {
        ((ok = ok && detail::find_route(t.topic) &&
               detail::find_route(t.topic)->qos == QosClass::kData &&
               detail::find_route(t.batch_topic) &&
               detail::find_route(t.batch_topic)->qos == QosClass::kBatch),
         ...);
      },
      kDataTopics);
  return ok;
}());

}  // namespace heliflex::dds
