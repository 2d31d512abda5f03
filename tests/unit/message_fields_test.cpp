// The one field list of each step input (heliflex/message_fields.hpp): the CSV columns it gives
// are the recording format's (a public contract), every field of the list survives the IDL
// conversions written out in services/shell/convert.cpp and a CSV row, and the finiteness
// check of a received sample sees every value.
#include "heliflex/message_fields.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "heliflex/dds/convert.hpp"
#include "heliflex/messages.hpp"

namespace heliflex {
namespace {

// A sample whose every value is its own: step 7, then 0.25, 1.25, 2.25, ... in column order.
template <MessageFields S>
S distinct() {
  std::vector<double> v(column_count<S>());
  v[0] = 7;
  for (std::size_t i = 1; i < v.size(); ++i) v[i] = static_cast<double>(i) - 0.75;
  return from_csv_values<S>(v.data());
}

TEST(MessageFields, CsvColumnsAreTheRecordingFormat) {
  EXPECT_EQ(csv_header<ControlSample>(),
            "step,t[s],theta0[rad],theta1s[rad],theta1c[rad],theta0tr[rad],aux0[N],aux1[N],"
            "aux2[N],aux3[N]");
  EXPECT_EQ(csv_header<AirframeSample>(),
            "step,t[s],x_earth[m],y_earth[m],z_earth[m],u[m/s],v[m/s],w[m/s],p[rad/s],q[rad/s],"
            "r[rad/s],q_w,q_x,q_y,q_z,phi[rad],theta[rad],psi[rad],u_dot[m/s2],v_dot[m/s2],"
            "w_dot[m/s2],p_dot[rad/s2],q_dot[rad/s2],r_dot[rad/s2]");
  EXPECT_EQ(csv_header<RotorLoadsSample>(),
            "step,t[s],Fx_fus[N],Fy_fus[N],Fz_fus[N],Mx_fus[Nm],My_fus[Nm],Mz_fus[Nm],Fx_O[N],"
            "Fy_O[N],Fz_O[N],Mx_O[Nm],My_O[Nm],Mz_O[Nm],thrust[N],torque[Nm],power[W]");
  EXPECT_EQ(column_count<AirframeSample>(), 24u);
}

template <class S, class M>
void expect_round_trips() {
  const S s = distinct<S>();
  std::vector<double> row;
  csv_values(s, row);
  EXPECT_EQ(row.size(), column_count<S>());
  EXPECT_EQ(from_csv_values<S>(row.data()), s);  // CSV row and back
  M m;
  dds::to_idl(s, "run-1", m);
  S back;
  dds::from_idl(m, back);
  EXPECT_EQ(back, s) << "a field of the list is lost in to_idl or from_idl";
  EXPECT_EQ(m.run_id(), "run-1");
}

TEST(MessageFields, EveryFieldSurvivesTheIdlConversionsAndACsvRow) {
  expect_round_trips<ControlSample, heliflex::ControlInputs>();
  expect_round_trips<AirframeSample, heliflex::AirframeState>();
  expect_round_trips<RotorLoadsSample, heliflex::RotorLoads>();
}

template <class S>
void expect_each_value_checked() {
  std::vector<double> row;
  csv_values(distinct<S>(), row);
  EXPECT_TRUE(all_finite(from_csv_values<S>(row.data())));
  for (std::size_t i = 1; i < row.size(); ++i) {  // column 0 is the step, an integer
    std::vector<double> bad = row;
    bad[i] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(all_finite(from_csv_values<S>(bad.data()))) << "column " << i;
  }
}

TEST(MessageFields, AllFiniteChecksEveryValue) {
  expect_each_value_checked<ControlSample>();
  expect_each_value_checked<AirframeSample>();
  expect_each_value_checked<RotorLoadsSample>();
}

}  // namespace
}  // namespace heliflex
