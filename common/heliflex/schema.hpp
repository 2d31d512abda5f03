// The schema of each configuration file type (scenario, aircraft, blade, stick mapping): every
// key with its type, unit, allowed range or choices, default and meaning. It is the single
// source of the parsers (YamlFields reads ranges and defaults from it), of `--validate`, of
// `--print-schema` (JSON Schema) and of the key tables in deploy/README.md (a unit test fails
// when they differ).
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace heliflex {

enum class KeyType {
  kMap,         // a section: its keys below it
  kList,        // a list of maps: the element's keys below "path[]"
  kNumber,      // a finite number in [lo, hi]
  kInteger,     // an integer in [lo, hi]
  kBoolean,     // true or false
  kText,        // a string
  kChoice,      // one of `choices`
  kNumberList,  // a list of min_items..max_items numbers, each in [lo, hi]
};

struct SchemaKey {
  std::string path;  // dotted; a list's element is "list[]", e.g. "controls.inputs[].start_s"
  KeyType type = KeyType::kText;
  std::string unit;  // as written in the file ("kt", "deg", "m", "kg/m"); empty: none
  double lo = 0, hi = 0;
  std::vector<std::string> choices;  // kChoice; for kNumber the words also allowed
  int min_items = 0, max_items = 0;  // kNumberList
  bool required = false;
  std::optional<double> default_number;     // kNumber, kInteger
  std::optional<bool> default_bool;         // kBoolean
  std::optional<std::string> default_text;  // kText, kChoice
  std::string absent;  // what an absent optional key without a default means ("none", ...)
  std::string description;

  // Builders (chained on the key just added).
  SchemaKey& def(double v) {
    default_number = v;
    return *this;
  }
  SchemaKey& def_bool(bool v) {
    default_bool = v;
    return *this;
  }
  SchemaKey& def_text(std::string v) {
    default_text = std::move(v);
    return *this;
  }
  SchemaKey& req() {
    required = true;
    return *this;
  }
  SchemaKey& when_absent(std::string what) {
    absent = std::move(what);
    return *this;
  }
  SchemaKey& also(std::vector<std::string> words) {
    choices = std::move(words);
    return *this;
  }
  SchemaKey& items(int lo_n, int hi_n) {
    min_items = lo_n;
    max_items = hi_n;
    return *this;
  }

  bool has_default() const { return default_number || default_bool || default_text; }
  // "[-50, 200]", "one of: a, b", ... (the words of error messages and the docs).
  std::string allowed() const;
  std::string default_string() const;  // "" if none
};

class Schema {
 public:
  // `fill` declares the keys (parents before their children).
  Schema(std::string file_type, std::string title, void (*fill)(Schema&))
      : type_(std::move(file_type)), title_(std::move(title)) {
    fill(*this);
  }
  Schema(const Schema&) = delete;
  Schema& operator=(const Schema&) = delete;

  SchemaKey& section(const std::string& path, std::string description);
  SchemaKey& list(const std::string& path, std::string description);
  SchemaKey& number(const std::string& path, double lo, double hi, std::string unit,
                    std::string description);
  SchemaKey& integer(const std::string& path, long long lo, long long hi, std::string description);
  SchemaKey& boolean(const std::string& path, bool fallback, std::string description);
  SchemaKey& text(const std::string& path, std::string description);
  SchemaKey& choice(const std::string& path, std::vector<std::string> choices,
                    std::string description);
  SchemaKey& numbers(const std::string& path, double lo, double hi, std::string unit,
                     std::string description);

  const std::string& file_type() const { return type_; }
  const std::string& title() const { return title_; }
  const std::vector<SchemaKey>& keys() const { return keys_; }
  // The key at a path; list indices ("inputs[3]") are read as "inputs[]". Null if unknown.
  const SchemaKey* find(const std::string& path) const;
  // The key, or std::logic_error (a parser reading a key the schema does not declare is a bug).
  const SchemaKey& at(const std::string& path) const;
  // The names of the keys directly under a section ("" for the top level).
  std::vector<std::string> children(const std::string& section_path) const;

  // Which keys a parser has looked up (present or not), for the test that no key is dead.
  void mark_read(const std::string& normalized_path) const;
  std::set<std::string> read_keys() const;

  nlohmann::json json_schema() const;  // JSON Schema (draft 2020-12)
  std::string markdown() const;        // the key table of deploy/README.md

  // Checks a whole document against the schema: unknown keys, missing required keys, types,
  // ranges and choices, everywhere (also in sections a parser reads only in some cases).
  // Throws ConfigError naming file, key and allowed range.
  void check(const YAML::Node& doc, const std::string& file) const;

  static std::string normalize(const std::string& path);

 private:
  SchemaKey& add(SchemaKey k);
  void check_map(const YAML::Node& n, const std::string& file, const std::string& path) const;
  void check_value(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                   const std::string& where) const;
  nlohmann::json json_of(const std::string& path) const;

  std::string type_, title_;
  std::vector<SchemaKey> keys_;
  std::map<std::string, std::size_t> index_;
  mutable std::mutex read_mutex_;
  mutable std::set<std::string> read_;
};

// The four file types. Each is built once.
const Schema& scenario_schema();
const Schema& aircraft_schema();
const Schema& blade_schema();
const Schema& stick_mapping_schema();
// By name ("scenario", "aircraft", "blade", "stick"); null if none.
const Schema* schema_named(const std::string& name);
std::vector<std::string> schema_names();

// The file type of a YAML document by its top-level keys: "scenario" (system), "aircraft"
// (airframe or rotor), "blade" (stations), "stick" (collective, cyclic, pedals or buttons); ""
// if none fits.
std::string detect_file_type(const YAML::Node& doc);

}  // namespace heliflex
