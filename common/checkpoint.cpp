#include "heliflex/checkpoint.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "heliflex/build_id.hpp"
#include "heliflex/errors.hpp"

namespace heliflex {
namespace {
constexpr char kMagic[8] = {'H', 'F', 'L', 'X', 'C', 'K', 'P', 'T'};
}

std::string scenario_hash(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

StateWriter begin_checkpoint(const CheckpointHeader& h) {
  StateWriter w;
  w.raw(kMagic, sizeof kMagic);
  w.raw(&kCheckpointFormat, sizeof kCheckpointFormat);
  w("build_id", h.build_id);
  w("scenario_hash", h.scenario_hash);
  w("step", h.step);
  return w;
}

void write_checkpoint(const std::string& path, const StateWriter& w) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw ConfigError(path, "(file)", std::string("cannot write: ") + std::strerror(errno));
  const std::string& b = w.bytes();
  const bool ok = std::fwrite(b.data(), 1, b.size(), f) == b.size() && std::fflush(f) == 0 &&
                  ::fsync(fileno(f)) == 0;
  const int err = errno;
  std::fclose(f);
  if (!ok) {
    std::remove(tmp.c_str());
    throw ConfigError(path, "(file)", std::string("cannot write: ") + std::strerror(err));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw ConfigError(path, "(file)", "cannot rename from " + tmp + ": " + ec.message());
}

StateReader open_checkpoint(const std::string& path, CheckpointHeader& h) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "(file)", "cannot read (no such checkpoint?)");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 12 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw ConfigError(path, "(file)", "not a heliflex checkpoint (no HFLXCKPT at its start)");
  std::uint32_t format = 0;
  std::memcpy(&format, bytes.data() + 8, 4);
  if (format != kCheckpointFormat)
    throw ConfigError(
        path, "format",
        fmt::format("checkpoint format {}, this build reads format {}", format, kCheckpointFormat));
  StateReader r(std::move(bytes), path, 12);
  r("build_id", h.build_id);
  if (h.build_id != build_id())
    r.fail("build_id", fmt::format("written by heliflex {}, this is heliflex {}: a checkpoint is "
                                   "restored bit for bit only by the build that wrote it",
                                   h.build_id, build_id()));
  r("scenario_hash", h.scenario_hash);
  r("step", h.step);
  if (h.step < 0) r.fail("step", fmt::format("{} is negative", h.step));
  return r;
}

void check_scenario_hash(const StateReader& r, const CheckpointHeader& h,
                         const std::string& expected) {
  if (h.scenario_hash != expected)
    r.fail("scenario_hash", fmt::format("the checkpoint's scenario has hash {}, this run's {}: "
                                        "it belongs to another scenario",
                                        h.scenario_hash, expected));
}

}  // namespace heliflex
