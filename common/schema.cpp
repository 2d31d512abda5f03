#include "heliflex/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "heliflex/errors.hpp"
#include "heliflex/schema_values.hpp"

namespace heliflex {
namespace {

// Shortest text that reads back as the same double ("0.5", "1e+09" -> "1e9").
std::string number_text(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e6) return fmt::format("{}", static_cast<long long>(v));
  std::string s = fmt::format("{}", v);
  if (v == std::floor(v)) s = fmt::format("{:g}", v);
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    const bool neg = !ex.empty() && ex[0] == '-';
    if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) ex.erase(0, 1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    s = mant + "e" + (neg ? "-" : "") + ex;
  }
  return s;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : sep) + x;
  return out;
}

const char* type_name(KeyType t) {
  switch (t) {
    case KeyType::kMap:
      return "section";
    case KeyType::kList:
      return "list of maps";
    case KeyType::kNumber:
      return "number";
    case KeyType::kInteger:
      return "integer";
    case KeyType::kBoolean:
      return "boolean";
    case KeyType::kText:
      return "string";
    case KeyType::kChoice:
      return "choice";
    case KeyType::kNumberList:
      return "list of numbers";
  }
  return "?";
}

std::string parent_of(const std::string& path) {
  const auto dot = path.rfind('.');
  std::string p = dot == std::string::npos ? "" : path.substr(0, dot);
  return p;
}

std::string leaf_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// A list element's keys sit under "list[]"; the list itself is "list".
std::string element_path(const std::string& list_path) {
  return list_path + "[]";
}

}  // namespace

// ---- values (shared by YamlFields and Schema::check, so both refuse with the same words) ----

std::string SchemaKey::allowed() const {
  switch (type) {
    case KeyType::kNumber:
    case KeyType::kInteger:
    case KeyType::kNumberList: {
      std::string r = fmt::format("[{}, {}]", number_text(lo), number_text(hi));
      if (type == KeyType::kNumberList)
        r = fmt::format("{} to {} numbers in {}", min_items, max_items, r);
      if (type == KeyType::kNumber && !choices.empty()) r += " or " + join(choices, ", ");
      return r;
    }
    case KeyType::kChoice:
      return join(choices, ", ");
    case KeyType::kBoolean:
      return "true, false";
    default:
      return "";
  }
}

std::string SchemaKey::default_string() const {
  if (default_number) return number_text(*default_number);
  if (default_bool) return *default_bool ? "true" : "false";
  if (default_text) return *default_text;
  return "";
}

double schema_number(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                     const std::string& where) {
  if (!v.IsScalar()) throw ConfigError(file, where, "must be a number in " + k.allowed());
  double x = 0.0;
  try {
    x = v.as<double>();
  } catch (const YAML::Exception&) {
    for (const auto& w : k.choices)
      if (v.Scalar() == w) return std::numeric_limits<double>::quiet_NaN();
    throw ConfigError(file, where, "'" + v.Scalar() + "' is not a number; allowed " + k.allowed());
  }
  if (!std::isfinite(x) || x < k.lo || x > k.hi)
    throw ConfigError(file, where,
                      "value " + v.Scalar() + " is out of range; allowed " + k.allowed());
  return x;
}

long long schema_integer(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                         const std::string& where) {
  long long x = 0;
  try {
    if (!v.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    x = v.as<long long>();
  } catch (const YAML::Exception&) {
    throw ConfigError(file, where,
                      "'" + (v.IsScalar() ? v.Scalar() : std::string("?")) +
                          "' is not an integer; allowed " + k.allowed());
  }
  if (static_cast<double>(x) < k.lo || static_cast<double>(x) > k.hi)
    throw ConfigError(file, where,
                      "value " + std::to_string(x) + " is out of range; allowed " + k.allowed());
  return x;
}

bool schema_boolean(const SchemaKey&, const YAML::Node& v, const std::string& file,
                    const std::string& where) {
  try {
    if (!v.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    return v.as<bool>();
  } catch (const YAML::Exception&) {
    throw ConfigError(file, where, "must be true or false");
  }
}

std::string schema_text(const SchemaKey&, const YAML::Node& v, const std::string& file,
                        const std::string& where) {
  if (!v.IsScalar()) throw ConfigError(file, where, "must be a string");
  return v.Scalar();
}

std::string schema_choice(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                          const std::string& where) {
  const std::string s = schema_text(k, v, file, where);
  for (const auto& a : k.choices)
    if (a == s) return s;
  throw ConfigError(file, where, "'" + s + "' is not allowed; one of: " + join(k.choices, ", "));
}

std::vector<double> schema_numbers(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                                   const std::string& where) {
  if (!v.IsSequence() || static_cast<int>(v.size()) < k.min_items ||
      static_cast<int>(v.size()) > k.max_items)
    throw ConfigError(file, where, "must be a list of " + k.allowed());
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    SchemaKey element = k;
    element.type = KeyType::kNumber;
    element.choices.clear();
    out.push_back(schema_number(element, v[i], file, where + "[" + std::to_string(i) + "]"));
  }
  return out;
}

void schema_known_keys(const YAML::Node& map, const std::vector<std::string>& known,
                       const std::string& file, const std::string& prefix) {
  auto path = [&prefix](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  for (const auto& kv : map) {
    // A key that is not a plain scalar ("? [a, b]: ..." or "? {a: 1}: ...") names nothing.
    if (!kv.first.IsScalar())
      throw ConfigError(file,
                        path("(key at line " + std::to_string(kv.first.Mark().line + 1) + ")"),
                        "keys must be plain names");
    if (std::find(known.begin(), known.end(), kv.first.Scalar()) == known.end())
      throw ConfigError(file, path(kv.first.Scalar()),
                        "unknown key; known keys here: " + join(known, ", "));
  }
}

// ---- the schema ----

std::string Schema::normalize(const std::string& path) {
  std::string out;
  out.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

SchemaKey& Schema::add(SchemaKey k) {
  const std::string parent = parent_of(k.path);
  if (!parent.empty()) {
    const std::string p =
        parent.size() > 2 && parent.ends_with("[]") ? parent.substr(0, parent.size() - 2) : parent;
    if (!find(p)) throw std::logic_error("schema " + type_ + ": " + k.path + " has no parent " + p);
  }
  if (index_.count(k.path)) throw std::logic_error("schema " + type_ + ": " + k.path + " twice");
  index_[k.path] = keys_.size();
  keys_.push_back(std::move(k));
  return keys_.back();
}

namespace {
SchemaKey make_key(const std::string& path, KeyType type, std::string description) {
  SchemaKey k;
  k.path = path;
  k.type = type;
  k.description = std::move(description);
  return k;
}
}  // namespace

SchemaKey& Schema::section(const std::string& path, std::string description) {
  return add(make_key(path, KeyType::kMap, std::move(description)));
}
SchemaKey& Schema::list(const std::string& path, std::string description) {
  return add(make_key(path, KeyType::kList, std::move(description)));
}
SchemaKey& Schema::number(const std::string& path, double lo, double hi, std::string unit,
                          std::string description) {
  SchemaKey k = make_key(path, KeyType::kNumber, std::move(description));
  k.unit = std::move(unit);
  k.lo = lo;
  k.hi = hi;
  return add(std::move(k));
}
SchemaKey& Schema::integer(const std::string& path, long long lo, long long hi,
                           std::string description) {
  SchemaKey k = make_key(path, KeyType::kInteger, std::move(description));
  k.lo = static_cast<double>(lo);
  k.hi = static_cast<double>(hi);
  return add(std::move(k));
}
SchemaKey& Schema::boolean(const std::string& path, bool fallback, std::string description) {
  SchemaKey k = make_key(path, KeyType::kBoolean, std::move(description));
  k.default_bool = fallback;
  return add(std::move(k));
}
SchemaKey& Schema::text(const std::string& path, std::string description) {
  return add(make_key(path, KeyType::kText, std::move(description)));
}
SchemaKey& Schema::choice(const std::string& path, std::vector<std::string> choices,
                          std::string description) {
  SchemaKey k = make_key(path, KeyType::kChoice, std::move(description));
  k.choices = std::move(choices);
  return add(std::move(k));
}
SchemaKey& Schema::numbers(const std::string& path, double lo, double hi, std::string unit,
                           std::string description) {
  SchemaKey k = make_key(path, KeyType::kNumberList, std::move(description));
  k.unit = std::move(unit);
  k.lo = lo;
  k.hi = hi;
  return add(std::move(k));
}

const SchemaKey* Schema::find(const std::string& path) const {
  const auto it = index_.find(normalize(path));
  return it == index_.end() ? nullptr : &keys_[it->second];
}

const SchemaKey& Schema::at(const std::string& path) const {
  const SchemaKey* k = find(path);
  if (!k)
    throw std::logic_error("the " + type_ + " schema has no key " + normalize(path) +
                           " (a parser reads a key the schema does not declare)");
  mark_read(k->path);
  return *k;
}

std::vector<std::string> Schema::children(const std::string& section_path) const {
  std::vector<std::string> out;
  for (const auto& k : keys_)
    if (parent_of(k.path) == section_path) out.push_back(leaf_of(k.path));
  return out;
}

void Schema::mark_read(const std::string& normalized_path) const {
  const std::lock_guard lock(read_mutex_);
  read_.insert(normalized_path);
}

std::set<std::string> Schema::read_keys() const {
  const std::lock_guard lock(read_mutex_);
  return read_;
}

// ---- checking a whole document ----

void Schema::check(const YAML::Node& doc, const std::string& file) const {
  if (!doc.IsMap()) throw ConfigError(file, "(document)", "must be a YAML map");
  check_map(doc, file, "");
}

void Schema::check_map(const YAML::Node& n, const std::string& file,
                       const std::string& path) const {
  const std::string schema_path = normalize(path);
  const std::vector<std::string> known = children(schema_path);
  auto child_path = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  schema_known_keys(n, known, file, path);
  for (const auto& kv : n) {
    if (kv.second.IsNull()) continue;  // "key:" with no value is an absent key
    const std::string k = kv.first.Scalar();
    check_value(*find(child_path(k)), kv.second, file, child_path(k));
  }
  for (const auto& name : known) {
    const SchemaKey& key = *find(child_path(name));
    if (key.required && (!n[name] || n[name].IsNull()))
      throw ConfigError(file, child_path(name),
                        fmt::format("missing (a {} is required{})", type_name(key.type),
                                    key.allowed().empty() ? "" : ": " + key.allowed()));
  }
}

void Schema::check_value(const SchemaKey& k, const YAML::Node& v, const std::string& file,
                         const std::string& where) const {
  switch (k.type) {
    case KeyType::kMap:
      if (!v.IsMap()) throw ConfigError(file, where, "must be a map");
      check_map(v, file, where);
      return;
    case KeyType::kList:
      if (!v.IsSequence()) throw ConfigError(file, where, "must be a list");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string e = where + "[" + std::to_string(i) + "]";
        if (!v[i].IsMap()) throw ConfigError(file, e, "must be a map");
        check_map(v[i], file, e);
      }
      return;
    case KeyType::kNumber:
      schema_number(k, v, file, where);
      return;
    case KeyType::kInteger:
      schema_integer(k, v, file, where);
      return;
    case KeyType::kBoolean:
      schema_boolean(k, v, file, where);
      return;
    case KeyType::kText:
      schema_text(k, v, file, where);
      return;
    case KeyType::kChoice:
      schema_choice(k, v, file, where);
      return;
    case KeyType::kNumberList:
      schema_numbers(k, v, file, where);
      return;
  }
}

// ---- JSON Schema and the docs' table ----

nlohmann::json Schema::json_of(const std::string& path) const {
  using nlohmann::json;
  const SchemaKey* k = path.empty() ? nullptr : find(path);
  auto object_of = [this](const std::string& p) {
    json o = {{"type", "object"}, {"additionalProperties", false}};
    json props = json::object();
    json required = json::array();
    for (const auto& name : children(p)) {
      const std::string cp = p.empty() ? name : p + "." + name;
      props[name] = json_of(cp);
      if (find(cp)->required) required.push_back(name);
    }
    o["properties"] = props;
    if (!required.empty()) o["required"] = required;
    return o;
  };
  if (!k) return object_of("");
  json j;
  switch (k->type) {
    case KeyType::kMap:
      j = object_of(k->path);
      break;
    case KeyType::kList:
      j = {{"type", "array"}, {"items", object_of(element_path(k->path))}};
      break;
    case KeyType::kNumber:
      j = {{"type", "number"}, {"minimum", k->lo}, {"maximum", k->hi}};
      if (!k->choices.empty()) j = {{"oneOf", {j, {{"enum", k->choices}}}}};
      break;
    case KeyType::kInteger:
      j = {{"type", "integer"}, {"minimum", k->lo}, {"maximum", k->hi}};
      break;
    case KeyType::kBoolean:
      j = {{"type", "boolean"}};
      break;
    case KeyType::kText:
      j = {{"type", "string"}};
      break;
    case KeyType::kChoice: {
      // YAML reads "inflow_states: 62" as a number once converted to JSON: allow both forms.
      json e = json::array();
      for (const auto& c : k->choices) {
        e.push_back(c);
        char* end = nullptr;
        const long long n = std::strtoll(c.c_str(), &end, 10);
        if (!c.empty() && *end == '\0') e.push_back(n);
      }
      j = {{"enum", e}};
      break;
    }
    case KeyType::kNumberList:
      j = {{"type", "array"},
           {"minItems", k->min_items},
           {"maxItems", k->max_items},
           {"items", {{"type", "number"}, {"minimum", k->lo}, {"maximum", k->hi}}}};
      break;
  }
  std::string d = k->description;
  if (!k->unit.empty()) d += " [" + k->unit + "]";
  j["description"] = d;
  if (k->default_number) j["default"] = *k->default_number;
  if (k->default_bool) j["default"] = *k->default_bool;
  if (k->default_text) j["default"] = *k->default_text;
  return j;
}

nlohmann::json Schema::json_schema() const {
  nlohmann::json j = json_of("");
  j["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  j["title"] = title_;
  return j;
}

std::string Schema::markdown() const {
  std::ostringstream s;
  s << "| key | type | unit | allowed | default | meaning |\n";
  s << "|---|---|---|---|---|---|\n";
  for (const auto& k : keys_) {
    std::string dflt = k.default_string();
    if (dflt.empty()) dflt = k.required ? "required" : (k.absent.empty() ? "—" : k.absent);
    s << "| `" << k.path << "` | " << type_name(k.type) << " | " << k.unit << " | " << k.allowed()
      << " | " << dflt << " | " << k.description << " |\n";
  }
  return s.str();
}

// ---- the registry ----

const Schema* schema_named(const std::string& name) {
  if (name == "scenario") return &scenario_schema();
  if (name == "aircraft") return &aircraft_schema();
  if (name == "blade") return &blade_schema();
  if (name == "stick") return &stick_mapping_schema();
  return nullptr;
}

std::vector<std::string> schema_names() {
  return {"scenario", "aircraft", "blade", "stick"};
}

std::string detect_file_type(const YAML::Node& doc) {
  if (!doc.IsMap()) return "";
  if (doc["system"]) return "scenario";
  if (doc["airframe"] || doc["rotor"]) return "aircraft";
  if (doc["stations"]) return "blade";
  for (const char* k : {"collective", "longitudinal", "lateral", "pedals", "buttons"})
    if (doc[k]) return "stick";
  return "";
}

}  // namespace heliflex
