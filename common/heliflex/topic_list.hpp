// The recorded lockstep topics, listed once (docs/DESIGN.md §3 "The topic list"; idl/README.md
// "Topics and QoS"). Everything that handles them by topic expands this list instead of naming
// them: the recorder's files and their --record names (recorder.hpp), the DDS routes, step-input
// repair twins and recording batches (heliflex/batch/<Idl>) of kTopology, the IDL conversions,
// the role shell's ports and the monitor's readers (heliflex/dds/topics.hpp). Adding a recorded
// topic is: its IDL type and its <Idl>Batch, its sample struct with its field list
// (messages.hpp), a line here, and, where it cannot follow from the field list, its conversion.
//
//   F(Idl, Sample, file, writer, readers, step_input, steps_past_last, optional)
//
//   Idl              the IDL type (idl/heliflex.idl); the topic is "heliflex/<Idl>"
//   Sample           the plain message (messages.hpp) with its field list
//   file             its recording: RUN/<file>.csv, or the HDF5 dataset /<file>; its --record name
//   writer, readers  the parties that write it and read it (party:: of heliflex/dds/topology.hpp;
//                    the monitors read every recorded topic besides)
//   step_input       a step input: read best effort, the step of each reader waits for it, and a
//                    reliable twin heliflex/repair/<Idl> answers re-requests (docs/DESIGN.md §3)
//   steps_past_last  the last step written is the run's last step plus this (the airframe's
//                    state is written once more, after the last step)
//   optional         written only when the model computes it (a run's monitor does not wait for it)
#pragma once

#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "heliflex/messages.hpp"

// clang-format off
#define HELIFLEX_RECORDED_TOPICS(F)                                                              \
  F(ControlInputs, ControlSample,    "controls",       kControls, kRotor | kAirframe,             true,  0, false) \
  F(AirframeState, AirframeSample,   "airframe_state", kAirframe, kSupervisor | kRotor | kControls, true, 1, false) \
  F(RotorLoads,    RotorLoadsSample, "rotor_loads",    kRotor,    kAirframe,                      true,  0, false) \
  F(RotorState,    RotorStateSample, "rotor_state",    kRotor,    0u,                             false, 0, false) \
  F(BladeLoads,    BladeLoadsSample, "blade_loads",    kRotor,    0u,                             false, 0, true)
// clang-format on

namespace heliflex {

// What the recorder knows of a recorded topic (the DDS side: heliflex/dds/topics.hpp).
struct RecordedTopic {
  const char* idl;  // the IDL type's name
  const char* file;
  int steps_past_last;
  bool optional;
};

#define HELIFLEX_RECORDED_TOPIC_INFO_(Idl, Sample, file, writer, readers, step_input, past, opt) \
  RecordedTopic{#Idl, file, past, opt},
inline constexpr RecordedTopic kRecordedTopics[] = {
    HELIFLEX_RECORDED_TOPICS(HELIFLEX_RECORDED_TOPIC_INFO_)};
#undef HELIFLEX_RECORDED_TOPIC_INFO_
inline constexpr std::size_t kRecordedTopicCount = std::size(kRecordedTopics);

// The recorded topics' sample types, in the list's order.
#define HELIFLEX_RECORDED_SAMPLE_(Idl, Sample, file, writer, readers, step_input, past, opt) \
  Sample{},
using RecordedSamples = decltype(std::tuple{HELIFLEX_RECORDED_TOPICS(HELIFLEX_RECORDED_SAMPLE_)});
#undef HELIFLEX_RECORDED_SAMPLE_

namespace detail {
template <class S, class Tuple, std::size_t I = 0>
constexpr std::size_t index_in() {
  static_assert(I < std::tuple_size_v<Tuple>, "not a recorded sample type (topic_list.hpp)");
  if constexpr (std::is_same_v<S, std::tuple_element_t<I, Tuple>>)
    return I;
  else
    return index_in<S, Tuple, I + 1>();
}
}  // namespace detail

// The index of a sample type's topic in the list.
template <class S>
inline constexpr std::size_t recorded_index = detail::index_in<S, RecordedSamples>();

// Calls f.template operator()<I, Sample>() for every recorded topic in the list's order.
template <class F>
constexpr void for_each_recorded(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<I, std::tuple_element_t<I, RecordedSamples>>(), ...);
  }
  (std::make_index_sequence<kRecordedTopicCount>{});
}

}  // namespace heliflex
