#include "heliflex/state_archive.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>

#include "heliflex/errors.hpp"

namespace heliflex {

static_assert(std::endian::native == std::endian::little,
              "checkpoints store numbers little-endian as they are in memory");

namespace {
const char* tag_name(StateTag t) {
  switch (t) {
    case StateTag::kF64:
      return "numbers";
    case StateTag::kI64:
      return "integer";
    case StateTag::kBool:
      return "flag";
    case StateTag::kText:
      return "text";
    case StateTag::kStruct:
      return "group";
    case StateTag::kList:
      return "list";
  }
  return "unknown";
}
}  // namespace

// A field: u16 name length, the name, u8 tag, u64 count, then the data.
void StateWriter::put(std::string_view name, StateTag tag, std::size_t count, const void* data,
                      std::size_t n) {
  const auto len = static_cast<std::uint16_t>(name.size());
  raw(&len, 2);
  out_.append(name);
  const auto t = static_cast<std::uint8_t>(tag);
  raw(&t, 1);
  const auto c = static_cast<std::uint64_t>(count);
  raw(&c, 8);
  if (n > 0) raw(data, n);
}

StateReader::StateReader(std::string bytes, std::string file, std::size_t offset)
    : bytes_(std::move(bytes)), file_(std::move(file)), pos_(offset) {}

std::string StateReader::where(std::string_view field) const {
  std::string w;
  auto add = [&w](std::string_view part) {
    if (part.empty()) return;
    if (!w.empty() && part.front() != '[') w += '.';
    w += part;
  };
  for (const auto& p : path_) add(p);
  add(field);
  return w.empty() ? "(top)" : w;
}

void StateReader::push_index(std::size_t i) {
  path_.push_back(fmt::format("[{}]", i));
}

void StateReader::fail(std::string_view field, const std::string& what) const {
  throw ConfigError(file_, where(field), what);
}

void StateReader::raw(void* data, std::size_t n, std::string_view what) {
  if (bytes_.size() - pos_ < n)
    fail(what, fmt::format("the file ends {} bytes into the {} bytes this needs (truncated?)",
                           bytes_.size() - pos_, n));
  if (n > 0) std::memcpy(data, bytes_.data() + pos_, n);
  pos_ += n;
}

std::size_t StateReader::get(std::string_view name, StateTag tag, std::size_t count, void* data,
                             std::size_t n) {
  std::uint16_t len = 0;
  raw(&len, 2, name);
  std::string found(len, '\0');
  raw(found.data(), len, name);
  if (found != name)
    fail(name, fmt::format("found field '{}' where this model has '{}' (another model or build?)",
                           found, name));
  std::uint8_t t = 0;
  raw(&t, 1, name);
  if (t != static_cast<std::uint8_t>(tag))
    fail(name, fmt::format("is {} here, this model has {}", tag_name(static_cast<StateTag>(t)),
                           tag_name(tag)));
  std::uint64_t c = 0;
  raw(&c, 8, name);
  if (tag != StateTag::kText && c != count)
    fail(name, fmt::format("{} values here, this model has {} (another fidelity or aircraft?)", c,
                           count));
  raw(data, n, name);
  return static_cast<std::size_t>(c);
}

void StateReader::operator()(std::string_view name, int& v) {
  std::int64_t w = 0;
  (*this)(name, w);
  if (w < INT32_MIN || w > INT32_MAX) fail(name, fmt::format("{} is out of range for an int", w));
  v = static_cast<int>(w);
}

void StateReader::operator()(std::string_view name, bool& v) {
  std::uint8_t b = 0;
  get(name, StateTag::kBool, 1, &b, 1);
  if (b > 1) fail(name, fmt::format("flag value {} is neither 0 nor 1", b));
  v = b == 1;
}

void StateReader::operator()(std::string_view name, std::string& v) {
  // The count is the text's length: the header, then the text.
  const std::size_t c = get(name, StateTag::kText, 0, nullptr, 0);
  if (c > bytes_.size() - pos_)
    fail(name, fmt::format("text of {} bytes, the file has {} left (truncated?)", c,
                           bytes_.size() - pos_));
  v.assign(bytes_.data() + pos_, c);
  pos_ += c;
}

}  // namespace heliflex
