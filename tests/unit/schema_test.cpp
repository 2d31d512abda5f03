// The configuration schemas (common/heliflex/schema.hpp): the single source of the parsers, of
// --validate, of --print-schema and of deploy/README.md's key tables.
#include "heliflex/schema.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "heliflex/bo105_system.hpp"
#include "heliflex/config_check.hpp"
#include "heliflex/data_dir.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/models.hpp"
#include "heliflex/yaml_fields.hpp"

namespace heliflex {
namespace {

const std::string kSrc = HELIFLEX_SOURCE_DIR;

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> deploy_files(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(kSrc + "/deploy/" + dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The key tables of deploy/README.md are the schemas' own (between "<!-- schema: TYPE -->" and
// "<!-- end schema -->"). When this fails, paste the expected table it prints.
TEST(SchemaDocs, KeyTablesInDeployReadmeAreTheSchemas) {
  const std::string readme = read_text(kSrc + "/deploy/README.md");
  for (const auto& name : schema_names()) {
    const std::string begin = "<!-- schema: " + name + " -->\n", end = "<!-- end schema -->";
    const auto b = readme.find(begin);
    ASSERT_NE(b, std::string::npos) << "deploy/README.md has no " << begin;
    const auto e = readme.find(end, b);
    ASSERT_NE(e, std::string::npos) << name;
    const std::string table = readme.substr(b + begin.size(), e - b - begin.size());
    EXPECT_EQ(table, schema_named(name)->markdown())
        << "deploy/README.md's " << name << " table differs from the schema; it should be:\n"
        << schema_named(name)->markdown();
  }
}

// Every shipped file is valid, by its schema and as a run reads it.
TEST(Schema, EveryDeployFileValidates) {
  for (const auto& dir : {"scenarios", "aircraft", "sticks"})
    for (const auto& f : deploy_files(dir)) {
      EXPECT_NO_THROW({
        const ConfigCheck c = validate_config_file(f);
        EXPECT_EQ(c.type, std::string(dir) == "scenarios" ? "scenario"
                          : std::string(dir) == "sticks"  ? "stick"
                          : f.ends_with("blade.yaml")     ? "blade"
                                                          : "aircraft")
            << f;
      }) << f;
    }
}

// No key of a schema is dead: parsing the shipped files (and the cases they do not use) looks
// up every key, so a key in the docs is a key a parser reads. Free text is for people only.
TEST(Schema, EveryKeyIsReadByAParser) {
  for (const auto& f : deploy_files("scenarios")) {
    const Scenario s = load_scenario_file(f);
    make_rotor_model(s);
    make_airframe_model(s);
    if (s.controls_source != ControlSource::kReplay) make_controls_model(s);
  }
  const char* cases[] = {
      "system: bo105\naircraft: bo105.yaml\nrun: {dt_s: 0.002, duration_s: 0.01, pacing: factor, "
      "real_time_factor: 2, max_lag_s: 1, require_monitors: 1}\n"
      "deadlines: {discovery_s: 5, configure_s: 5, step_s: 1, liveliness_s: 1, "
      "trim_evaluation_s: 60}\n"
      "fidelity: {inflow_states: custom, inflow_harmonics: 2, inflow_radial_power: 3, "
      "blade_load_stations: [0.5]}\n"
      "flight: {air_density_kg_m3: 1.1, origin: {latitude_deg: 10}}\n"
      "controls: {source: replay, replay_file: x.csv}\n",
      "system: verification_two_mass\nrun: {dt_s: 0.01, duration_s: 0.1}\n"
      "verification: {mass1_kg: 1, mass2_kg: 1, stiffness_n_m: 1}\n"
      "controls: {inputs: [{control: aux0, shape: step, start_s: 0, amplitude: 1}]}\n"};
  for (const char* text : cases) {
    const Scenario s = parse_scenario(text, "case.yaml");
    if (s.system == "bo105") {
      rotor_fidelity(s);
      flight_atmosphere(s);
    } else {
      make_rotor_model(s);
      make_controls_model(s);
    }
  }
  YamlFields(load_yaml_text("{pitch_control_stiffness: 1e5}", "b.yaml"), "b.yaml", blade_schema())
      .has("pitch_control_stiffness");
  // (The stick mapping's: StickMapping.EveryKeyIsRead in pilot_tests, which links the stick.)
  for (const Schema* schema : {&scenario_schema(), &aircraft_schema(), &blade_schema()}) {
    const std::set<std::string> read = schema->read_keys();
    for (const auto& k : schema->keys()) {
      if (k.path == "name" || k.path == "description" || k.path == "provenance") continue;
      EXPECT_TRUE(read.count(k.path))
          << schema->file_type() << " key " << k.path << " is never read by a parser";
    }
  }
}

std::string check_error(const Schema& schema, const std::string& yaml) {
  try {
    schema.check(load_yaml_text(yaml, "f.yaml"), "f.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The whole-document check refuses in the parser's words, also in sections a run would not
// read (here the trim of a run with no trim type).
TEST(Schema, CheckNamesFileKeyAndAllowedRange) {
  const Schema& s = scenario_schema();
  EXPECT_EQ(check_error(s, "system: bo105\nrun: {dt_s: 0.01, duration_s: 1}\n"), "");
  EXPECT_EQ(check_error(s, "run: {dt_s: 0.01, duration_s: 1}\n"),
            "f.yaml: system: missing (a choice is required: verification_two_mass, bo105)");
  EXPECT_EQ(
      check_error(s, "system: bo105\nrun: {dt_s: 0.01, duration_s: 1}\nflight: {speed_kt: 300}\n"),
      "f.yaml: flight.speed_kt: value 300 is out of range; allowed [-50, 200]");
  EXPECT_EQ(
      check_error(s, "system: bo105\nrun: {dt_s: 0.01, duration_s: 1}\ntrim: {advance_ratio: 2}\n"),
      "f.yaml: trim.advance_ratio: value 2 is out of range; allowed [0, 0.5]");
  EXPECT_EQ(
      check_error(s, "system: bo105\nrun: {dt_s: 0.01, duration_s: 1}\nflite: {}\n").substr(0, 36),
      "f.yaml: flite: unknown key; known ke");
  EXPECT_EQ(check_error(s,
                        "system: bo105\nrun: {dt_s: 0.01, duration_s: 1}\n"
                        "controls: {inputs: [{control: theta0, shape: step, start_s: x}]}\n"),
            "f.yaml: controls.inputs[0].start_s: 'x' is not a number; allowed [0, 100000]");
  EXPECT_EQ(check_error(aircraft_schema(), "airframe: {mass_kg: 2000}\n").substr(0, 43),
            "f.yaml: airframe.inertia_kg_m2: missing (a ");
  EXPECT_EQ(check_error(blade_schema(),
                        "radius: 5\nroot_offset: 0.1\nhub: hinged\n"
                        "pitch_control_stiffness: soft\nstations: []\n"),
            "f.yaml: pitch_control_stiffness: 'soft' is not a number; allowed [1, 1e12] or "
            "infinite");
}

// --print-schema's JSON Schema has every key where its path says, with its range.
TEST(Schema, JsonSchemaHasEveryKey) {
  for (const auto& name : schema_names()) {
    const Schema& s = *schema_named(name);
    const nlohmann::json j = s.json_schema();
    EXPECT_EQ(j["$schema"], "https://json-schema.org/draft/2020-12/schema");
    for (const auto& k : s.keys()) {
      const nlohmann::json* at = &j;
      std::string rest = k.path;
      while (!rest.empty()) {
        const auto dot = rest.find('.');
        std::string part = rest.substr(0, dot);
        rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
        const bool element = part.ends_with("[]");
        if (element) part.resize(part.size() - 2);
        ASSERT_TRUE((*at)["properties"].contains(part)) << name << " " << k.path;
        at = &(*at)["properties"][part];
        if (element) at = &(*at)["items"];
      }
      if (k.type == KeyType::kNumber && k.choices.empty()) {
        EXPECT_EQ((*at)["minimum"].get<double>(), k.lo) << k.path;
        EXPECT_EQ((*at)["maximum"].get<double>(), k.hi) << k.path;
      }
    }
  }
}

}  // namespace
}  // namespace heliflex

namespace heliflex {
namespace {

// The data folder: share/heliflex beside the library (build/share/heliflex in a build tree),
// or HELIFLEX_DATA_DIR; a scenario's aircraft is looked for as given, then in its aircraft/.
TEST(DataDir, InstalledTreeOrHeliflexDataDir) {
  const auto root = data_root();
  EXPECT_TRUE(std::filesystem::exists(root / "aircraft" / "bo105.yaml")) << root;
  EXPECT_TRUE(std::filesystem::exists(root / "sticks" / "default.yaml")) << root;
  EXPECT_TRUE(std::filesystem::exists(root / "idl" / "heliflex.idl")) << root;
  const Scenario s = parse_scenario(
      "system: bo105\naircraft: mine.yaml\nrun: {dt_s: 0.01, duration_s: 0.1}\n", "s.yaml");
  try {
    aircraft_file(s);
    ADD_FAILURE() << "mine.yaml found";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'mine.yaml' not found (looked as given and in " +
                                         (root / "aircraft").string()),
              std::string::npos)
        << e.what();
  }
  const auto dir = std::filesystem::temp_directory_path() / "heliflex-data-dir-test";
  std::filesystem::create_directories(dir / "aircraft");
  std::ofstream(dir / "aircraft" / "mine.yaml") << "airframe: {}\n";
  ::setenv("HELIFLEX_DATA_DIR", dir.c_str(), 1);
  EXPECT_EQ(data_root(), dir);
  EXPECT_EQ(aircraft_file(s), (dir / "aircraft" / "mine.yaml").string());
  ::unsetenv("HELIFLEX_DATA_DIR");
  EXPECT_EQ(data_root(), root);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace heliflex
