// The one field list of each recorded message (heliflex/message_fields.hpp): the CSV columns it
// gives are the recording format's (a public contract), every field of the list survives the
// IDL conversions made from it (heliflex/dds/convert.hpp) and a CSV row, and the finiteness
// check of a received sample sees every value. The topic list (heliflex/topic_list.hpp) gives
// every recorded topic its route, its repair twin if it is a step input, and its file.
#include "heliflex/message_fields.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <set>
#include <string>

#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/topics.hpp"
#include "heliflex/messages.hpp"

namespace heliflex {
namespace {

// A sample whose every value is its own: step 7, then 0.25, 1.25, 2.25, ... in column order
// (integer columns 1, 2, 3, ...); `sized` gives the variable-length fields their lengths.
template <MessageFields S>
S distinct(S sized = S{}, double offset = 0) {
  std::vector<double> v(csv_values_count(sized));
  const auto ints = integer_columns(sized);
  v[0] = 7;
  for (std::size_t i = 1; i < v.size(); ++i)
    v[i] = std::find(ints.begin(), ints.end(), i) != ints.end()
               ? static_cast<double>(i)
               : static_cast<double>(i) - 0.75 + offset;
  from_csv_values(v.data(), sized);
  return sized;
}

RotorStateSample sized_rotor_state() {
  RotorStateSample s;
  s.inflow_states.resize(3);
  s.modal_states.resize(2);
  return s;
}
BladeLoadsSample sized_blade() {
  BladeLoadsSample b;
  for (auto* v : {&b.stations, &b.flap_moment, &b.lag_moment, &b.torsion_moment}) v->resize(2);
  return b;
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
            "Fy_O[N],Fz_O[N],Mx_O[Nm],My_O[Nm],Mz_O[Nm],thrust[N],torque[Nm],power[W],J11[kg],"
            "J12[kg],J13[kg],J14[kgm],J15[kgm],J16[kgm],J22[kg],J23[kg],J24[kgm],J25[kgm],"
            "J26[kgm],J33[kg],J34[kgm],J35[kgm],J36[kgm],J44[kgm2],J45[kgm2],J46[kgm2],"
            "J55[kgm2],J56[kgm2],J66[kgm2]");
  EXPECT_EQ(column_count<AirframeSample>(), 24u);
  EXPECT_EQ(csv_header(sized_rotor_state()),
            "step,t[s],azimuth[rad],omega[rad/s],beta0[rad],beta1c[rad],beta1s[rad],zeta0[rad],"
            "zeta1c[rad],zeta1s[rad],theta_el0[rad],theta_el1c[rad],theta_el1s[rad],CT,power[W],"
            "inflow_0,inflow_1,inflow_2,modal_0,modal_1");
  EXPECT_EQ(csv_header(sized_blade()),
            "step,t[s],blade,azimuth[rad],r0[r/R],flap0[Nm],lag0[Nm],torsion0[Nm],r1[r/R],"
            "flap1[Nm],lag1[Nm],torsion1[Nm]");
  EXPECT_EQ(integer_columns(sized_blade()), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(integer_columns(sized_rotor_state()), (std::vector<std::size_t>{0}));
}

template <class S, class M>
void expect_round_trips(S sized = S{}) {
  const S s = distinct<S>(sized);
  std::vector<double> row;
  csv_values(s, row);
  EXPECT_EQ(row.size(), csv_values_count(sized));
  S from_row = sized;
  from_csv_values(row.data(), from_row);
  EXPECT_EQ(from_row, s);  // CSV row and back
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
  expect_round_trips<RotorStateSample, heliflex::RotorState>(sized_rotor_state());
}

// Every entry of the topic list: its row in the topic table (the lockstep's data QoS, written by
// one party, read by the monitors besides its readers), its repair twin exactly when it is a
// step input (written by its writer, read by its readers among the services), a file of its own,
// and, for a message whose field list pairs with its IDL type, the round trip of every field.
TEST(TopicList, EveryRecordedTopicHasItsRouteRepairTwinFileAndConversion) {
  std::set<std::string> files;
  int step_inputs = 0;
  dds::for_each_data_topic([&](const auto& t) {
    using Topic = std::remove_cvref_t<decltype(t)>;
    using S = typename Topic::sample_type;
    using M = typename Topic::idl_type;
    SCOPED_TRACE(t.topic);
    EXPECT_EQ(std::string(t.topic), std::string("heliflex/") + t.recorded.idl);
    EXPECT_EQ(Topic::index, recorded_index<S>);
    EXPECT_STREQ(kRecordedTopics[Topic::index].file, t.recorded.file);
    EXPECT_TRUE(files.insert(t.recorded.file).second) << "two topics record to one file";
    const dds::TopicRoute* r = dds::detail::find_route(t.topic);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->qos, dds::QosClass::kData);
    EXPECT_STREQ(r->type, t.recorded.idl);
    EXPECT_TRUE(r->readers & dds::party::kMonitor);
    EXPECT_EQ(std::popcount(r->writers), 1);
    if (r->repair) {
      ++step_inputs;
      EXPECT_EQ(std::string(r->repair), std::string("heliflex/repair/") + t.recorded.idl);
      const dds::TopicRoute* twin = dds::detail::find_route(r->repair);
      ASSERT_NE(twin, nullptr);
      EXPECT_EQ(twin->qos, dds::QosClass::kRepair);
      EXPECT_EQ(twin->writers, r->writers);
      EXPECT_EQ(twin->readers, r->readers & dds::party::kServices);
    }
    if constexpr (dds::PairsWith<S, M>) {
      if constexpr (std::is_same_v<S, RotorStateSample>)
        expect_round_trips<S, M>(sized_rotor_state());
      else
        expect_round_trips<S, M>();
    }
  });
  EXPECT_EQ(files.size(), kRecordedTopicCount);
  EXPECT_EQ(step_inputs, 3);  // controls, airframe state, rotor loads
}

// One BladeLoads sample carries every blade of a step, with their step, time and radii once.
TEST(MessageFields, EveryBladeSurvivesTheBladeLoadsConversions) {
  std::vector<BladeLoadsSample> blades;
  for (int i = 0; i < 4; ++i) {
    BladeLoadsSample b = distinct(sized_blade(), 100.0 * i);
    b.t = blades.empty() ? b.t : blades.front().t;
    b.stations = blades.empty() ? b.stations : blades.front().stations;
    b.blade = i + 1;
    blades.push_back(b);
  }
  heliflex::BladeLoads m;
  dds::to_idl(blades, "run-1", m);
  std::vector<BladeLoadsSample> back;
  dds::from_idl(m, back);
  EXPECT_EQ(back, blades);
  std::vector<double> row;
  csv_values(blades[2], row);
  BladeLoadsSample from_row = sized_blade();
  from_csv_values(row.data(), from_row);
  EXPECT_EQ(from_row, blades[2]);
}

template <class S>
void expect_each_value_checked(S sized = S{}) {
  std::vector<double> row;
  csv_values(distinct<S>(sized), row);
  S s = sized;
  from_csv_values(row.data(), s);
  EXPECT_TRUE(all_finite(s));
  const auto ints = integer_columns(sized);
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (std::find(ints.begin(), ints.end(), i) != ints.end()) continue;  // always finite
    std::vector<double> bad = row;
    bad[i] = std::numeric_limits<double>::quiet_NaN();
    from_csv_values(bad.data(), s);
    EXPECT_FALSE(all_finite(s)) << "column " << i;
  }
}

TEST(MessageFields, AllFiniteChecksEveryValue) {
  expect_each_value_checked<ControlSample>();
  expect_each_value_checked<AirframeSample>();
  expect_each_value_checked<RotorLoadsSample>();
  expect_each_value_checked(sized_rotor_state());
  expect_each_value_checked(sized_blade());
}

}  // namespace
}  // namespace heliflex
