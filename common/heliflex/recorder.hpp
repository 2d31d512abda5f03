// Records the topics of a run to CSV, one file per topic, with a header that carries units, or
// to one HDF5 file (RecordFormat).
// Used by heliflex-monitor (from DDS samples) and heliflex-sim (in process), so that the two
// produce byte-comparable files. Numbers are written with 17 significant digits (round-trip
// exact for doubles). Files are flushed at least every `flush_interval` and on destruction.
#pragma once

#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "heliflex/messages.hpp"
#include "heliflex/topic_list.hpp"

namespace heliflex {

// Appends ",v" with 17 significant digits (the recorder's number format) to a CSV line.
void append_csv(std::string& line, double v);
template <class Values>
void append_csv_all(std::string& line, const Values& values) {
  for (double v : values) append_csv(line, v);
}

class CsvFile {
 public:
  CsvFile(const std::string& path);
  ~CsvFile();
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  bool header_written() const { return header_written_; }
  void header(const std::string& line);
  void row(const std::string& line);
  void flush();

 private:
  std::FILE* f_ = nullptr;
  bool header_written_ = false;
};

// Which steps of each recorded topic are written: a step k is written when k % every == 0 (so
// that every recorder of a run, in process or distributed, keeps the same rows). The blade
// loads of a kept step are written for every blade. Default: every step of every topic.
// The recorded lockstep topics, by the names of their files (NAME.csv) and HDF5 datasets (/NAME),
// in the topic list's order (topic_list.hpp).
inline constexpr auto kRecordedTopicNames = [] {
  std::array<const char*, kRecordedTopicCount> names{};
  for (std::size_t i = 0; i < kRecordedTopicCount; ++i) names[i] = kRecordedTopics[i].file;
  return names;
}();
struct RecordRates {
  RecordRates() { every.fill(1); }
  std::array<long long, kRecordedTopicCount> every;  // by recorded_index
  template <class Sample>
  long long of() const {
    return every[recorded_index<Sample>];
  }
  bool operator==(const RecordRates&) const = default;
};
// Applies one "TOPIC=every:N" (TOPIC one of kRecordedTopicNames; N 1 to 1000000) to `rates`;
// ConfigError naming `option` and the allowed values.
void parse_record_rate(const std::string& spec, const std::string& option, RecordRates& rates);
// The --record option's help: "TOPIC=every:N: ... (controls, airframe_state, ...)".
std::string record_rate_help();

// How a recorder writes the lockstep topics: one CSV file per topic, or one HDF5 file
// (recording.h5) with a dataset per topic (recorder_hdf5.cpp). service_status.csv is CSV in both.
enum class RecordFormat { kCsv, kHdf5 };
// "csv" or "hdf5"; ConfigError naming `option` otherwise.
RecordFormat parse_record_format(const std::string& text, const std::string& option);

class Hdf5Recording;  // recorder_hdf5.cpp
struct Hdf5RecordingDeleter {
  void operator()(Hdf5Recording* h) const;
};
using Hdf5RecordingPtr = std::unique_ptr<Hdf5Recording, Hdf5RecordingDeleter>;

// One recorded topic: its columns (the CSV header, units in brackets), then rows of numbers;
// `integer_columns` are written as integers (step, blade). CSV rows are written as before
// (17 significant digits); HDF5 rows go to the topic's dataset.
class TopicFile {
 public:
  TopicFile(RecordFormat format, const std::string& dir, const std::string& name,
            Hdf5Recording* h5);
  bool header_written() const { return header_written_; }
  void header(const std::string& columns, std::vector<std::size_t> integer_columns = {0});
  void row(const std::vector<double>& values);
  void flush();

 private:
  std::unique_ptr<CsvFile> csv_;
  Hdf5Recording* h5_ = nullptr;
  int dataset_ = -1;
  std::string name_, line_;
  std::vector<std::size_t> integer_columns_;
  bool header_written_ = false;
};

// A CSV row of `values` as the recorder writes it (integer columns as integers, the others with
// 17 significant digits), into `line` (cleared first).
void format_csv_row(const std::vector<double>& values,
                    const std::vector<std::size_t>& integer_columns, std::string& line);

class Recorder {
 public:
  explicit Recorder(const std::string& dir, const RecordRates& rates = {},
                    RecordFormat format = RecordFormat::kCsv);
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  // Records a sample of a recorded topic (topic_list.hpp) if its step is kept (RecordRates).
  // A topic's header comes from its field list: when the recorder opens for a topic of fixed
  // columns, from its first sample for one whose columns the model sizes (rotor state, blades).
  template <class Sample>
  void record(const Sample& s) {
    constexpr std::size_t i = recorded_index<Sample>;
    if (s.step % rates_.every[i] != 0) return;
    TopicFile& f = files_[i];
    if (!f.header_written()) f.header(csv_header(s), integer_columns(s));
    csv_values(s, row_);
    f.row(row_);
  }
  // Service status and other slow topics are recorded by the monitor as free text rows.
  void status(const std::string& service, const std::string& instance, const std::string& state,
              long long step, double t, unsigned long long heartbeat, const std::string& message);
  void flush();
  void maybe_flush();  // flushes if the last flush is older than 200 ms
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  RecordRates rates_;
  Hdf5RecordingPtr h5_;
  std::vector<TopicFile> files_;  // by recorded_index
  CsvFile status_;
  std::vector<double> row_;  // reused buffer
  std::chrono::steady_clock::time_point last_flush_;
};

// Writes the CSV files of an HDF5 recording (RUN/recording.h5) into out_dir, byte-identical to
// what the CSV recorder writes for the same run. ConfigError naming the file for anything that is
// not a heliflex recording.
void hdf5_to_csv(const std::string& h5_file, const std::string& out_dir);

// A CSV line of finite numbers separated by commas and nothing else, into `out`; false if not.
bool parse_csv_numbers(const std::string& line, std::vector<double>& out);

// The controls a run flew, read back from its controls.csv (controls.source: replay): every
// step from 0 in order, values exact (17 digits). ConfigError naming the file and line for
// anything else.
std::vector<ControlSample> read_controls_csv(const std::string& file);

}  // namespace heliflex
