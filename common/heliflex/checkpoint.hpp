// Checkpoint files (docs/DESIGN.md §7, "Checkpoints"): the state of every model of a run at the
// start of one step, from which the run continues bit for bit.
//
// Layout: the 8 bytes "HFLXCKPT", the format version (u32, little-endian), then a field stream
// (state_archive.hpp) beginning with the header: build_id (text: the build that wrote it; only
// that build restores it bit for bit), scenario_hash (text: scenario_hash() of the scenario the
// run was started with), step (the next step to compute); after it, what the writer adds (the
// scenario, the trim, each model's state).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "heliflex/state_archive.hpp"

namespace heliflex {

inline constexpr std::uint32_t kCheckpointFormat = 1;

// 16 hex digits of the 64-bit FNV-1a hash of the scenario's text (a fingerprint against
// mix-ups, not a cryptographic hash).
std::string scenario_hash(std::string_view yaml_text);

struct CheckpointHeader {
  std::string build_id, scenario_hash;
  std::int64_t step = 0;
};

// A writer with the magic, the format and the header already in it.
StateWriter begin_checkpoint(const CheckpointHeader& h);
// Writes `w` to `path` atomically (a temporary file beside it, then a rename), so that a crash
// while writing leaves no partial checkpoint. ConfigError naming the file if it cannot.
void write_checkpoint(const std::string& path, const StateWriter& w);
// Reads `path` and its header; refuses (ConfigError naming the file, the field and both values)
// another format version or a checkpoint of another build. The reader is left after the header.
StateReader open_checkpoint(const std::string& path, CheckpointHeader& h);
// Refuses a checkpoint whose scenario hash is not `expected` (naming both).
void check_scenario_hash(const StateReader& r, const CheckpointHeader& h,
                         const std::string& expected);

}  // namespace heliflex
