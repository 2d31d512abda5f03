// Records the topics of a run to CSV, one file per topic, with a header that carries units.
// Used by heliflex-monitor (from DDS samples) and heliflex-sim (in process), so that the two
// produce byte-comparable files. Numbers are written with 17 significant digits (round-trip
// exact for doubles). Files are flushed at least every `flush_interval` and on destruction.
#pragma once

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "heliflex/messages.hpp"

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
struct RecordRates {
  long long controls = 1, airframe_state = 1, rotor_loads = 1, rotor_state = 1, blade_loads = 1;
  bool operator==(const RecordRates&) const = default;
};
// Applies one "TOPIC=every:N" (TOPIC one of controls, airframe_state, rotor_loads, rotor_state,
// blade_loads; N 1 to 1000000) to `rates`; ConfigError naming `option` and the allowed values.
void parse_record_rate(const std::string& spec, const std::string& option, RecordRates& rates);

class CsvRecorder {
 public:
  explicit CsvRecorder(const std::string& dir, const RecordRates& rates = {});
  void controls(const ControlSample& c);
  void airframe(const AirframeSample& a);
  void rotor_loads(const RotorLoadsSample& l);
  void rotor_state(const RotorStateSample& s);
  void blade_loads(const BladeLoadsSample& b);
  // Service status and other slow topics are recorded by the monitor as free text rows.
  void status(const std::string& service, const std::string& instance, const std::string& state,
              long long step, double t, unsigned long long heartbeat, const std::string& message);
  void flush();
  void maybe_flush();  // flushes if the last flush is older than 200 ms
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  RecordRates rates_;
  CsvFile controls_, airframe_, loads_, rotor_state_, blade_loads_, status_;
  std::string line_;  // reused buffer
  std::chrono::steady_clock::time_point last_flush_;
};

// A CSV line of finite numbers separated by commas and nothing else, into `out`; false if not.
bool parse_csv_numbers(const std::string& line, std::vector<double>& out);

// The controls a run flew, read back from its controls.csv (controls.source: replay): every
// step from 0 in order, values exact (17 digits). ConfigError naming the file and line for
// anything else.
std::vector<ControlSample> read_controls_csv(const std::string& file);

}  // namespace heliflex
