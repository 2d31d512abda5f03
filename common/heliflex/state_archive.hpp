// Model state as bytes (checkpoints, docs/DESIGN.md §7): a stream of named, typed fields.
//
// Every state value type lists its fields once, in a static member template
//
//   template <class V, class S> static void fields(V& v, S& s) { v("q", s.q); v("count", s.count);
//   }
//
// (S is the type itself, const when writing). StateWriter and StateReader are the two visitors,
// so one list writes and reads. A field is stored as its name, a type tag, a count and its
// values (doubles as their IEEE bits, little-endian: a restored state is bit for bit the saved
// one). The reader checks each field's name, type and count against the value it reads into,
// which the caller takes from a freshly built model (so the sizes are that model's), and refuses
// a mismatch with a ConfigError naming the file and the field's path, e.g.
// "run/checkpoints/step-500.ckpt: rotor.blades[2].q: 9 values here, this model has 18".
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "heliflex/message_fields.hpp"

namespace heliflex {

class StateWriter;
class StateReader;

// A type with a field list (see above).
template <class T>
concept StateValue = requires(StateWriter& w, StateReader& r, const T& c, T& m) {
  T::fields(w, c);
  T::fields(r, m);
};

enum class StateTag : std::uint8_t {
  kF64 = 1,
  kI64 = 2,
  kBool = 3,
  kText = 4,
  kStruct = 5,
  kList = 6
};

class StateWriter {
 public:
  void operator()(std::string_view name, double v) { put(name, StateTag::kF64, 1, &v, 8); }
  void operator()(std::string_view name, std::int64_t v) { put(name, StateTag::kI64, 1, &v, 8); }
  void operator()(std::string_view name, int v) { (*this)(name, static_cast<std::int64_t>(v)); }
  void operator()(std::string_view name, bool v) {
    const std::uint8_t b = v ? 1 : 0;
    put(name, StateTag::kBool, 1, &b, 1);
  }
  void operator()(std::string_view name, const std::string& v) {
    put(name, StateTag::kText, v.size(), v.data(), v.size());
  }
  template <class D>
  void operator()(std::string_view name, const Eigen::PlainObjectBase<D>& m) {
    static_assert(std::is_same_v<typename D::Scalar, double>);
    put(name, StateTag::kF64, static_cast<std::size_t>(m.size()), m.data(),
        8 * static_cast<std::size_t>(m.size()));
  }
  void operator()(std::string_view name, const Eigen::Quaterniond& q) {
    put(name, StateTag::kF64, 4, q.coeffs().data(), 32);
  }
  void operator()(std::string_view name, const std::vector<double>& v) {
    put(name, StateTag::kF64, v.size(), v.data(), 8 * v.size());
  }
  template <std::size_t N>
  void operator()(std::string_view name, const std::array<double, N>& v) {
    put(name, StateTag::kF64, N, v.data(), 8 * N);
  }
  template <StateValue T>
  void operator()(std::string_view name, const T& s) {
    put(name, StateTag::kStruct, 1, nullptr, 0);
    T::fields(*this, s);
  }
  // Lists of anything but doubles: a count, then each element as a field named "".
  template <class T>
  requires(!std::same_as<T, double>) void operator()(std::string_view name,
                                                     const std::vector<T>& list) {
    put(name, StateTag::kList, list.size(), nullptr, 0);
    for (const T& e : list) (*this)("", e);
  }
  template <class T, std::size_t N>
  requires(!std::same_as<T, double>) void operator()(std::string_view name,
                                                     const std::array<T, N>& list) {
    put(name, StateTag::kList, N, nullptr, 0);
    for (const T& e : list) (*this)("", e);
  }

  // A message's field (message_fields.hpp): its columns are not part of the archive.
  template <class T, class C>
  requires std::same_as<C, Columns>
  void operator()(std::string_view name, const T& x, const C&) { (*this)(name, x); }

  // A section marker (a group without a field list): the reader checks it with group().
  void group(std::string_view name) { put(name, StateTag::kStruct, 1, nullptr, 0); }

  const std::string& bytes() const { return out_; }
  void raw(const void* data, std::size_t n) { out_.append(static_cast<const char*>(data), n); }

 private:
  void put(std::string_view name, StateTag tag, std::size_t count, const void* data, std::size_t n);
  std::string out_;
};

class StateReader {
 public:
  // `bytes` from `file` (named in every error), starting at `offset`.
  StateReader(std::string bytes, std::string file, std::size_t offset = 0);

  void operator()(std::string_view name, double& v) { get(name, StateTag::kF64, 1, &v, 8); }
  void operator()(std::string_view name, std::int64_t& v) { get(name, StateTag::kI64, 1, &v, 8); }
  void operator()(std::string_view name, int& v);
  void operator()(std::string_view name, bool& v);
  // Text of any length (the only field whose count the reader takes from the file).
  void operator()(std::string_view name, std::string& v);
  template <class D>
  void operator()(std::string_view name, Eigen::PlainObjectBase<D>& m) {
    static_assert(std::is_same_v<typename D::Scalar, double>);
    get(name, StateTag::kF64, static_cast<std::size_t>(m.size()), m.data(),
        8 * static_cast<std::size_t>(m.size()));
  }
  void operator()(std::string_view name, Eigen::Quaterniond& q) {
    get(name, StateTag::kF64, 4, q.coeffs().data(), 32);
  }
  void operator()(std::string_view name, std::vector<double>& v) {
    get(name, StateTag::kF64, v.size(), v.data(), 8 * v.size());
  }
  template <std::size_t N>
  void operator()(std::string_view name, std::array<double, N>& v) {
    get(name, StateTag::kF64, N, v.data(), 8 * N);
  }
  template <StateValue T>
  void operator()(std::string_view name, T& s) {
    get(name, StateTag::kStruct, 1, nullptr, 0);
    path_.emplace_back(name);
    T::fields(*this, s);
    path_.pop_back();
  }
  template <class T>
  requires(!std::same_as<T, double>) void operator()(std::string_view name, std::vector<T>& list) {
    read_list(name, list.size(), list.data());
  }
  template <class T, std::size_t N>
  requires(!std::same_as<T, double>) void operator()(std::string_view name,
                                                     std::array<T, N>& list) {
    read_list(name, N, list.data());
  }

  // A message's field (message_fields.hpp): its columns are not part of the archive.
  template <class T, class C>
  requires std::same_as<C, Columns>
  void operator()(std::string_view name, T& x, const C&) { (*this)(name, x); }

  void group(std::string_view name) { get(name, StateTag::kStruct, 1, nullptr, 0); }

  void raw(void* data, std::size_t n, std::string_view what);
  bool at_end() const { return pos_ == bytes_.size(); }
  std::size_t position() const { return pos_; }
  // The bytes from `from` to the current position (a part of the stream already read).
  std::string since(std::size_t from) const { return bytes_.substr(from, pos_ - from); }
  const std::string& file() const { return file_; }
  // A ConfigError naming the file and the current path (then `field`).
  [[noreturn]] void fail(std::string_view field, const std::string& what) const;

 private:
  template <class T>
  void read_list(std::string_view name, std::size_t n, T* elems) {
    get(name, StateTag::kList, n, nullptr, 0);
    path_.emplace_back(name);
    for (std::size_t i = 0; i < n; ++i) {
      push_index(i);
      (*this)("", elems[i]);
      path_.pop_back();
    }
    path_.pop_back();
  }
  // Reads a field header; checks name, tag and count (except for text); then n bytes of data.
  std::size_t get(std::string_view name, StateTag tag, std::size_t count, void* data,
                  std::size_t n);
  std::string where(std::string_view field) const;
  void push_index(std::size_t i);  // "[i]" onto the path
  std::string bytes_, file_;
  std::size_t pos_ = 0;
  std::vector<std::string> path_;  // "[i]" for a list's element
};

}  // namespace heliflex
