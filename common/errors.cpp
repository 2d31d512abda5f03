#include "heliflex/errors.hpp"

#include <fmt/format.h>

namespace heliflex {

EnvelopeError ground_contact(double position_z, double ground_elevation_m, long long k, double t) {
  return EnvelopeError(
      fmt::format("{}the aircraft hit the ground at t = {:.3f} s (step {}; CG "
                  "altitude {:.2f} m, ground elevation {:.1f} m)",
                  kEnvelopePrefix, t, k, -position_z, ground_elevation_m));
}

EnvelopeError rotor_left_validity(const std::string& what, long long k, double t) {
  return EnvelopeError(
      fmt::format("{}the rotor left the model's validity at t = {:.3f} s (step "
                  "{}): {}",
                  kEnvelopePrefix, t, k, what));
}

}  // namespace heliflex
