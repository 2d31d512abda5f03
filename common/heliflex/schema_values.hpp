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
std::vector<double> schema_numbers(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                                   const std::string& where);

}  // namespace heliflex
