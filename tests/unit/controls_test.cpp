// Unit tests of the control schedule (step, pulse, doublet, 3-2-1-1 shapes on top of trim).
#include <gtest/gtest.h>

#include <numbers>

#include "heliflex/control_schedule.hpp"
#include "heliflex/errors.hpp"

namespace heliflex {
namespace {

TEST(InputShape, ShapesAtSampleTimes) {
  // width 1 s starting at 2 s
  EXPECT_EQ(input_shape_value(InputShape::kStep, 1.99, 2, 1), 0);
  EXPECT_EQ(input_shape_value(InputShape::kStep, 100, 2, 1), 1);
  EXPECT_EQ(input_shape_value(InputShape::kPulse, 2.5, 2, 1), 1);
  EXPECT_EQ(input_shape_value(InputShape::kPulse, 3.0, 2, 1), 0);
  EXPECT_EQ(input_shape_value(InputShape::kDoublet, 2.5, 2, 1), 1);
  EXPECT_EQ(input_shape_value(InputShape::kDoublet, 3.5, 2, 1), -1);
  EXPECT_EQ(input_shape_value(InputShape::kDoublet, 4.0, 2, 1), 0);
  const double expect3211[] = {1, 1, 1, -1, -1, 1, -1, 0};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(input_shape_value(InputShape::k3211, 2.5 + i, 2, 1), expect3211[i]) << i;
}

TEST(ControlSchedule, TrimPlusDoubletInDegrees) {
  const auto node = YAML::Load(R"(
trim: {theta0_deg: 10, theta1c_deg: 1}
inputs:
  - {control: theta1c, shape: doublet, start_s: 1.0, width_s: 0.5, amplitude_deg: 2}
)");
  const ControlSchedule s =
      parse_control_schedule(YamlFields(node, "c.yaml", scenario_schema(), "controls"));
  constexpr double d = std::numbers::pi / 180;
  EXPECT_NEAR(evaluate_schedule(s, 0, 0.5).theta1c, 1 * d, 1e-15);
  EXPECT_NEAR(evaluate_schedule(s, 0, 1.2).theta1c, 3 * d, 1e-15);
  EXPECT_NEAR(evaluate_schedule(s, 0, 1.7).theta1c, -1 * d, 1e-15);
  EXPECT_NEAR(evaluate_schedule(s, 0, 2.1).theta1c, 1 * d, 1e-15);
  EXPECT_NEAR(evaluate_schedule(s, 0, 2.1).theta0, 10 * d, 1e-15);
}

TEST(ControlSchedule, PitchChannelNeedsDegrees) {
  const auto node =
      YAML::Load("inputs: [{control: theta0, shape: step, start_s: 0, amplitude: 1}]");
  EXPECT_THROW(parse_control_schedule(YamlFields(node, "c.yaml", scenario_schema(), "controls")),
               ConfigError);
}

}  // namespace
}  // namespace heliflex
