// The trim's conversions between the models' structs (heliflex/trim.hpp) and the IDL types
// (docs/DESIGN.md §4); the recorded messages' are heliflex/dds/convert.hpp.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "heliflex.h"
#include "heliflex/dds/convert.hpp"
#include "heliflex/trim.hpp"

namespace heliflex::dds {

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

}  // namespace heliflex::dds
