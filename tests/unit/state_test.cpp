// Model state as values (issue 16 items 1-2): the field stream (state_archive.hpp), the
// checkpoint header (checkpoint.hpp), and every role model's save/load: a model loaded with
// another's state steps bit for bit as that model does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "heliflex/bo105_system.hpp"
#include "heliflex/build_id.hpp"
#include "heliflex/checkpoint.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/models.hpp"
#include "heliflex/rotor/rotor_role.hpp"
#include "heliflex/state_archive.hpp"
#include "heliflex/trim.hpp"

namespace heliflex {
namespace {

struct Inner {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(3);
  bool flag = false;
  bool operator==(const Inner&) const = default;
  template <class V, class S>
  static void fields(V& v, S& s) {
    v("v", s.v);
    v("flag", s.flag);
  }
};
struct Sample {
  double x = 0;
  std::int64_t k = 0;
  int i = 0;
  std::string text;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::vector<double> values = std::vector<double>(4, 0.0);
  std::array<double, 2> pair{};
  std::vector<Inner> inner = std::vector<Inner>(2);
  bool operator==(const Sample& o) const {
    return x == o.x && k == o.k && i == o.i && text == o.text && p == o.p &&
           q.coeffs() == o.q.coeffs() && values == o.values && pair == o.pair && inner == o.inner;
  }
  template <class V, class S>
  static void fields(V& v, S& s) {
    v("x", s.x);
    v("k", s.k);
    v("i", s.i);
    v("text", s.text);
    v("p", s.p);
    v("q", s.q);
    v("values", s.values);
    v("pair", s.pair);
    v("inner", s.inner);
  }
};

Sample filled() {
  Sample s;
  s.x = 0.1 + 0.2;  // not a short decimal: the bits must survive
  s.k = -(std::int64_t{1} << 40);
  s.i = -7;
  s.text = std::string("a\0b", 3);
  s.p = {1e-300, -0.0, std::numeric_limits<double>::denorm_min()};
  s.q = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  s.values = {1, 2, 3, 4};
  s.pair = {std::numeric_limits<double>::infinity(), -1};
  s.inner[1].v = Eigen::Vector3d(7, 8, 9);
  s.inner[1].flag = true;
  return s;
}

TEST(StateArchive, RoundTripIsBitExact) {
  const Sample a = filled();
  StateWriter w;
  w("sample", a);
  Sample b;
  StateReader r(w.bytes(), "mem");
  r("sample", b);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::memcmp(&a.x, &b.x, sizeof(double)), 0);
  EXPECT_TRUE(std::signbit(b.p.y()));
}

// The error names the file and the field's whole path.
void expect_refused(const std::string& bytes, Sample into, const std::string& field,
                    const std::string& words) {
  StateReader r(bytes, "ck.bin");
  try {
    r("sample", into);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "ck.bin");
    EXPECT_EQ(e.key(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(StateArchive, RefusesAnotherSizeNameTypeAndTruncation) {
  StateWriter w;
  w("sample", filled());
  Sample bigger;
  bigger.inner[1].v = Eigen::VectorXd::Zero(5);
  expect_refused(w.bytes(), bigger, "sample.inner[1].v", "3 values here, this model has 5");
  Sample longer;
  longer.values.resize(5);
  expect_refused(w.bytes(), longer, "sample.values", "4 values here, this model has 5");
  expect_refused(w.bytes().substr(0, w.bytes().size() - 3), Sample{}, "sample.inner[1].flag",
                 "truncated");
  StateWriter other;
  other("sample", Inner{});  // a group with other fields
  expect_refused(other.bytes(), Sample{}, "sample.x", "found field 'v'");
  StateWriter typed;
  typed("sample", 1.0);
  expect_refused(typed.bytes(), Sample{}, "sample", "is numbers here, this model has group");
}

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("heliflex_state_test_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

TEST(Checkpoint, HeaderRefusesOtherFormatBuildAndScenario) {
  const std::string dir = temp_dir("header");
  const std::string f = dir + "/a.ckpt";
  write_checkpoint(f, begin_checkpoint({build_id(), scenario_hash("x: 1"), 42}));
  CheckpointHeader h;
  StateReader r = open_checkpoint(f, h);
  EXPECT_EQ(h.step, 42);
  EXPECT_NO_THROW(check_scenario_hash(r, h, scenario_hash("x: 1")));
  try {
    check_scenario_hash(r, h, scenario_hash("x: 2"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "scenario_hash");
    EXPECT_NE(std::string(e.what()).find(scenario_hash("x: 1")), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(scenario_hash("x: 2")), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(f + ".tmp"));

  write_checkpoint(f, begin_checkpoint({"v0.0-other", "0", 1}));
  try {
    open_checkpoint(f, h);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "build_id");
    EXPECT_NE(std::string(e.what()).find("v0.0-other"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(build_id()), std::string::npos) << e.what();
  }
  std::string bytes = begin_checkpoint({build_id(), "0", 1}).bytes();
  bytes[8] = 9;  // format 9
  std::ofstream(f, std::ios::binary) << bytes;
  try {
    open_checkpoint(f, h);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "format");
    EXPECT_NE(std::string(e.what()).find("format 9, this build reads format 1"), std::string::npos);
  }
  std::ofstream(f, std::ios::binary) << "not a checkpoint at all";
  EXPECT_THROW(open_checkpoint(f, h), ConfigError);
  EXPECT_THROW(open_checkpoint(dir + "/missing.ckpt", h), ConfigError);
  std::filesystem::remove_all(dir);
}

// A Bo 105 at 80 kt from rest, with the fidelity given.
Scenario bo105(const std::string& fidelity, const std::string& controls = "") {
  return parse_scenario(
      "system: bo105\naircraft: bo105.yaml\nflight: {speed_kt: 80}\n"
      "fidelity: {" +
          fidelity +
          "}\nrun: {dt_s: 0.002, duration_s: 1}\n"
          "controls: {trim: {theta0_deg: 8, theta1s_deg: -3}" +
          controls + "}\n",
      "state_test.yaml");
}

struct Models {
  std::unique_ptr<ControlsModel> controls;
  std::unique_ptr<RotorModel> rotor;
  std::unique_ptr<AirframeModel> airframe;
  RotorOutput out;
  AirframeSample af;
  explicit Models(const Scenario& s)
      : controls(make_controls_model(s)),
        rotor(make_rotor_model(s)),
        airframe(make_airframe_model(s)),
        out(rotor->make_output()),
        af(airframe->initial_state(0)) {}
  // Steps k0 .. k0 + n - 1 as the harness does; the rotor output and airframe sample of each.
  std::vector<std::pair<RotorOutput, AirframeSample>> run(const Scenario& s, std::int64_t k0,
                                                          int n) {
    std::vector<std::pair<RotorOutput, AirframeSample>> r;
    for (std::int64_t k = k0; k < k0 + n; ++k) {
      const double t = static_cast<double>(k) * s.dt_s;
      if (controls->needs_airframe()) controls->set_airframe(af);
      const ControlSample c = controls->inputs(k, t);
      rotor->step(c, af, k, t, s.dt_s, out);
      af = airframe->step(c, out.loads, k, t, s.dt_s);
      r.emplace_back(out, af);
    }
    return r;
  }
  std::string save() const {
    StateWriter w;
    controls->save_state(w);
    rotor->save_state(w);
    airframe->save_state(w);
    w("af", af);
    return w.bytes();
  }
  void load(const std::string& bytes) {
    StateReader r(bytes, "mem");
    controls->load_state(r);
    rotor->load_state(r);
    airframe->load_state(r);
    r("af", af);
    EXPECT_TRUE(r.at_end());
  }
};

bool same(const RotorOutput& a, const RotorOutput& b) {
  bool ok = a.loads.force_fus == b.loads.force_fus && a.loads.moment_fus == b.loads.moment_fus &&
            a.loads.power == b.loads.power && a.state.multiblade == b.state.multiblade &&
            a.state.inflow_states == b.state.inflow_states &&
            a.state.modal_states == b.state.modal_states &&
            a.power_split.induced == b.power_split.induced &&
            a.power_split.profile == b.power_split.profile;
  for (std::size_t i = 0; i < a.blade_loads.size(); ++i)
    ok = ok && a.blade_loads[i].flap_moment == b.blade_loads[i].flap_moment &&
         a.blade_loads[i].torsion_moment == b.blade_loads[i].torsion_moment;
  return ok;
}

// Saved after 40 steps, a fresh set of models loaded with the state runs the next 40 steps bit
// for bit as the originals do.
void expect_restores_exactly(const Scenario& s) {
  Models a(s);
  a.run(s, 0, 40);
  const std::string bytes = a.save();
  const auto expected = a.run(s, 40, 40);
  Models b(s);
  b.load(bytes);
  const auto got = b.run(s, 40, 40);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(same(got[i].first, expected[i].first)) << "rotor output of step " << 40 + i;
    ASSERT_EQ(got[i].second, expected[i].second) << "airframe sample of step " << 41 + i;
  }
  // Not a trivial pass: the state moved in those 40 steps.
  EXPECT_NE(a.save(), bytes);
}

TEST(ModelState, Bo105MainJobFidelityRestoresBitForBit) {
  // Peters-He 62 states, Leishman-Beddoes, wake curvature, SCAS: every stateful part.
  expect_restores_exactly(
      bo105("modes_per_dof: 6, elements: 20, inflow_states: 62, modal_damping: 0.05, "
            "unsteady_aero: true, wake_distortion: curvature",
            ", scas: true"));
}

TEST(ModelState, Bo105BackwardDifferencesUniformInflowRestoresBitForBit) {
  expect_restores_exactly(
      bo105("modes_per_dof: 3, elements: 12, elastic_rates: backward_difference"));
}

TEST(ModelState, TwoMassRestoresBitForBit) {
  expect_restores_exactly(
      load_scenario_file(std::string(HELIFLEX_SOURCE_DIR) + "/deploy/scenarios/two-mass.yaml"));
}

TEST(ModelState, RotorStateIsAComparableValue) {
  const Scenario s = bo105("modes_per_dof: 3, elements: 12, inflow_states: 15");
  rotor::RotorRole r(rotor_installation(s), rotor_fidelity(s), s.dt_s);
  Models m(s);
  const rotor::RotorRole::State s0 = r.state();
  rotor::RotorRole::State copy = s0;
  EXPECT_EQ(copy, s0);
  RotorOutput out = r.make_output();
  r.step(ControlSample{}, m.af, 0, 0.0, s.dt_s, out);
  const rotor::RotorRole::State s1 = r.state();
  EXPECT_NE(s1, s0);
  r.set_state(s0);  // back to the start: the same step gives the same state
  r.step(ControlSample{}, m.af, 0, 0.0, s.dt_s, out);
  EXPECT_EQ(r.state(), s1);
}

TEST(ModelState, LoadRefusesAnotherFidelityNamingTheField) {
  Models a(bo105("modes_per_dof: 3, elements: 12"));
  Models b(bo105("modes_per_dof: 4, elements: 12"));
  StateWriter w;
  a.rotor->save_state(w);
  StateReader r(w.bytes(), "x.ckpt");
  try {
    b.rotor->load_state(r);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "rotor.blades.response[0].q") << e.what();
    EXPECT_NE(std::string(e.what()).find("9 values here, this model has 12"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace heliflex

namespace heliflex {
namespace {

// Issue 16 item 4: every trim evaluation starts from a named, stored state, so its answer
// depends only on its point and that start. The six state columns of a Jacobian evaluated in
// the opposite order, by a fresh evaluator, give bit-identical answers.
TEST(HistoryFreeTrim, JacobianColumnsInAnyOrderGiveIdenticalAnswers) {
  const Scenario s = bo105("modes_per_dof: 3, elements: 12");
  const TrimOptions opt = trim_options(s);
  const auto g = trim_initial_guess(s);
  const TrimPointSpec p0 = trim_point(s, g);
  auto columns = [&](bool reverse) {
    InProcessTrimEvaluator ev(s, opt);
    const HeldEvaluation base = ev.evaluate(p0);  // from the rotor as built
    std::vector<HeldEvaluation> out(6);
    for (int n = 0; n < 6; ++n) {
      const int j = reverse ? 5 - n : n;
      TrimPointSpec p = p0;
      if (j < 3)
        p.velocity(j) += 0.5;
      else
        p.rates(j - 3) += 0.02;
      p.start_from = base.eval_id;
      out[static_cast<std::size_t>(j)] = ev.evaluate(p);
    }
    return out;
  };
  const auto a = columns(false), b = columns(true);
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(a[j].rotor.force, b[j].rotor.force) << "column " << j;
    EXPECT_EQ(a[j].rotor.moment, b[j].rotor.moment) << "column " << j;
    EXPECT_EQ(a[j].rotor.power, b[j].rotor.power) << "column " << j;
    EXPECT_EQ(a[j].rotor.revolutions, b[j].rotor.revolutions) << "column " << j;
    EXPECT_EQ(a[j].airframe.residual, b[j].airframe.residual) << "column " << j;
  }
  // Not trivially equal: the columns differ from each other.
  EXPECT_NE(a[0].rotor.force, a[1].rotor.force);
}

// Without a named start the rotor runs on from the previous evaluation (the order matters):
// the property above is the start's doing.
TEST(HistoryFreeTrim, WithoutANamedStartTheOrderMatters) {
  const Scenario s = bo105("modes_per_dof: 3, elements: 12");
  const auto g = trim_initial_guess(s);
  const TrimPointSpec p0 = trim_point(s, g);
  TrimPointSpec p1 = p0, p2 = p0;
  p1.velocity(0) += 0.5;
  p2.rates(1) += 0.02;
  InProcessTrimEvaluator a(s), b(s);
  a.evaluate(p0);
  b.evaluate(p0);
  const HeldEvaluation a1 = a.evaluate(p1);
  b.evaluate(p2);
  const HeldEvaluation b1 = b.evaluate(p1);
  EXPECT_NE(a1.rotor.force, b1.rotor.force);
}

}  // namespace
}  // namespace heliflex
