// One-to-one conversion between the plain model structs (heliflex/messages.hpp) and the IDL
// types. Same fields, same units; the IDL adds run_id.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "heliflex.h"
#include "heliflex/messages.hpp"
#include "heliflex/trim.hpp"

namespace heliflex::dds {

void to_idl(const ControlSample& c, const std::string& run_id, heliflex::ControlInputs& m);
void from_idl(const heliflex::ControlInputs& m, ControlSample& c);
void to_idl(const PilotSample& p, const std::string& source, heliflex::PilotInput& m);
void from_idl(const heliflex::PilotInput& m, PilotSample& p);
void to_idl(const AirframeSample& a, const std::string& run_id, heliflex::AirframeState& m);
void from_idl(const heliflex::AirframeState& m, AirframeSample& a);
void to_idl(const RotorLoadsSample& l, const std::string& run_id, heliflex::RotorLoads& m);
void from_idl(const heliflex::RotorLoads& m, RotorLoadsSample& l);
void to_idl(const RotorStateSample& s, const std::string& run_id, heliflex::RotorState& m);
void from_idl(const heliflex::RotorState& m, RotorStateSample& s);
// Every blade of a step in one sample (blade-major moments); `blades` is resized to Nb.
void to_idl(const std::vector<BladeLoadsSample>& blades, const std::string& run_id,
            heliflex::BladeLoads& m);
void from_idl(const heliflex::BladeLoads& m, std::vector<BladeLoadsSample>& blades);

// Trim evaluations (docs/DESIGN.md §4): the request and the two answers.
void to_idl(const TrimPointSpec& p, const std::string& run_id, long long eval_id,
            heliflex::TrimPoint& m);
TrimPointSpec from_idl(const heliflex::TrimPoint& m);
void to_idl(const RotorHeld& r, const std::string& run_id, long long eval_id,
            heliflex::TrimEvaluation& m);
void to_idl(const AirframeHeld& a, const std::string& run_id, long long eval_id,
            heliflex::TrimEvaluation& m);
RotorHeld rotor_held_from_idl(const heliflex::TrimEvaluation& m);
AirframeHeld airframe_held_from_idl(const heliflex::TrimEvaluation& m);
// The trim's result (controls, attitude as euler {roll, pitch, 0}); the tail inflow is the
// airframe service's own and is not on the wire.
void to_idl(const TrimSolution& t, const std::string& run_id, heliflex::TrimResult& m);
TrimSolution from_idl(const heliflex::TrimResult& m);
bool all_finite(const heliflex::TrimPoint& m);
bool all_finite(const heliflex::TrimEvaluation& m);

// (The step inputs' all_finite is heliflex::all_finite, messages.hpp.)

const char* state_name(heliflex::ServiceState s);

}  // namespace heliflex::dds
