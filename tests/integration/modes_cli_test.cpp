// heliflex-modes command line: JSON report, resonance-chart CSV and PNG, clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "heliflex/build_id.hpp"
#include "process.hpp"
#include "run_fixture.hpp"

namespace heliflex::test {
namespace {

class ModesCli : public RunFixture {
 protected:
  int run(const std::vector<std::string>& args, const std::string& out) {
    Process p(bin("heliflex-modes"), args, (dir_ / out).string());
    EXPECT_TRUE(p.wait_for(60));
    return p.exit_code().value_or(-1);
  }
  std::string blade() const {
    return std::string(HELIFLEX_SOURCE_DIR) + "/deploy/aircraft/bo105-blade.yaml";
  }
};

// Every program says which build it is (git describe at build time), and report.json carries it.
TEST_F(ModesCli, EveryProgramSaysItsBuild) {
  init(0);
  const std::string want = std::string("heliflex ") + heliflex::build_id() + "\n";
  EXPECT_NE(std::string(heliflex::build_id()), "");
  for (const char* p : {"heliflex-rotor", "heliflex-airframe", "heliflex-controls",
                        "heliflex-supervisor", "heliflex-monitor", "heliflex-sim",
                        "heliflex-report", "heliflex-modes", "heliflex-stick"}) {
    const std::string out = std::string(p) + ".version";
    Process proc(bin(p), {"--version"}, (dir_ / out).string());
    ASSERT_TRUE(proc.wait_for(30)) << p;
    EXPECT_EQ(proc.exit_code().value_or(-1), 0) << p;
    EXPECT_EQ(read_file(dir_ / out), want) << p;
  }
  const auto sc = write_scenario("s.yaml", two_mass_scenario(0.01));
  run_sim(sc, "sim");
  EXPECT_EQ(report(dir_ / "sim")["build_id"], heliflex::build_id());
}

// Every program that reads a configuration file checks one with --validate (0 valid, 2 not,
// naming file, key and range) and prints each type's JSON Schema with --print-schema.
TEST_F(ModesCli, EveryConfigReaderValidatesAndPrintsSchemas) {
  init(0);
  const std::string src = HELIFLEX_SOURCE_DIR;
  const auto bad =
      write_scenario("bad.yaml",
                     "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: 1}\n"
                     "trim: {type: none, max_iterations: 500}\n");
  for (const char* p :
       {"heliflex-rotor", "heliflex-airframe", "heliflex-controls", "heliflex-supervisor",
        "heliflex-sim", "heliflex-modes", "heliflex-stick"}) {
    const std::string name = p;
    auto run_it = [&](const std::vector<std::string>& args, const std::string& out) {
      Process proc(bin(p), args, (dir_ / out).string());
      EXPECT_TRUE(proc.wait_for(30)) << p;
      return proc.exit_code().value_or(-1);
    };
    EXPECT_EQ(run_it({"--validate", src + "/deploy/scenarios/bo105-live.yaml"}, name + ".ok"), 0);
    // The build tree's data: build/share/heliflex (heliflex/data_dir.hpp).
    const std::string data =
        (std::filesystem::canonical(std::string(HELIFLEX_BIN_DIR) + "/..") / "share/heliflex")
            .string();
    EXPECT_EQ(read_file(dir_ / (name + ".ok")),
              src + "/deploy/scenarios/bo105-live.yaml: valid scenario file (checked with " + data +
                  "/aircraft/bo105.yaml, " + data + "/aircraft/bo105-blade.yaml, " + data +
                  "/aircraft/../airfoils/naca23012-hart2.c81)\n")
        << p;
    EXPECT_EQ(run_it({"--validate", bad.string()}, name + ".bad"), 2) << p;
    EXPECT_NE(read_file(dir_ / (name + ".bad"))
                  .find("bad.yaml: trim.max_iterations: value 500 is out of range; allowed [1, "
                        "200]"),
              std::string::npos)
        << p << ": " << read_file(dir_ / (name + ".bad"));
    EXPECT_EQ(run_it({"--validate", src + "/deploy/sticks/default.yaml"}, name + ".stick"), 0);
    EXPECT_EQ(run_it({"--print-schema", "aircraft"}, name + ".schema"), 0) << p;
    const auto j = nlohmann::json::parse(read_file(dir_ / (name + ".schema")));
    EXPECT_EQ(j["properties"]["rotor"]["properties"]["blades"]["maximum"], 8) << p;
    EXPECT_EQ(run_it({"--print-schema", "plane"}, name + ".noschema"), 2) << p;
  }
}

TEST_F(ModesCli, JsonHasEveryDofAndPerRev) {
  init(0);
  ASSERT_EQ(run({"--blade", blade(), "--json", "--modes", "8"}, "out.json"), 0);
  const auto j = nlohmann::json::parse(read_file(dir_ / "out.json"));
  EXPECT_DOUBLE_EQ(j["omega"].get<double>(), 44.4);
  for (const char* d : {"flap", "lag", "torsion"}) {
    ASSERT_EQ(j["modes"][d].size(), 8u) << d;
    EXPECT_EQ(j["modes"][d][0]["index"], 1);
    EXPECT_NEAR(j["modes"][d][0]["per_rev"].get<double>() * 44.4,
                j["modes"][d][0]["frequency_rad_s"].get<double>(), 1e-9);
  }
}

TEST_F(ModesCli, SweepCsvAndPlot) {
  init(0);
  ASSERT_EQ(run({"--blade", blade(), "--sweep", "0:50:1", "--modes", "3"}, "sweep.csv"), 0);
  EXPECT_EQ(count_lines(dir_ / "sweep.csv"), 52u);  // header + 51 speeds
  const auto png = dir_ / "chart.png";
  ASSERT_EQ(run({"--blade", blade(), "--plot", png.string(), "--modes", "3"}, "plot.log"), 0)
      << read_file(dir_ / "plot.log");
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  const std::string head = read_file(png).substr(1, 3);
  EXPECT_EQ(head, "PNG");
}

TEST_F(ModesCli, BadInputsAreNamed) {
  init(0);
  const auto bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "radius: -1\nroot_offset: 0\nhub: hingeless\nstations: []\n";
  EXPECT_EQ(run({"--blade", bad.string()}, "bad.log"), 2);
  EXPECT_NE(read_file(dir_ / "bad.log").find("bad.yaml: radius: value -1 is out of range"),
            std::string::npos);
  EXPECT_EQ(run({"--blade", blade(), "--sweep", "10:0:1"}, "sweep.log"), 2);
  EXPECT_NE(read_file(dir_ / "sweep.log").find("--sweep"), std::string::npos);
}

}  // namespace
}  // namespace heliflex::test
