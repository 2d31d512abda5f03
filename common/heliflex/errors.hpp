// Error types shared by every library and service.
#pragma once

#include <stdexcept>
#include <string>

namespace heliflex {

// A configuration value is missing, malformed or out of range. The message names the file, the
// key (dotted path) and the allowed range, so a user can fix the input without reading code.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& what)
      : std::runtime_error(file + ": " + key + ": " + what), file_(file), key_(key) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

// A model produced a value that is not finite (NaN or infinite) at a step: the run has diverged.
// The message names the step, its time and what was not finite. In process the recording ends at
// the step before (flushed); over DDS the service reports it as its error and the supervisor
// ends the run naming the service.
class DivergedError : public std::runtime_error {
 public:
  DivergedError(long long step, double t_s, const std::string& what)
      : std::runtime_error("the run diverged at step " + std::to_string(step) + " (t = " +
                           std::to_string(t_s) + " s): " + what + " not finite (NaN or infinite)") {
  }
};

// The flight left what the model can fly: the aircraft came down to the ground (the model has
// no undercarriage). A named end of the run, not a numerical failure; what was recorded up to
// and with that step is kept. what(): "flight ended: the aircraft hit the ground at t = ...".
class EnvelopeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The prefix of every EnvelopeError's message (the supervisor recognises it in a service's
// status and ends with exit_code::kEnvelope).
inline constexpr const char* kEnvelopePrefix = "flight ended: ";
// Whether an airframe sample at `position_z` (m, earth axes, down) is at or below the ground
// (elevation m above sea level; -infinity: no ground).
inline bool on_ground(double position_z, double ground_elevation_m) {
  return -position_z <= ground_elevation_m;
}
// The event of a sample of step k at time t on the ground, to throw.
EnvelopeError ground_contact(double position_z, double ground_elevation_m, long long k, double t);
// The event of a rotor state of step k at time t outside the model's validity (`what`, from
// RotorModel::validity_problem), to throw.
EnvelopeError rotor_left_validity(const std::string& what, long long k, double t);

// Documented process exit codes (deploy/README.md "Exit codes").
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kInternal = 1;   // unexpected failure (bug, I/O error), or diverged
inline constexpr int kConfig = 2;     // bad command line or configuration
inline constexpr int kPeerFault = 3;  // a peer died, hung, was missing or duplicated; deadline
inline constexpr int kAborted = 4;    // the supervisor aborted the run
inline constexpr int kEnvelope = 5;   // the flight ended outside the model: ground contact, or
                                      // the rotor past the blade model's validity
inline constexpr int kSignal = 130;   // stopped by SIGINT/SIGTERM/SIGHUP
}  // namespace exit_code

}  // namespace heliflex
