// The role shell's step inputs and outputs (docs/DESIGN.md §3 "Step inputs"): the best-effort
// reader on the step's path with its reliable repair twin, the writer with the history that
// answers re-requests, and the test hook that drops inputs.
#pragma once

#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "heliflex/dds/convert.hpp"
#include "heliflex/dds/node.hpp"
#include "heliflex/dds/service_base.hpp"
#include "heliflex/dds/topics.hpp"
#include "heliflex/dds/topology.hpp"
#include "heliflex/messages.hpp"

namespace heliflex::dds::role_shell {

// Samples of one input topic, indexed by step (the window is at most 64 steps).
template <class S>
class StepRing {
 public:
  // repaired: the sample came through a re-request (a late original of it is expected).
  void put(const S& s, bool repaired = false) {
    const std::size_t i = static_cast<std::size_t>(s.step) % ring_.size();
    ring_[i] = s;
    repaired_[i] = repaired;
  }
  const S* get(std::int64_t step) const {
    const auto& slot = ring_[static_cast<std::size_t>(step) % ring_.size()];
    return slot.step == step ? &slot : nullptr;
  }
  bool repaired(std::int64_t step) const {
    return get(step) && repaired_[static_cast<std::size_t>(step) % ring_.size()];
  }
  void clear() {
    for (auto& s : ring_) s.step = -1;
  }

 private:
  std::array<S, 512> ring_{};
  std::array<bool, 512> repaired_{};
};

// A step input (ControlInputs, AirframeState, RotorLoads) as its consumer sees it: the
// best-effort reader on the step's path, the reliable repair twin that answers re-requests, the
// samples by step, and what gap detection and re-requests need.
template <class S, class Msg, class PST>
struct InputPort {
  using Sample = S;
  // `t`: a step input of the topic table (repair_of(t) is its twin).
  explicit InputPort(Node& n, const char* t)
      : topic(t),
        reader(n, t, QosClass::kData, /*best_effort=*/true),
        repair(n, repair_of(t), QosClass::kRepair) {
    ring.clear();
  }
  int matched() const { return reader.matched(); }  // the step's own (best-effort) reader
  const char* topic;
  Reader<Msg, PST> reader;
  Reader<Msg, PST> repair;
  StepRing<S> ring;
  Msg msg;
  std::int64_t latest = -1;          // highest step seen on the best-effort path (this run)
  std::int64_t requested_step = -1;  // last step re-requested, and when
  SteadyClock::time_point requested_at{};
  std::int64_t blocked_step = -1;  // step for which this port alone was missing, since when
  SteadyClock::time_point blocked_since{};
};

// A recorded topic's batch as its writer fills it (heliflex/batch/<Idl>; docs/DESIGN.md §3
// "Recording batches"): each step's sample is copied in after it went out on its own topic, and
// the batch goes out when it holds RECORD_BATCH_STEPS steps, or earlier on send() (a checkpoint,
// a rollback, the end of the run). Its elements keep their storage from batch to batch (no
// allocation in a step but at an early send). Whether a reader is matched is looked at once per
// batch, at its first step: with none, the batch's steps are counted (so that batches keep their
// boundaries) but not copied, and nothing is written (the topic is VOLATILE: a reader that
// matches later gets the batches begun after it).
template <class Batch, class BatchPST>
struct BatchOutput {
  static constexpr std::size_t kSteps = heliflex::RECORD_BATCH_STEPS;
  BatchOutput(Node& n, const char* t) : topic(t), writer(n, t, QosClass::kBatch) {
    batch.steps().resize(kSteps);
  }
  template <class Msg>
  void add(const Msg& m) {
    if (count == 0) keeping = writer.matched() > 0;
    if (keeping) batch.steps()[count] = m;
    if (++count == kSteps) send();
  }
  void send() {
    if (count == 0) return;
    if (keeping) {
      if (count < kSteps) batch.steps().resize(count);
      const int rc = writer.write_code(batch);
      if (rc != 0 && ++failed_writes <= 3)
        spdlog::error("{}: write of a batch failed, code {}", topic, rc);
      if (count < kSteps) batch.steps().resize(kSteps);
    }
    count = 0;
  }
  const char* topic;
  Writer<Batch, BatchPST> writer;
  Batch batch;
  std::size_t count = 0;  // steps in the batch so far
  bool keeping = false;   // a reader was matched at the batch's first step: its steps are kept
  long long failed_writes = 0;
};

// A step output as its producer keeps it: the writer, the repair twin, the samples it wrote by
// step (so that a re-request within the last 512 steps can be answered), and its batch.
template <class S, class Msg, class PST, class Batch, class BatchPST>
struct OutputPort {
  OutputPort(Node& n, const char* t, const char* batch_topic)
      : topic(t),
        writer(n, t, QosClass::kData),
        repair(n, repair_of(t), QosClass::kRepair),
        batch(n, batch_topic) {
    history.clear();
    writer.track_matches();  // which processes' readers each has found (a restart's, §7)
    repair.track_matches();
  }
  int matched() const { return writer.matched(); }
  // Both writers have found the readers of the participant `p`.
  bool reaches(const eprosima::fastrtps::rtps::GuidPrefix_t& p) const {
    return writer.matched_participant(p) && repair.matched_participant(p);
  }
  void write(const S& s, const std::string& run_id) {
    history.put(s);
    to_idl(s, run_id, msg);
    const int rc = writer.write_code(msg);
    if (rc != 0 && ++failed_writes <= 3)
      spdlog::error("{}: write of step {} failed, code {} (readers get it on request)", topic,
                    s.step, rc);
    batch.add(msg);
  }
  // Answers a re-request from the history; false if step `k` was not computed (yet).
  bool answer(std::int64_t k, const std::string& run_id) {
    const S* s = history.get(k);
    if (!s) return false;
    to_idl(*s, run_id, msg);
    repair.write(msg);
    return true;
  }
  const char* topic;
  Writer<Msg, PST> writer;
  Writer<Msg, PST> repair;
  StepRing<S> history;
  Msg msg;
  long long failed_writes = 0;
  BatchOutput<Batch, BatchPST> batch;
};

// A recorded topic that is not a step input (RotorState, BladeLoads) as its producer writes it:
// the writer and its sample, no history and no repair twin; its batch.
template <class Msg, class PST, class Batch, class BatchPST>
struct PlainOutput {
  PlainOutput(Node& n, const char* t, const char* batch_topic)
      : topic(t), writer(n, t, QosClass::kData), batch(n, batch_topic) {}
  int matched() const { return writer.matched(); }
  // With no reader matched (no outside reader; the monitors read the batch) the per-step
  // sample is not written: nobody would get it (VOLATILE), and its serialisation (and with
  // security its encryption) would be spent on the rotor's step for nothing.
  template <class S>
  void write(const S& s, const std::string& run_id) {
    to_idl(s, run_id, msg);
    if (writer.matched() > 0) writer.write(msg);
    batch.add(msg);
  }
  const char* topic;
  Writer<Msg, PST> writer;
  Msg msg;
  BatchOutput<Batch, BatchPST> batch;
};

// The ports of the topic list's entry I (heliflex/topic_list.hpp): a step input has an input
// port (with its repair twin) and an output port (with its history); the other recorded topics
// a plain output. Which of them a role has is the topic table's (takes_part).
template <std::size_t I>
struct ListPorts {
  using Topic = std::tuple_element_t<I, std::remove_cv_t<decltype(kDataTopics)>>;
  using S = typename Topic::sample_type;
  using Msg = typename Topic::idl_type;
  using PST = typename Topic::pubsub_type;
  using Batch = typename Topic::batch_type;
  using BatchPST = typename Topic::batch_pubsub_type;
  static constexpr const char* topic = std::get<I>(kDataTopics).topic;
  static constexpr const char* batch_topic = std::get<I>(kDataTopics).batch_topic;
  static constexpr bool step_input = repair_of(topic) != nullptr;
  using In = std::conditional_t<step_input, std::optional<InputPort<S, Msg, PST>>, std::monostate>;
  using Out = std::optional<std::conditional_t<step_input, OutputPort<S, Msg, PST, Batch, BatchPST>,
                                               PlainOutput<Msg, PST, Batch, BatchPST>>>;
};
template <class Seq>
struct ListPortTuples;
template <std::size_t... I>
struct ListPortTuples<std::index_sequence<I...>> {
  using Inputs = std::tuple<typename ListPorts<I>::In...>;
  using Outputs = std::tuple<typename ListPorts<I>::Out...>;
};
// A role's step ports, one slot per entry of the topic list (empty where the role has none).
using StepInputs = ListPortTuples<std::make_index_sequence<kRecordedTopicCount>>::Inputs;
using StepOutputs = ListPortTuples<std::make_index_sequence<kRecordedTopicCount>>::Outputs;

// Calls f.template operator()<I>() for every entry of the topic list.
template <class F>
void for_each_list_index(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<I>(), ...);
  }
  (std::make_index_sequence<kRecordedTopicCount>{});
}

// A step input is re-requested when a later step of its topic arrived first (at once), or when
// it alone has been missing this long (its writer may still be computing: a request for a step
// not yet computed is ignored), then again every kRepairAfter until it arrives. Not shorter:
// with 3 ms, the 1.5-3 ms hops of a secure run were asked for again all the time, and the
// repair traffic slowed the run and its monitor further (Secure.OutsidersCannotReadOrInject,
// 2026-12-16). A sample lost on the cycle itself costs this much lateness.
constexpr auto kRepairAfter = std::chrono::milliseconds(20);

// --fault-drop-input: the named step inputs are discarded on arrival, as if the best-effort path
// had lost them (test hook; the repair path must recover them).
struct FaultDrops {
  std::vector<std::pair<std::string, std::int64_t>> drops;  // topic short name, step
  bool take(const char* topic, std::int64_t step) {
    const char* shortname = std::strrchr(topic, '/');
    shortname = shortname ? shortname + 1 : topic;
    for (auto it = drops.begin(); it != drops.end(); ++it) {
      if (it->second == step && it->first == shortname) {
        drops.erase(it);
        return true;
      }
    }
    return false;
  }
};

}  // namespace heliflex::dds::role_shell
