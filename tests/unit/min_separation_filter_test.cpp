// The writer-side decimation filter (heliflex/dds/min_separation_filter.hpp): its parameter is
// checked, and a filter passes a sample only once its separation has passed since the last one
// it passed (with the documented 20 % allowance for transport jitter).
#include "heliflex/dds/min_separation_filter.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <memory>
#include <thread>
#include <vector>

namespace heliflex::dds {
namespace {

using eprosima::fastdds::dds::IContentFilter;
using eprosima::fastrtps::types::ReturnCode_t;

using Params = eprosima::fastdds::dds::LoanableSequence<const char*>;

Params params_of(const std::vector<const char*>& values) {
  Params seq(static_cast<Params::size_type>(values.size()));
  seq.length(static_cast<Params::size_type>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    seq[static_cast<Params::size_type>(i)] = values[i];
  return seq;
}

// A filter made by the factory with these parameters (nullptr and the code when refused).
std::pair<IContentFilter*, ReturnCode_t> make(const std::vector<const char*>& params) {
  const Params seq = params_of(params);
  IContentFilter* f = nullptr;
  const ReturnCode_t rc = MinSeparationFilterFactory::instance().create_content_filter(
      kMinSeparationFilter, "heliflex::AirframeState", nullptr, kMinSeparationExpression, seq, f);
  return {f, rc};
}

bool pass(const IContentFilter* f) {
  return f->evaluate(IContentFilter::SerializedPayload(), IContentFilter::FilterSampleInfo(),
                     IContentFilter::GUID_t());
}

TEST(MinSeparationFilter, BadParametersAreRefused) {
  for (const std::vector<const char*>& bad :
       {std::vector<const char*>{}, {"0"}, {"-1"}, {"11"}, {"x"}, {"0.05s"}, {"0.1", "0.2"}}) {
    const auto [f, rc] = make(bad);
    EXPECT_EQ(f, nullptr);
    EXPECT_EQ(rc, ReturnCode_t::RETCODE_BAD_PARAMETER) << (bad.empty() ? "(none)" : bad[0]);
  }
  const Params seq;
  IContentFilter* f = nullptr;
  EXPECT_EQ(MinSeparationFilterFactory::instance().create_content_filter("OTHER", "t", nullptr, "",
                                                                         seq, f),
            ReturnCode_t::RETCODE_UNSUPPORTED);
}

TEST(MinSeparationFilter, PassesASampleOncePerSeparation) {
  const auto [f, rc] = make({"0.2"});
  ASSERT_EQ(rc, ReturnCode_t::RETCODE_OK);
  ASSERT_NE(f, nullptr);
  EXPECT_TRUE(pass(f));   // the first sample
  EXPECT_FALSE(pass(f));  // at once after it
  EXPECT_FALSE(pass(f));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE(pass(f));  // a separation later
  EXPECT_FALSE(pass(f));
  // Updated parameters apply to the same filter.
  const Params fast = params_of({"0.001"});
  IContentFilter* g = f;
  ASSERT_EQ(MinSeparationFilterFactory::instance().create_content_filter(kMinSeparationFilter, "t",
                                                                         nullptr, nullptr, fast, g),
            ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(g, f);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_TRUE(pass(g));
  EXPECT_EQ(MinSeparationFilterFactory::instance().delete_content_filter(kMinSeparationFilter, g),
            ReturnCode_t::RETCODE_OK);
}

}  // namespace
}  // namespace heliflex::dds
