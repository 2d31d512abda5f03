// The public topics (idl/README.md "Topics and QoS"): their names, QoS classes, and who writes
// and reads each, in one table. Its rows for the recorded lockstep topics and their repair twins
// are expanded from the topic list (heliflex/topic_list.hpp); the others are written here.
// deploy/security/make-certs.sh's permissions and the topic table of idl/README.md are checked
// against it (tests/unit/topology_test.cpp fails when they disagree), and the processes derive from
// it the matches each endpoint waits for (required_matches).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "heliflex/topic_list.hpp"

namespace heliflex::dds {

// Topic names (public contract).
namespace topic {
inline constexpr const char* kRunConfig = "heliflex/RunConfig";
inline constexpr const char* kServiceStatus = "heliflex/ServiceStatus";
inline constexpr const char* kStepGrant = "heliflex/StepGrant";
inline constexpr const char* kControlInputs = "heliflex/ControlInputs";
inline constexpr const char* kAirframeState = "heliflex/AirframeState";
inline constexpr const char* kRotorLoads = "heliflex/RotorLoads";
inline constexpr const char* kRotorState = "heliflex/RotorState";
inline constexpr const char* kBladeLoads = "heliflex/BladeLoads";
inline constexpr const char* kTrimPoint = "heliflex/TrimPoint";
inline constexpr const char* kTrimEvaluation = "heliflex/TrimEvaluation";
inline constexpr const char* kTrimResult = "heliflex/TrimResult";
inline constexpr const char* kModelState = "heliflex/ModelState";
inline constexpr const char* kResumeState = "heliflex/ResumeState";
inline constexpr const char* kRunSummary = "heliflex/RunSummary";
inline constexpr const char* kStepInputRequest = "heliflex/StepInputRequest";
inline constexpr const char* kPilotInput = "heliflex/PilotInput";
// Repair twins of the step inputs: same type, reliable, written only on request.
inline constexpr const char* kRepairControlInputs = "heliflex/repair/ControlInputs";
inline constexpr const char* kRepairAirframeState = "heliflex/repair/AirframeState";
inline constexpr const char* kRepairRotorLoads = "heliflex/repair/RotorLoads";
}  // namespace topic

// QoS classes of the contract.
enum class QosClass {
  kState,   // RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per instance: config, status, results
  kGrant,   // RELIABLE, VOLATILE, KEEP_LAST 4: step grants
  kData,    // RELIABLE, VOLATILE, KEEP_LAST 1024: lockstep data (writers never block)
  kBatch,   // RELIABLE, VOLATILE, KEEP_LAST 32: recording batches (32 steps per sample)
  kTrim,    // RELIABLE, VOLATILE, KEEP_LAST 16: trim requests and evaluations
  kRepair,  // RELIABLE, VOLATILE, KEEP_LAST 16: step-input re-requests and their answers
  kPilot    // RELIABLE, VOLATILE, KEEP_LAST 1: the pilot's newest controls (not stepped)
};

// The parties of a run, as bits: the supervisor, the three services, a pilot (heliflex-stick,
// a cockpit) and the monitors (observers).
namespace party {
inline constexpr unsigned kSupervisor = 1u << 0;
inline constexpr unsigned kRotor = 1u << 1;
inline constexpr unsigned kAirframe = 1u << 2;
inline constexpr unsigned kControls = 1u << 3;
inline constexpr unsigned kPilot = 1u << 4;
inline constexpr unsigned kMonitor = 1u << 5;
inline constexpr unsigned kServices = kRotor | kAirframe | kControls;
// As make-certs.sh names their identities.
inline constexpr struct {
  unsigned bit;
  const char* name;
} kAll[] = {{kSupervisor, "supervisor"}, {kRotor, "rotor"}, {kAirframe, "airframe"},
            {kControls, "controls"},     {kPilot, "pilot"}, {kMonitor, "monitor"}};
}  // namespace party

struct TopicRoute {
  const char* topic;
  const char* type;  // in idl/heliflex.idl
  QosClass qos;
  unsigned writers;  // party:: bits
  unsigned readers;
  // A step input (the step of each reader that takes part waits for its sample of the step;
  // read best effort, docs/DESIGN.md §3): its repair twin. nullptr for every other topic.
  const char* repair = nullptr;
};

// Who writes and reads what. A monitor reads every topic of the run but the checkpoint parts,
// the step-input repairs and re-requests; it writes only its own status. It records the
// recorded topics from their batches (heliflex/batch/<Idl>); an observer may read their
// per-step samples too. The recorded topics' rows (the topic list) come first, then their
// repair twins, then their batches, then the rest.
namespace detail {
inline constexpr TopicRoute kOtherRoutes[] = {
    {topic::kRunConfig, "RunConfig", QosClass::kState, party::kSupervisor,
     party::kServices | party::kMonitor},
    {topic::kServiceStatus, "ServiceStatus", QosClass::kState,
     party::kSupervisor | party::kServices | party::kMonitor,
     party::kSupervisor | party::kServices | party::kPilot | party::kMonitor},
    {topic::kStepGrant, "StepGrant", QosClass::kGrant, party::kSupervisor,
     party::kServices | party::kMonitor},
    {topic::kPilotInput, "PilotInput", QosClass::kPilot, party::kPilot,
     party::kControls | party::kMonitor},
    {topic::kStepInputRequest, "StepInputRequest", QosClass::kRepair, party::kServices,
     party::kServices},
    {topic::kTrimPoint, "TrimPoint", QosClass::kTrim, party::kSupervisor,
     party::kRotor | party::kAirframe | party::kMonitor},
    {topic::kTrimEvaluation, "TrimEvaluation", QosClass::kTrim, party::kRotor | party::kAirframe,
     party::kSupervisor | party::kAirframe | party::kMonitor},
    {topic::kTrimResult, "TrimResult", QosClass::kState, party::kSupervisor,
     party::kServices | party::kMonitor},
    {topic::kRunSummary, "RunSummary", QosClass::kState, party::kSupervisor, party::kMonitor},
    {topic::kModelState, "ModelState", QosClass::kTrim, party::kServices, party::kSupervisor},
    {topic::kResumeState, "ModelState", QosClass::kTrim, party::kSupervisor, party::kServices},
};
// A recorded topic's route: its writer, its readers and the monitors; a step input names its
// repair twin.
#define HELIFLEX_RECORDED_ROUTE_(Idl, Sample, file, writer, readers, step_input, past, opt) \
  TopicRoute{"heliflex/" #Idl,                                                              \
             #Idl,                                                                          \
             QosClass::kData,                                                               \
             (writer),                                                                      \
             (readers) | party::kMonitor,                                                   \
             (step_input) ? "heliflex/repair/" #Idl : nullptr},
using namespace party;  // (in detail) the list names its writers and readers as party:: bits
inline constexpr TopicRoute kRecordedRoutes[] = {
    HELIFLEX_RECORDED_TOPICS(HELIFLEX_RECORDED_ROUTE_)};
#undef HELIFLEX_RECORDED_ROUTE_
inline constexpr std::size_t kRepairCount = [] {
  std::size_t n = 0;
  for (const auto& r : kRecordedRoutes) n += r.repair != nullptr;
  return n;
}();
// A recorded topic's batch: the same writer, the monitors its only readers.
#define HELIFLEX_BATCH_ROUTE_(Idl, Sample, file, writer, readers, step_input, past, opt) \
  TopicRoute{"heliflex/batch/" #Idl, #Idl "Batch", QosClass::kBatch, (writer), party::kMonitor},
inline constexpr TopicRoute kBatchRoutes[] = {HELIFLEX_RECORDED_TOPICS(HELIFLEX_BATCH_ROUTE_)};
#undef HELIFLEX_BATCH_ROUTE_
// The table: the recorded topics, their repair twins (same type, reliable, written only on
// request by the topic's writers, read by its readers among the services), their batches, the
// rest.
constexpr auto build_topology() {
  std::array<TopicRoute, std::size(kRecordedRoutes) + kRepairCount + std::size(kBatchRoutes) +
                             std::size(kOtherRoutes)>
      t{};
  std::size_t i = 0;
  for (const auto& r : kRecordedRoutes) t[i++] = r;
  for (const auto& r : kRecordedRoutes)
    if (r.repair)
      t[i++] = {r.repair, r.type, QosClass::kRepair, r.writers, r.readers & party::kServices};
  for (const auto& r : kBatchRoutes) t[i++] = r;
  for (const auto& r : kOtherRoutes) t[i++] = r;
  return t;
}
}  // namespace detail
inline constexpr auto kTopology = detail::build_topology();

// What a run's configuration switches on: which of kTopology's conditional edges exist in it.
struct RunShape {
  bool trim = false;         // the run trims over DDS (TrimPoint, TrimEvaluation, TrimResult)
  bool model_state = false;  // the services send ModelState (checkpoints, or a trim's state)
  bool resume = false;       // the services take ResumeState (a resumed run, restarts)
  bool scas = false;         // controls.scas: the controls read the airframe state (and its
                             // repairs) and write re-requests for it
  bool live = false;         // controls.source live: the controls read PilotInput
  int monitors = 0;          // RunConfig.monitors_required: readers every batch writer waits for
};

enum class Side { kWriter, kReader };

namespace detail {
constexpr const TopicRoute* find_route(std::string_view topic) {
  for (const auto& r : kTopology)
    if (topic == r.topic) return &r;
  return nullptr;
}
}  // namespace detail

// Every topic name of the contract has its row, and the recorded topics' rows have the names
// their constants give.
static_assert(detail::find_route(topic::kControlInputs) &&
              detail::find_route(topic::kAirframeState) && detail::find_route(topic::kRotorLoads) &&
              detail::find_route(topic::kRotorState) && detail::find_route(topic::kBladeLoads) &&
              detail::find_route(topic::kRepairControlInputs) &&
              detail::find_route(topic::kRepairAirframeState) &&
              detail::find_route(topic::kRepairRotorLoads));

// Whether `party` has its endpoint on `topic` (as writer or reader) in a run of this shape: the
// table's edges less those a run switches off. The trim's topics exist when the run trims,
// ModelState when the services send states, ResumeState when they take them; the controls
// read the airframe state (and write its re-requests) with SCAS and read PilotInput when live.
constexpr bool takes_part(std::string_view topic, unsigned party, Side side, const RunShape& s) {
  const TopicRoute* r = detail::find_route(topic);
  if (!r || !((side == Side::kWriter ? r->writers : r->readers) & party)) return false;
  if (topic == topic::kTrimPoint || topic == topic::kTrimEvaluation || topic == topic::kTrimResult)
    return s.trim;
  if (topic == topic::kModelState) return s.model_state;
  if (topic == topic::kResumeState) return s.resume;
  if (party == party::kControls) {
    if (topic == topic::kAirframeState || topic == topic::kRepairAirframeState) return s.scas;
    if (topic == topic::kStepInputRequest && side == Side::kWriter) return s.scas;
    if (topic == topic::kPilotInput) return s.live;
  }
  return true;
}

// How many remote endpoints the endpoint of `party` on `topic` must match before the run may
// start: one for every other party at the other end that takes part in this run (a party that
// both writes and reads a topic matches itself too), `monitors` for the monitors on the
// recording batches (QosClass::kBatch) and none elsewhere (an observer of the per-step topics
// may come and go), none for a pilot (it may join later). 0 when `party` has no such endpoint.
constexpr int required_matches(std::string_view topic, unsigned party, Side side,
                               const RunShape& s) {
  if (!takes_part(topic, party, side, s)) return 0;
  const TopicRoute* r = detail::find_route(topic);
  const Side other = side == Side::kWriter ? Side::kReader : Side::kWriter;
  int n = 0;
  for (const auto& p : party::kAll) {
    if (p.bit == party::kPilot || !takes_part(topic, p.bit, other, s)) continue;
    if (p.bit == party::kMonitor)
      n += r->qos == QosClass::kBatch ? s.monitors : 0;
    else
      n += 1;
  }
  return n;
}

// The repair twin of a step input (TopicRoute::repair), nullptr if `topic` is not one.
constexpr const char* repair_of(std::string_view topic) {
  const TopicRoute* r = detail::find_route(topic);
  return r ? r->repair : nullptr;
}

// An endpoint as messages name it: "ControlInputs writer", "repair RotorLoads reader",
// "ResumeState reader" (the topic's name after heliflex/, its slashes as spaces).
inline std::string endpoint_label(std::string_view topic, Side side) {
  std::string label(topic.substr(topic.find('/') + 1));
  for (char& c : label)
    if (c == '/') c = ' ';
  return label + (side == Side::kWriter ? " writer" : " reader");
}

}  // namespace heliflex::dds
