// A time-based filter done by the writer: Fast DDS 2.9 does not implement the TIME_BASED_FILTER
// QoS, so heliflex registers a custom content filter (filter class kMinSeparationFilter) in every
// participant. A reader of a ContentFilteredTopic of that class, with one parameter, the minimum
// separation in seconds, gets a sample only if at least that long (the evaluating process's
// steady clock) has passed since the last one it was given. Where the writer's participant has
// the filter (every heliflex process: Node registers it), the writer evaluates it before sending,
// so a decimated reader costs the writer a clock read per sample, not a send and the reader's
// wake-up. A writer without it (another DDS implementation) sends everything and the reader
// filters. Used by heliflex-view (--rate); the run's own readers never filter.
#pragma once

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace heliflex::dds {

inline constexpr const char* kMinSeparationFilter = "HELIFLEX_MIN_SEPARATION";
inline constexpr const char* kMinSeparationExpression = "min_separation_s = %0";

// The accepted separations, s: 1 ms (the fastest display) to 10 s.
inline constexpr double kMinSeparationLow = 0.001;
inline constexpr double kMinSeparationHigh = 10.0;

class MinSeparationFilterFactory : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression,
                                     const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter) override;
  // The one factory of the process (it outlives every participant).
  static MinSeparationFilterFactory& instance();
};

}  // namespace heliflex::dds
