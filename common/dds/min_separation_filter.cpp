#include "heliflex/dds/min_separation_filter.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace heliflex::dds {

namespace {

using eprosima::fastdds::dds::IContentFilter;
using eprosima::fastrtps::types::ReturnCode_t;

// One per reader (on the writer's side: one per matched filtered reader). Evaluated on the
// writing thread; the atomic keeps a reader's filter correct if two threads ever write at once.
class MinSeparationFilter final : public IContentFilter {
 public:
  explicit MinSeparationFilter(double separation_s) { set(separation_s); }
  void set(double separation_s) {
    // A sample that arrives a little early is still taken: a reader-side evaluation after the
    // writer's must not drop what the writer let through because of the transport's jitter.
    separation_ns_ = static_cast<long long>(0.8 * separation_s * 1e9);
  }
  bool evaluate(const SerializedPayload&, const FilterSampleInfo&, const GUID_t&) const override {
    const long long now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::steady_clock::now().time_since_epoch())
                              .count();
    long long last = last_ns_.load(std::memory_order_relaxed);
    if (last != 0 && now - last < separation_ns_) return false;
    return last_ns_.compare_exchange_strong(last, now, std::memory_order_relaxed);
  }

 private:
  long long separation_ns_ = 0;
  mutable std::atomic<long long> last_ns_{0};
};

// The separation from the filter's one parameter; false if it is not a number in range.
bool parse_separation(const MinSeparationFilterFactory::ParameterSeq& p, double& s) {
  if (p.length() != 1 || !p[0]) return false;
  char* end = nullptr;
  s = std::strtod(p[0], &end);
  return end != p[0] && *end == '\0' && std::isfinite(s) && s >= kMinSeparationLow &&
         s <= kMinSeparationHigh;
}

}  // namespace

ReturnCode_t MinSeparationFilterFactory::create_content_filter(
    const char* filter_class_name, const char*, const eprosima::fastdds::dds::TopicDataType*,
    const char*, const ParameterSeq& parameters, IContentFilter*& filter) {
  if (!filter_class_name || std::strcmp(filter_class_name, kMinSeparationFilter) != 0)
    return ReturnCode_t::RETCODE_UNSUPPORTED;
  double s = 0;
  if (!parse_separation(parameters, s)) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (filter)
    static_cast<MinSeparationFilter*>(filter)->set(s);
  else
    filter = new MinSeparationFilter(s);
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t MinSeparationFilterFactory::delete_content_filter(const char* filter_class_name,
                                                               IContentFilter* filter) {
  if (!filter_class_name || std::strcmp(filter_class_name, kMinSeparationFilter) != 0)
    return ReturnCode_t::RETCODE_UNSUPPORTED;
  delete static_cast<MinSeparationFilter*>(filter);
  return ReturnCode_t::RETCODE_OK;
}

MinSeparationFilterFactory& MinSeparationFilterFactory::instance() {
  static MinSeparationFilterFactory factory;
  return factory;
}

}  // namespace heliflex::dds
