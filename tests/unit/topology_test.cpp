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
    case QosClass::kBatch:
      return "batch";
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

// The step inputs (TopicRoute::repair) are the lockstep's data topics whose readers' steps wait
// for them: each has a repair twin of its type, written by its writers and read by its
// consumers among the services, and idl/README.md marks exactly them as read "(best effort)".
TEST(Topology, StepInputsHaveTheirRepairTwinsAndAreReadBestEffort) {
  const std::string readme = read_file("idl/README.md");
  std::map<std::string, std::string> readers_cell;
  const std::regex row("\\n\\| `(heliflex/[A-Za-z/]+)` \\|[^|]*\\|[^|]*\\|([^|]*)\\|");
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), row);
       it != std::sregex_iterator(); ++it)
    readers_cell[(*it)[1]] = (*it)[2];
  int inputs = 0;
  for (const auto& r : kTopology) {
    const bool best_effort = readers_cell[r.topic].find("(best effort)") != std::string::npos;
    EXPECT_EQ(best_effort, r.repair != nullptr) << r.topic;
    if (!r.repair) continue;
    ++inputs;
    EXPECT_EQ(r.qos, QosClass::kData) << r.topic;
    const TopicRoute* twin = nullptr;
    for (const auto& t : kTopology)
      if (std::string(t.topic) == r.repair) twin = &t;
    ASSERT_NE(twin, nullptr) << r.repair;
    EXPECT_STREQ(twin->type, r.type);
    EXPECT_EQ(twin->qos, QosClass::kRepair);
    EXPECT_EQ(twin->writers, r.writers) << r.repair;
    EXPECT_EQ(twin->readers, r.readers & party::kServices) << r.repair;
    EXPECT_EQ(repair_of(r.topic), r.repair);
  }
  EXPECT_EQ(inputs, 3);  // ControlInputs, AirframeState, RotorLoads
  EXPECT_EQ(repair_of(topic::kRotorState), nullptr);
}

// The matches an endpoint waits for before the run starts follow from the table and the run's
// shape (docs/DESIGN.md's process table: who reads whom).
TEST(Topology, RequiredMatchesFollowTheTableAndTheRunsShape) {
  const RunShape plain;
  RunShape scas;
  scas.scas = true;
  RunShape trim;
  trim.trim = true;
  RunShape watched;
  watched.monitors = 2;
  const auto w = Side::kWriter;
  const auto r = Side::kReader;
  // The step inputs: their consumers; the monitors the run waits for are counted on the
  // recording batches only (they record from them), not on the per-step topics.
  EXPECT_EQ(required_matches(topic::kControlInputs, party::kControls, w, plain), 2);
  EXPECT_EQ(required_matches(topic::kControlInputs, party::kControls, w, watched), 2);
  EXPECT_EQ(required_matches("heliflex/batch/ControlInputs", party::kControls, w, plain), 0);
  EXPECT_EQ(required_matches("heliflex/batch/ControlInputs", party::kControls, w, watched), 2);
  EXPECT_EQ(required_matches("heliflex/batch/RotorState", party::kRotor, w, watched), 2);
  EXPECT_EQ(required_matches("heliflex/batch/AirframeState", party::kMonitor, r, plain), 1);
  EXPECT_EQ(required_matches("heliflex/batch/AirframeState", party::kRotor, r, plain), 0);
  EXPECT_EQ(required_matches(topic::kRepairControlInputs, party::kControls, w, watched), 2);
  EXPECT_EQ(required_matches(topic::kAirframeState, party::kAirframe, w, plain), 2);
  EXPECT_EQ(required_matches(topic::kAirframeState, party::kAirframe, w, scas), 3);
  EXPECT_EQ(required_matches(topic::kRepairAirframeState, party::kAirframe, w, plain), 1);
  EXPECT_EQ(required_matches(topic::kRepairAirframeState, party::kAirframe, w, scas), 2);
  EXPECT_EQ(required_matches(topic::kRotorLoads, party::kRotor, w, watched), 1);
  EXPECT_EQ(required_matches(topic::kRotorState, party::kRotor, w, plain), 0);
  EXPECT_EQ(required_matches(topic::kRotorState, party::kRotor, w, watched), 0);
  EXPECT_EQ(required_matches(topic::kAirframeState, party::kRotor, r, plain), 1);
  // The controls read the airframe state only with SCAS.
  EXPECT_EQ(required_matches(topic::kAirframeState, party::kControls, r, plain), 0);
  EXPECT_EQ(required_matches(topic::kAirframeState, party::kControls, r, scas), 1);
  // Re-requests: rotor and airframe write them (and the controls with SCAS), all three read.
  EXPECT_EQ(required_matches(topic::kStepInputRequest, party::kRotor, r, plain), 2);
  EXPECT_EQ(required_matches(topic::kStepInputRequest, party::kRotor, r, scas), 3);
  EXPECT_EQ(required_matches(topic::kStepInputRequest, party::kAirframe, w, plain), 3);
  // The trim's topics only when the run trims; the airframe's reader and writer of the
  // evaluations match each other as well as the rotor and the supervisor.
  EXPECT_EQ(required_matches(topic::kTrimEvaluation, party::kRotor, w, plain), 0);
  EXPECT_EQ(required_matches(topic::kTrimEvaluation, party::kRotor, w, trim), 2);
  EXPECT_EQ(required_matches(topic::kTrimEvaluation, party::kAirframe, w, trim), 2);
  EXPECT_EQ(required_matches(topic::kTrimEvaluation, party::kAirframe, r, trim), 2);
  EXPECT_EQ(required_matches(topic::kTrimEvaluation, party::kSupervisor, r, trim), 2);
  EXPECT_EQ(required_matches(topic::kTrimPoint, party::kSupervisor, w, trim), 2);
  EXPECT_EQ(required_matches(topic::kTrimResult, party::kSupervisor, w, trim), 3);
  EXPECT_EQ(required_matches(topic::kTrimPoint, party::kControls, r, trim), 0);
  // The supervisor's grants and the checkpoint parts.
  EXPECT_EQ(required_matches(topic::kStepGrant, party::kSupervisor, w, watched), 3);
  EXPECT_EQ(required_matches(topic::kStepGrant, party::kRotor, r, plain), 1);
  RunShape resumed;
  resumed.resume = resumed.model_state = true;
  EXPECT_EQ(required_matches(topic::kResumeState, party::kSupervisor, w, resumed), 3);
  EXPECT_EQ(required_matches(topic::kResumeState, party::kSupervisor, w, plain), 0);
  EXPECT_EQ(required_matches(topic::kModelState, party::kRotor, w, resumed), 1);
  // A pilot is never waited for; the monitors' readers wait for the topic's writer.
  RunShape live;
  live.live = true;
  EXPECT_EQ(required_matches(topic::kPilotInput, party::kControls, r, live), 0);
  EXPECT_EQ(required_matches(topic::kPilotInput, party::kPilot, w, live), 1);
  EXPECT_EQ(required_matches("heliflex/batch/BladeLoads", party::kMonitor, r, plain), 1);
  static_assert(required_matches(topic::kControlInputs, party::kControls, Side::kWriter, {}) == 2);
  EXPECT_EQ(endpoint_label(topic::kRepairRotorLoads, w), "repair RotorLoads writer");
  EXPECT_EQ(endpoint_label(topic::kResumeState, r), "ResumeState reader");
}

}  // namespace
}  // namespace heliflex::dds
