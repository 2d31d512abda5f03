// Validated access to YAML fields by their schema (heliflex/schema.hpp): every accessor names the
// file, the dotted key and the allowed range in its error, and refuses non-finite numbers.
// Nothing is clamped silently.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "heliflex/schema.hpp"

namespace heliflex {

class YamlFields {
 public:
  // `schema` gives every key's type, range and default (heliflex/schema.hpp); `prefix` is the
  // dotted path of `node` in the file.
  YamlFields(YAML::Node node, std::string file, const Schema& schema, std::string prefix = "")
      : node_(std::move(node)),
        file_(std::move(file)),
        schema_(&schema),
        prefix_(std::move(prefix)) {}

  bool has(const std::string& key) const;
  YamlFields child(const std::string& key) const;  // required map
  std::optional<YamlFields> optional_child(const std::string& key) const;
  std::vector<YamlFields> list(const std::string& key) const;  // required sequence of maps

  // Each reads the schema's range, choices and default for the key. Absent: the default; with
  // none, a ConfigError "missing" naming what is allowed.
  double number(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string text(const std::string& key) const;
  std::string choice(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;
  // Rejects keys the schema does not have here (typos are errors, not silently ignored); the
  // second form allows only `subset` of them (the keys of one case, e.g. one trim type).
  void only_keys() const;
  void only_keys(const std::vector<std::string>& subset) const;

  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  const YAML::Node& node() const { return node_; }
  const Schema& schema() const { return *schema_; }

 private:
  const SchemaKey& key_of(const std::string& key, KeyType type) const;
  [[noreturn]] void missing(const SchemaKey& k, const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  const Schema* schema_;
  std::string prefix_;
};

// The whole text of a configuration file; ConfigError if it cannot be read.
std::string read_config_file(const std::string& file);
// Loads a YAML file; a missing file or a syntax error becomes a ConfigError naming the line.
YAML::Node load_yaml_file(const std::string& file);
YAML::Node load_yaml_text(const std::string& text, const std::string& name);

}  // namespace heliflex
