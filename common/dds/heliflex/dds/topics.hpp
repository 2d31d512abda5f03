// The DDS side of the topic list (heliflex/topic_list.hpp): each recorded topic's name, IDL type,
// generated PubSubType and sample type, as one typed entry per topic. The monitor's readers, the
// conversions it uses and its bookkeeping expand this tuple; the topic table's rows come from the
// same list (topology.hpp).
#pragma once

#include <cstddef>
#include <tuple>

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
