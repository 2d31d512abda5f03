#include "heliflex/recorder.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "heliflex/errors.hpp"
#include "recorder_hdf5.hpp"

namespace heliflex {

CsvFile::CsvFile(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot open " + path + " for writing");
}
CsvFile::~CsvFile() {
  if (f_) std::fclose(f_);
}
void CsvFile::header(const std::string& line) {
  std::fputs(line.c_str(), f_);
  std::fputc('\n', f_);
  header_written_ = true;
}
void CsvFile::row(const std::string& line) {
  std::fputs(line.c_str(), f_);
  std::fputc('\n', f_);
}
void CsvFile::flush() {
  std::fflush(f_);
}

namespace {
// The recorder's number format: 17 significant digits (round-trip exact).
void append_number(std::string& line, double v) {
  fmt::format_to(std::back_inserter(line), "{:.17g}", v);
}
}  // namespace

void append_csv(std::string& line, double v) {
  line.push_back(',');
  append_number(line, v);
}

namespace {
std::string in_dir(const std::string& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  return (std::filesystem::path(dir) / name).string();
}
}  // namespace

namespace {
std::string recorded_topic_names() {
  std::string names;
  for (const char* n : kRecordedTopicNames) names += (names.empty() ? "" : ", ") + std::string(n);
  return names;
}
}  // namespace

std::string record_rate_help() {
  return "TOPIC=every:N: record only every N-th step of a topic (" + recorded_topic_names() +
         "); repeatable, default every step";
}

void parse_record_rate(const std::string& spec, const std::string& option, RecordRates& r) {
  long long* rate = nullptr;
  const auto eq = spec.find('=');
  for (std::size_t i = 0; i < kRecordedTopicNames.size(); ++i)
    if (eq != std::string::npos && spec.compare(0, eq, kRecordedTopicNames[i]) == 0)
      rate = &r.every[i];
  const std::string value = eq == std::string::npos ? "" : spec.substr(eq + 1);
  long long n = 0;
  std::size_t used = 0;
  if (rate && value.rfind("every:", 0) == 0) {
    try {
      n = std::stoll(value.substr(6), &used);
    } catch (const std::exception&) {
      used = 0;
    }
  }
  if (!rate || used == 0 || used != value.size() - 6 || n < 1 || n > 1000000)
    throw ConfigError("(command line)", option,
                      "'" + spec + "' is not allowed; TOPIC=every:N, TOPIC one of " +
                          recorded_topic_names() + ", N in [1, 1000000]");
  *rate = n;
}

RecordFormat parse_record_format(const std::string& text, const std::string& option) {
  if (text == "csv") return RecordFormat::kCsv;
  if (text == "hdf5") return RecordFormat::kHdf5;
  throw ConfigError("(command line)", option, "'" + text + "' is not allowed; one of: csv, hdf5");
}

void format_csv_row(const std::vector<double>& v, const std::vector<std::size_t>& integer_columns,
                    std::string& line) {
  line.clear();
  std::size_t next_int = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) line.push_back(',');
    if (next_int < integer_columns.size() && integer_columns[next_int] == i) {
      fmt::format_to(std::back_inserter(line), "{}", static_cast<long long>(v[i]));
      ++next_int;
    } else {
      append_number(line, v[i]);
    }
  }
}

TopicFile::TopicFile(RecordFormat format, const std::string& dir, const std::string& name,
                     Hdf5Recording* h5)
    : h5_(format == RecordFormat::kHdf5 ? h5 : nullptr), name_(name) {
  if (!h5_) csv_ = std::make_unique<CsvFile>(in_dir(dir, name + ".csv"));
}

void TopicFile::header(const std::string& columns, std::vector<std::size_t> integer_columns) {
  integer_columns_ = std::move(integer_columns);
  if (csv_)
    csv_->header(columns);
  else
    dataset_ = hdf5_create_dataset(*h5_, name_, columns, integer_columns_);
  header_written_ = true;
}

void TopicFile::row(const std::vector<double>& values) {
  if (csv_) {
    format_csv_row(values, integer_columns_, line_);
    csv_->row(line_);
  } else {
    hdf5_append_row(*h5_, dataset_, values);
  }
}

void TopicFile::flush() {
  if (csv_) csv_->flush();
}

namespace {
// A sample type whose columns do not depend on the model (no variable-length field).
template <class S>
bool fixed_columns() {
  bool fixed = true;
  auto visit = [&fixed](std::string_view, const auto& x, const Columns&) {
    if constexpr (
        requires { x.capacity(); } || requires { x.seqs; })
      fixed = false;
  };
  const S s{};
  S::fields(visit, s);
  return fixed;
}
}  // namespace

Recorder::Recorder(const std::string& dir, const RecordRates& rates, RecordFormat format)
    : dir_(dir),
      rates_(rates),
      h5_(format == RecordFormat::kHdf5 ? hdf5_open(in_dir(dir, "recording.h5")) : nullptr),
      status_(in_dir(dir, "service_status.csv")),
      last_flush_(std::chrono::steady_clock::now()) {
  files_.reserve(kRecordedTopicCount);
  for_each_recorded([&]<std::size_t I, class Sample>() {
    files_.emplace_back(format, dir, kRecordedTopicNames[I], h5_.get());
    // Fixed columns: the header now, so that a topic no sample reached still has one.
    if (fixed_columns<Sample>()) files_.back().header(csv_header<Sample>());
  });
  status_.header("service,instance,state,step,t[s],heartbeat,message");
}

void Recorder::status(const std::string& service, const std::string& instance,
                      const std::string& state, long long step, double t,
                      unsigned long long heartbeat, const std::string& message) {
  std::string msg = message;
  for (char& ch : msg)
    if (ch == ',' || ch == '\n') ch = ';';
  status_.row(
      fmt::format("{},{},{},{},{:.17g},{},{}", service, instance, state, step, t, heartbeat, msg));
}

void Recorder::flush() {
  for (TopicFile& f : files_) f.flush();
  if (h5_) hdf5_flush(*h5_);
  status_.flush();
  last_flush_ = std::chrono::steady_clock::now();
}

bool parse_csv_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  const char* p = line.c_str();
  while (true) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(p, &end);
    if (end == p || errno != 0 || !std::isfinite(x)) return false;
    out.push_back(x);
    if (*end == '\0') return true;
    if (*end != ',') return false;
    p = end + 1;
  }
}

std::vector<ControlSample> read_controls_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "(file)", "cannot be read (a run folder's controls.csv)");
  std::string line;
  const std::string header = csv_header<ControlSample>();
  if (!std::getline(in, line) || line != header)
    throw ConfigError(file, "line 1", "not a controls.csv: the header must be " + header);
  std::vector<ControlSample> rows;
  long long n = 1;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = "line " + std::to_string(n);
    std::vector<double> v;
    if (!parse_csv_numbers(line, v) || v.size() != column_count<ControlSample>() ||
        v[0] != std::floor(v[0]) || v[0] < 0 || v[0] > 1e15)
      throw ConfigError(file, where,
                        fmt::format("expected a step and {} finite numbers separated by commas",
                                    column_count<ControlSample>() - 1));
    const auto step = static_cast<long long>(v[0]);
    if (step != static_cast<long long>(rows.size()))
      throw ConfigError(file, where,
                        fmt::format("step {} where step {} was due (steps 0, 1, 2, ... in order)",
                                    step, rows.size()));
    rows.push_back(from_csv_values<ControlSample>(v.data()));
  }
  return rows;
}

void Recorder::maybe_flush() {
  if (std::chrono::steady_clock::now() - last_flush_ > std::chrono::milliseconds(200)) flush();
}

}  // namespace heliflex
