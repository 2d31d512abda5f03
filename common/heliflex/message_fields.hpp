// One field list per message (issue 16, item 6). The step inputs (ControlSample,
// AirframeSample, RotorLoadsSample in messages.hpp) list their fields once, in the IDL's order:
//
//   template <class V, class S> static void fields(V& v, S& s) {
//     v("step", s.step, Columns{"step", ""});
//     v("position", s.position, Columns{"x_earth,y_earth,z_earth", "m"});
//     ...
//   }
//
// with each field's name (the IDL member's), the member, and its CSV columns (one name per
// value, comma-separated) and unit. That one list feeds the checkpoint archive (state_archive.hpp
// ignores the columns), the finiteness check of a received sample, the CSV and HDF5 columns and
// rows of the recorder, and the reading of a recorded row. The conversions to and from the IDL
// types (services/shell/convert.cpp) are written out, and a test fills every field of the list
// with its own value and checks that they survive the round trip.
// RotorStateSample and BladeLoadsSample have variable column counts and keep their own lists in
// the recorder.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace heliflex {

// A field's CSV columns: one name per value (comma-separated) and their unit ("": none).
struct Columns {
  const char* names;
  const char* unit;
};

namespace detail {
// The values of a field, as doubles (an integer field as its value).
inline void values_of(std::int64_t x, std::vector<double>& out) {
  out.push_back(static_cast<double>(x));
}
inline void values_of(double x, std::vector<double>& out) {
  out.push_back(x);
}
template <std::size_t N>
void values_of(const std::array<double, N>& x, std::vector<double>& out) {
  out.insert(out.end(), x.begin(), x.end());
}
inline std::size_t count_of(std::int64_t) {
  return 1;
}
inline std::size_t count_of(double) {
  return 1;
}
template <std::size_t N>
std::size_t count_of(const std::array<double, N>&) {
  return N;
}
inline bool finite(std::int64_t) {
  return true;
}
inline bool finite(double x) {
  return std::isfinite(x);
}
template <std::size_t N>
bool finite(const std::array<double, N>& x) {
  for (double v : x)
    if (!std::isfinite(v)) return false;
  return true;
}
inline void assign(std::int64_t& x, const double* v) {
  x = static_cast<std::int64_t>(v[0]);
}
inline void assign(double& x, const double* v) {
  x = v[0];
}
template <std::size_t N>
void assign(std::array<double, N>& x, const double* v) {
  for (std::size_t i = 0; i < N; ++i) x[i] = v[i];
}
}  // namespace detail

namespace detail {
struct NullVisitor {
  template <class T>
  void operator()(std::string_view, T&, const Columns&) {}
};
}  // namespace detail

// A message with a field list that carries columns.
template <class S>
concept MessageFields = requires(S& s, detail::NullVisitor& v) {
  S::fields(v, s);
};

// The CSV header: every column as name[unit] (name alone without a unit), comma-separated.
template <MessageFields S>
std::string csv_header() {
  std::string h;
  S s{};
  auto visit = [&h](std::string_view, const auto&, const Columns& c) {
    std::string_view names(c.names);
    while (!names.empty()) {
      const auto comma = names.find(',');
      if (!h.empty()) h += ',';
      h += names.substr(0, comma);
      if (*c.unit) h += std::string("[") + c.unit + "]";
      names = comma == std::string_view::npos ? std::string_view() : names.substr(comma + 1);
    }
  };
  S::fields(visit, s);
  return h;
}

// The row's values in column order (cleared first; no allocation once `row` has grown).
template <MessageFields S>
void csv_values(const S& s, std::vector<double>& row) {
  row.clear();
  auto visit = [&row](std::string_view, const auto& x, const Columns&) {
    detail::values_of(x, row);
  };
  S::fields(visit, s);
}

// The number of columns.
template <MessageFields S>
std::size_t column_count() {
  std::size_t n = 0;
  S s{};
  auto visit = [&n](std::string_view, const auto& x, const Columns&) { n += detail::count_of(x); };
  S::fields(visit, s);
  return n;
}

// Every value finite (the integer fields always are).
template <MessageFields S>
bool fields_finite(const S& s) {
  bool ok = true;
  auto visit = [&ok](std::string_view, const auto& x, const Columns&) {
    ok = ok && detail::finite(x);
  };
  S::fields(visit, s);
  return ok;
}

// The sample whose row this is (values in column order, column_count<S>() of them).
template <MessageFields S>
S from_csv_values(const double* row) {
  S s{};
  std::size_t at = 0;
  auto visit = [&](std::string_view, auto& x, const Columns&) {
    detail::assign(x, row + at);
    at += detail::count_of(x);
  };
  S::fields(visit, s);
  return s;
}

}  // namespace heliflex
