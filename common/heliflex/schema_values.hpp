// Reading one value by its schema key (shared by YamlFields and Schema::check, so the parser and
// the validator refuse a value with the same words). Each throws ConfigError(file, where, ...).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "heliflex/schema.hpp"

namespace heliflex {

// NaN for one of the key's words (SchemaKey::also), e.g. "infinite".
double schema_number(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                     const std::string& where);
long long schema_integer(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                         const std::string& where);
bool schema_boolean(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                    const std::string& where);
std::string schema_text(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                        const std::string& where);
std::string schema_choice(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                          const std::string& where);
// Every key of `map` is a plain name in `known`; else ConfigError at prefix.key listing them.
void schema_known_keys(const YAML::Node& map, const std::vector<std::string>& known,
                       const std::string& file, const std::string& prefix);
std::vector<double> schema_numbers(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                                   const std::string& where);

}  // namespace heliflex
