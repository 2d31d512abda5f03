// The conversions between the plain messages (heliflex/messages.hpp) and the IDL types of their
// topics: same fields, same units; the IDL adds run_id. A message with a field list converts
// field by field from it (HELIFLEX_MESSAGE_FIELDS pairs each field with the IDL accessor of the
// same name), so a field added to both converts without code here; the blade loads (all blades of
// a step in one sample) and the pilot's input are written out. The trim's conversions are the
// shell's (services/shell/heliflex/dds/trim_convert.hpp).
#pragma once

#include <string>
#include <vector>

#include "heliflex.h"
#include "heliflex/messages.hpp"

namespace heliflex::dds {

namespace detail {
struct AnyPair {
  template <class A, class B>
  void operator()(A&, B&&) {}
};
}  // namespace detail

// A message whose field list pairs its fields with another type's (HELIFLEX_MESSAGE_FIELDS).
template <class S, class M>
concept PairsWith = requires(const S& s, M& m, detail::AnyPair& v) {
  S::members(v, s, m);
};

template <class S, class M>
requires PairsWith<S, M>
void to_idl(const S& s, const std::string& run_id, M& m) {
  m.run_id(run_id);
  auto copy = [](const auto& from, auto& to) { to = from; };  // vectors: no allocation once sized
  S::members(copy, s, m);
}
template <class S, class M>
requires PairsWith<S, M>
void from_idl(const M& m, S& s) {
  auto copy = [](auto& to, const auto& from) { to = from; };
  S::members(copy, s, m);
}

void to_idl(const PilotSample& p, const std::string& source, heliflex::PilotInput& m);
void from_idl(const heliflex::PilotInput& m, PilotSample& p);
// Every blade of a step in one sample (blade-major moments); `blades` is resized to Nb (to 0 for
// a sample whose moment sequences do not match Nb x stations).
void to_idl(const std::vector<BladeLoadsSample>& blades, const std::string& run_id,
            heliflex::BladeLoads& m);
void from_idl(const heliflex::BladeLoads& m, std::vector<BladeLoadsSample>& blades);

// A recorded topic's sample as the rows it records (the topic list's recorders and observers):
// one sample, or for the blade loads one per blade. false when it converts to none.
template <class S, class M>
requires PairsWith<S, M>
bool rows_from_idl(const M& m, std::vector<S>& rows) {
  rows.resize(1);
  from_idl(m, rows[0]);
  return true;
}
inline bool rows_from_idl(const heliflex::BladeLoads& m, std::vector<BladeLoadsSample>& rows) {
  from_idl(m, rows);
  return !rows.empty();
}

// A converged TrimResult's controls (theta0, theta1s, theta1c, theta0tr) into `c`: what an
// observer shows the flight's trim as.
void trimmed_controls(const heliflex::TrimResult& m, ControlSample& c);

// Every value of a trim request or evaluation finite (what a monitor records of the trim).
bool all_finite(const heliflex::TrimPoint& m);
bool all_finite(const heliflex::TrimEvaluation& m);

const char* state_name(heliflex::ServiceState s);

}  // namespace heliflex::dds
