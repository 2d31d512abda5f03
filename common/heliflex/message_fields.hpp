// One field list per message (issue 16, item 6). The recorded messages (ControlSample,
// AirframeSample, RotorLoadsSample, RotorStateSample, BladeLoadsSample in messages.hpp) list
// their fields once, in the IDL's order:
//
//   template <class V, class S> static void fields(V& v, S& s) {
//     v("step", s.step, Columns{"step", ""});
//     v("position", s.position, Columns{"x_earth,y_earth,z_earth", "m"});
//     ...
//   }
//
// with each field's name (the IDL member's), the member, and its CSV columns (one name per
// value, comma-separated) and unit. That one list feeds the checkpoint archive of the step
// inputs (state_archive.hpp ignores the columns), the finiteness check of a received sample, the
// CSV and HDF5 columns and rows of the recorder, and the reading of a recorded row. The conversions
// to and from the IDL types (services/shell/convert.cpp) are written out, and a test fills every
// field of the list with its own value and checks that they survive the round trip.
// RotorStateSample and BladeLoadsSample have fields whose length the model sets (the inflow
// and modal states; the blade stations): their columns are named with "{}" for the index
// ("inflow_{}" gives inflow_0, inflow_1, ...), and their headers come from a sized sample. A
// blade's stations are interleaved, one group of columns per station (`Interleaved`), each
// name with its own unit (`unit` lists one per name, comma-separated).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <ranges>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace heliflex {

// A field's CSV columns: one name per value (comma-separated; "{}" in a name stands for the
// index of a variable-length field's value) and their unit ("": none): one for all the names,
// or one per name (comma-separated).
struct Columns {
  const char* names;
  const char* unit;
};

// N sequences of equal length whose values are recorded station by station: a[0][0], a[1][0],
// ..., a[N-1][0], a[0][1], ... (a blade's radii and moments). V is std::vector<double>, const
// or not.
template <class V, std::size_t N>
struct Interleaved {
  std::array<V*, N> seqs;
};

namespace detail {
// A field's kinds: an integer (recorded without a fraction; HDF5 integers), a double, a sequence
// of doubles (std::array or a sized std::vector), or Interleaved sequences.
template <class T>
concept Doubles = std::ranges::sized_range<T> &&
                  std::same_as < std::ranges::range_value_t<std::remove_cvref_t<T>>,
double > ;

// The values of a field, as doubles (an integer field as its value).
template <std::integral T>
void values_of(T x, std::vector<double>& out) {
  out.push_back(static_cast<double>(x));
}
inline void values_of(double x, std::vector<double>& out) {
  out.push_back(x);
}
template <Doubles R>
void values_of(const R& x, std::vector<double>& out) {
  out.insert(out.end(), std::ranges::begin(x), std::ranges::end(x));
}
template <class V, std::size_t N>
void values_of(const Interleaved<V, N>& x, std::vector<double>& out) {
  for (std::size_t i = 0; i < x.seqs[0]->size(); ++i)
    for (const V* s : x.seqs) out.push_back((*s)[i]);
}

template <class T>
requires std::integral<T> || std::same_as<T, double> std::size_t count_of(T) {
  return 1;
}
template <Doubles R>
std::size_t count_of(const R& x) {
  return std::ranges::size(x);
}
template <class V, std::size_t N>
std::size_t count_of(const Interleaved<V, N>& x) {
  return N * x.seqs[0]->size();
}

template <std::integral T>
bool finite(T) {
  return true;
}
inline bool finite(double x) {
  return std::isfinite(x);
}
template <Doubles R>
bool finite(const R& x) {
  return std::ranges::all_of(x, [](double v) { return std::isfinite(v); });
}
template <class V, std::size_t N>
bool finite(const Interleaved<V, N>& x) {
  return std::ranges::all_of(x.seqs, [](const V* s) { return finite(*s); });
}

template <std::integral T>
void assign(T& x, const double* v) {
  x = static_cast<T>(v[0]);
}
inline void assign(double& x, const double* v) {
  x = v[0];
}
template <Doubles R>
void assign(R& x, const double* v) {  // a vector is sized
  std::copy_n(v, std::ranges::size(x), std::ranges::begin(x));
}
template <std::size_t N>
void assign(Interleaved<std::vector<double>, N>& x, const double* v) {
  for (std::size_t i = 0; i < x.seqs[0]->size(); ++i)
    for (std::size_t j = 0; j < N; ++j) (*x.seqs[j])[i] = v[i * N + j];
}
// The i-th of a comma-separated list ("" past its end).
inline std::string_view nth(std::string_view list, std::size_t i) {
  for (; i > 0; --i) {
    const auto comma = list.find(',');
    if (comma == std::string_view::npos) return {};
    list.remove_prefix(comma + 1);
  }
  return list.substr(0, list.find(','));
}
inline std::size_t list_size(std::string_view list) {
  return list.empty() ? 0 : 1 + static_cast<std::size_t>(std::count(list.begin(), list.end(), ','));
}
// Appends a field's column names for `count` values: its names in turn, "{}" replaced by the
// value's index among those of the same name.
inline void append_columns(std::string& h, const Columns& c, std::size_t count) {
  const std::string_view names(c.names), units(c.unit);
  const std::size_t n_names = list_size(names), n_units = list_size(units);
  for (std::size_t k = 0; k < count; ++k) {
    const std::string_view name = nth(names, k % n_names);
    const std::string_view unit = n_units > 1 ? nth(units, k % n_names) : units;
    if (!h.empty()) h += ',';
    const auto brace = name.find("{}");
    if (brace == std::string_view::npos) {
      h += name;
    } else {
      h += name.substr(0, brace);
      h += std::to_string(k / n_names);
      h += name.substr(brace + 2);
    }
    if (!unit.empty()) {
      h += '[';
      h += unit;
      h += ']';
    }
  }
}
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

// The CSV header of the sample `s` (its variable-length fields as sized): every column as
// name[unit] (name alone without a unit), comma-separated.
template <MessageFields S>
std::string csv_header(const S& s) {
  std::string h;
  auto visit = [&h](std::string_view, const auto& x, const Columns& c) {
    detail::append_columns(h, c, detail::count_of(x));
  };
  S::fields(visit, s);
  return h;
}
template <MessageFields S>
std::string csv_header() {
  return csv_header(S{});
}

// The integer columns' indices (recorded without a fraction; HDF5 integers).
template <MessageFields S>
std::vector<std::size_t> integer_columns(const S& s) {
  std::vector<std::size_t> out;
  std::size_t at = 0;
  auto visit = [&](std::string_view, const auto& x, const Columns&) {
    if constexpr (std::integral<std::remove_cvref_t<decltype(x)>>) out.push_back(at);
    at += detail::count_of(x);
  };
  S::fields(visit, s);
  return out;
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

// The number of columns of the sample `s` (its variable-length fields as sized).
template <MessageFields S>
std::size_t csv_values_count(const S& s) {
  std::size_t n = 0;
  auto visit = [&n](std::string_view, const auto& x, const Columns&) { n += detail::count_of(x); };
  S::fields(visit, s);
  return n;
}
template <MessageFields S>
std::size_t column_count() {
  return csv_values_count(S{});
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

// The sample `s` (its variable-length fields sized) from its row (values in column order).
template <MessageFields S>
void from_csv_values(const double* row, S& s) {
  std::size_t at = 0;
  auto visit = [&](std::string_view, auto& x, const Columns&) {
    detail::assign(x, row + at);
    at += detail::count_of(x);
  };
  S::fields(visit, s);
}
template <MessageFields S>
S from_csv_values(const double* row) {
  S s{};
  from_csv_values(row, s);
  return s;
}

}  // namespace heliflex

// A message's field list written once, as an X-macro LIST(F) that calls F(member, column names,
// unit) for each field in the IDL's order, gives the message both
//   fields(v, s):     v(name, s.member, Columns{names, unit}) per field (the list above), and
//   members(v, s, m): v(s.member, m.member()) per field, pairing each field with the accessor of
//                     the same name of another type M: the IDL type, whose conversions follow
//                     from it (heliflex/dds/convert.hpp).
// In the message struct: HELIFLEX_MESSAGE_FIELDS(LIST).
#define HELIFLEX_FIELD_VISIT_(member, names, unit) \
  v(#member, s.member, ::heliflex::Columns{names, unit});
#define HELIFLEX_FIELD_PAIR_(member, names, unit) v(s.member, m.member());
#define HELIFLEX_MESSAGE_FIELDS(LIST)     \
  template <class V, class S>             \
  static void fields(V& v, S& s) {        \
    LIST(HELIFLEX_FIELD_VISIT_)           \
  }                                       \
  template <class V, class S, class M>    \
  static void members(V& v, S& s, M& m) { \
    LIST(HELIFLEX_FIELD_PAIR_)            \
  }
