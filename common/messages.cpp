#include "heliflex/messages.hpp"

namespace heliflex {

// From the field lists (message_fields.hpp): a field added to a message is checked too.
bool all_finite(const ControlSample& c) {
  return fields_finite(c);
}
bool all_finite(const AirframeSample& a) {
  return fields_finite(a);
}
bool all_finite(const RotorLoadsSample& l) {
  return fields_finite(l);
}
bool all_finite(const RotorStateSample& s) {
  return fields_finite(s);
}
bool all_finite(const BladeLoadsSample& b) {
  return fields_finite(b);
}

}  // namespace heliflex
