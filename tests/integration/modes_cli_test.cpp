// heliflex-modes command line: JSON report, resonance-chart CSV and PNG, clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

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
  for (const char* p :
       {"heliflex-rotor", "heliflex-airframe", "heliflex-controls", "heliflex-supervisor",
        "heliflex-monitor", "heliflex-sim", "heliflex-report", "heliflex-modes", "heliflex-section",
        "heliflex-stick", "heliflex-view", "heliflex-bridge"}) {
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

// heliflex-section, every option: the built-in NACA 0012 and a C81 table, both models, the motion
// options, --out and --plot; at zero amplitude the quasi-steady rows are one value and
// Leishman-Beddoes settles on it (its steady limit is the table).
TEST_F(ModesCli, SectionEveryOption) {
  init(0);
  auto section = [&](const std::vector<std::string>& args, const std::string& out) {
    Process p(bin("heliflex-section"), args, (dir_ / out).string());
    EXPECT_TRUE(p.wait_for(60));
    return p.exit_code().value_or(-1);
  };
  const auto csv = dir_ / "lb.csv", png = dir_ / "lb.png";
  ASSERT_EQ(section({"--airfoil", "naca0012-lb", "--model", "lb", "--mach", "0.3",
                     "--alpha-mean-deg", "10", "--alpha-amp-deg", "10", "--reduced-frequency",
                     "0.1", "--cycles", "2", "--out", csv.string(), "--plot", png.string()},
                    "lb.log"),
            0)
      << read_file(dir_ / "lb.log");
  EXPECT_EQ(count_lines(csv), 1u + 2 * 720);
  EXPECT_EQ(read_file(csv).substr(0, 22), "t_s,alpha_deg,cl,cd,cm");
  EXPECT_NE(read_file(dir_ / "lb.log").find("last cycle cl max"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_EQ(read_file(png).substr(1, 3), "PNG");
  const std::string c81 = std::string(HELIFLEX_SOURCE_DIR) + "/deploy/airfoils/naca23012-hart2.c81";
  auto last_cl = [&](const std::string& file) {
    const std::string text = read_file(dir_ / file);
    const auto end = text.find_last_not_of('\n');
    const auto start = text.rfind('\n', end) + 1;
    std::vector<double> cols;
    std::stringstream row(text.substr(start, end - start + 1));
    for (std::string cell; std::getline(row, cell, ',');) cols.push_back(std::stod(cell));
    return cols.at(2);
  };
  for (const char* model : {"quasi_steady", "lb"}) {
    const std::string out = std::string(model) + "-steady.csv";
    ASSERT_EQ(section({"--airfoil", c81, "--model", model, "--mach", "0.4", "--alpha-mean-deg", "5",
                       "--alpha-amp-deg", "0", "--cycles", "10", "--out", (dir_ / out).string()},
                      std::string(model) + ".log"),
              0)
        << model << ": " << read_file(dir_ / (std::string(model) + ".log"));
    EXPECT_EQ(count_lines(dir_ / out), 1u + 10 * 720) << model;
  }
  EXPECT_NEAR(last_cl("lb-steady.csv"), last_cl("quasi_steady-steady.csv"), 1e-5);
  // Without --out the CSV goes to standard output (the summary line to standard error).
  ASSERT_EQ(section({"--airfoil", "naca0012-lb", "--mach", "0.5", "--cycles", "1"}, "stdout.log"),
            0);
  EXPECT_EQ(read_file(dir_ / "stdout.log").substr(0, 22), "t_s,alpha_deg,cl,cd,cm");
  EXPECT_EQ(count_lines(dir_ / "stdout.log"), 1u + 720 + 1);
}

TEST_F(ModesCli, SectionBadInputsAreNamed) {
  init(0);
  auto section = [&](const std::vector<std::string>& args, const std::string& out) {
    Process p(bin("heliflex-section"), args, (dir_ / out).string());
    EXPECT_TRUE(p.wait_for(30));
    return p.exit_code().value_or(-1);
  };
  struct Bad {
    std::vector<std::string> args;
    const char* says;
  };
  const std::vector<Bad> bad = {
      {{"--airfoil", "naca0012-lb", "--mach", "0.6"},
       "--mach: 0.6 is out of range; allowed [0.3, 0.5]"},
      {{"--airfoil", "naca0012-lb", "--mach", "0.3", "--model", "cfd"}, "--model"},
      {{"--airfoil", "naca0012-lb", "--mach", "0.3", "--alpha-mean-deg", "25", "--alpha-amp-deg",
        "10"},
       "|mean| + amplitude must be at most 30 deg"},
      {{"--airfoil", "naca0012-lb", "--mach", "0.3", "--cycles", "0"}, "--cycles"},
      {{"--airfoil", "naca0012-lb", "--mach", "0.3", "--reduced-frequency", "0"},
       "--reduced-frequency"},
      {{"--airfoil", "/nonexistent.c81", "--mach", "0.3"}, "/nonexistent.c81"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string log = "bad" + std::to_string(i) + ".log";
    EXPECT_EQ(section(bad[i].args, log), 2) << bad[i].says;
    EXPECT_NE(read_file(dir_ / log).find(bad[i].says), std::string::npos)
        << bad[i].says << ": " << read_file(dir_ / log);
  }
}

}  // namespace
}  // namespace heliflex::test
