// The topic table (heliflex/dds/topology.hpp) is the one list of who writes and reads what:
// deploy/security/make-certs.sh grants each identity exactly its topics, and idl/README.md's
// topic table has the same topics, types and QoS classes. A change to one that is not made to
// the others fails here.
#include "heliflex/dds/topology.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace heliflex::dds {
namespace {

std::string read_file(const std::string& rel) {
  std::ifstream in(std::string(HELIFLEX_SOURCE_DIR) + "/" + rel);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::set<std::string> out;
  for (std::string w; in >> w;) out.insert("heliflex/" + w);
  return out;
}

// The topics the table gives `bit` to write (or to read).
std::set<std::string> from_table(unsigned bit, bool write) {
  std::set<std::string> out;
  for (const auto& r : kTopology)
    if ((write ? r.writers : r.readers) & bit) out.insert(r.topic);
  return out;
}

const char* qos_name(QosClass q) {
  switch (q) {
    case QosClass::kState:
      return "state";
    case QosClass::kGrant:
      return "grant";
    case QosClass::kData:
      return "data";
    case QosClass::kTrim:
      return "trim";
    case QosClass::kRepair:
      return "repair";
    case QosClass::kPilot:
      return "pilot";
  }
  return "?";
}

TEST(Topology, MakeCertsGrantsEachIdentityExactlyItsTopics) {
  std::string script = read_file("deploy/security/make-certs.sh");
  ASSERT_FALSE(script.empty());
  script = std::regex_replace(script, std::regex("\\\\\n\\s*"), " ");  // continued lines
  std::smatch m;
  ASSERT_TRUE(std::regex_search(script, m, std::regex("readable_all=\"([^\"]*)\"")));
  const std::string readable_all = m[1];
  // permissions NAME "WRITES" "READS" (the monitors': "$m" ... "$readable_all").
  std::map<std::string, std::pair<std::set<std::string>, std::set<std::string>>> granted;
  const std::regex line("\\n\\s*permissions +(\"\\$m\"|[a-z]+) +\"([^\"]*)\" +\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), line);
       it != std::sregex_iterator(); ++it) {
    std::string who = (*it)[1];
    if (who == "\"$m\"") who = "monitor";
    const std::string reads = (*it)[3] == "$readable_all" ? readable_all : std::string((*it)[3]);
    granted[who] = {words((*it)[2]), words(reads)};
  }
  for (const auto& p : party::kAll) {
    ASSERT_TRUE(granted.count(p.name)) << "make-certs.sh has no permissions for " << p.name;
    EXPECT_EQ(granted[p.name].first, from_table(p.bit, true)) << p.name << " writes";
    EXPECT_EQ(granted[p.name].second, from_table(p.bit, false)) << p.name << " reads";
  }
}

TEST(Topology, IdlReadmeTableHasEveryTopicWithItsTypeAndQos) {
  const std::string readme = read_file("idl/README.md");
  ASSERT_FALSE(readme.empty());
  // | `heliflex/X` | Type (notes) | writer | readers | qos |
  std::map<std::string, std::pair<std::string, std::string>> rows;
  const std::regex row(
      "\\n\\| `(heliflex/[A-Za-z/]+)` \\| ([A-Za-z]+)[^|]*\\|[^|]*\\|[^|]*\\| ([a-z]+) \\|");
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), row);
       it != std::sregex_iterator(); ++it)
    rows[(*it)[1]] = {(*it)[2], (*it)[3]};
  std::set<std::string> table;
  for (const auto& r : kTopology) {
    table.insert(r.topic);
    ASSERT_TRUE(rows.count(r.topic)) << r.topic << " is not in idl/README.md's topic table";
    EXPECT_EQ(rows[r.topic].first, r.type) << r.topic;
    EXPECT_EQ(rows[r.topic].second, qos_name(r.qos)) << r.topic;
  }
  for (const auto& [topic, _] : rows)
    EXPECT_TRUE(table.count(topic)) << topic << " is in idl/README.md but not in topology.hpp";
}

}  // namespace
}  // namespace heliflex::dds
