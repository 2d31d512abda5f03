#include "heliflex/yaml_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "heliflex/errors.hpp"
#include "heliflex/schema_values.hpp"

namespace heliflex {

const SchemaKey& YamlFields::key_of(const std::string& key, KeyType type) const {
  const SchemaKey& k = schema_->at(path(key));
  if (k.type != type)
    throw std::logic_error("the " + schema_->file_type() + " schema's " + k.path +
                           " is not read as declared (a parser bug)");
  return k;
}

void YamlFields::missing(const SchemaKey& k, const std::string& key) const {
  const std::string allowed = k.allowed();
  throw ConfigError(
      file_, path(key),
      allowed.empty() ? "missing (a string is required)" : "missing; allowed " + allowed);
}

bool YamlFields::has(const std::string& key) const {
  if (const SchemaKey* k = schema_->find(path(key))) schema_->mark_read(k->path);
  return node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YamlFields YamlFields::child(const std::string& key) const {
  key_of(key, KeyType::kMap);
  if (!has(key)) throw ConfigError(file_, path(key), "missing (a map is required)");
  if (!node_[key].IsMap()) throw ConfigError(file_, path(key), "must be a map");
  return YamlFields(node_[key], file_, *schema_, path(key));
}

std::optional<YamlFields> YamlFields::optional_child(const std::string& key) const {
  key_of(key, KeyType::kMap);
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<YamlFields> YamlFields::list(const std::string& key) const {
  key_of(key, KeyType::kList);
  if (!has(key)) throw ConfigError(file_, path(key), "missing (a list is required)");
  const YAML::Node seq = node_[key];
  if (!seq.IsSequence()) throw ConfigError(file_, path(key), "must be a list");
  std::vector<YamlFields> out;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string p = path(key) + "[" + std::to_string(i) + "]";
    if (!seq[i].IsMap()) throw ConfigError(file_, p, "must be a map");
    out.emplace_back(seq[i], file_, *schema_, p);
  }
  return out;
}

double YamlFields::number(const std::string& key) const {
  const SchemaKey& k = key_of(key, KeyType::kNumber);
  if (has(key)) return schema_number(k, node_[key], file_, path(key));
  if (!k.default_number) missing(k, key);
  return *k.default_number;
}

long long YamlFields::integer(const std::string& key) const {
  const SchemaKey& k = key_of(key, KeyType::kInteger);
  if (has(key)) return schema_integer(k, node_[key], file_, path(key));
  if (!k.default_number) missing(k, key);
  return static_cast<long long>(*k.default_number);
}

bool YamlFields::boolean(const std::string& key) const {
  const SchemaKey& k = key_of(key, KeyType::kBoolean);
  if (has(key)) return schema_boolean(k, node_[key], file_, path(key));
  if (!k.default_bool) missing(k, key);
  return *k.default_bool;
}

std::string YamlFields::text(const std::string& key) const {
  const SchemaKey& k = key_of(key, KeyType::kText);
  if (has(key)) return schema_text(k, node_[key], file_, path(key));
  if (!k.default_text) missing(k, key);
  return *k.default_text;
}

std::string YamlFields::choice(const std::string& key) const {
  const SchemaKey& k = key_of(key, KeyType::kChoice);
  if (has(key)) return schema_choice(k, node_[key], file_, path(key));
  if (!k.default_text) missing(k, key);
  return *k.default_text;
}

std::vector<double> YamlFields::numbers(const std::string& key) const {
  const SchemaKey& k = key_of(key, KeyType::kNumberList);
  if (!has(key)) missing(k, key);
  return schema_numbers(k, node_[key], file_, path(key));
}

void YamlFields::only_keys() const {
  only_keys(schema_->children(Schema::normalize(prefix_)));
}

void YamlFields::only_keys(const std::vector<std::string>& known) const {
  for (const auto& n : known)
    if (!schema_->find(path(n)))
      throw std::logic_error("the " + schema_->file_type() + " schema has no key " +
                             Schema::normalize(path(n)));
  if (node_.IsMap()) schema_known_keys(node_, known, file_, prefix_);
}

YAML::Node load_yaml_text(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
}

std::string read_config_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "(file)", "cannot be opened for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YAML::Node load_yaml_file(const std::string& file) {
  return load_yaml_text(read_config_file(file), file);
}

}  // namespace heliflex
