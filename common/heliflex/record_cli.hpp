// `--record TOPIC=every:N` and `--format csv|hdf5`, the recording options of every program that
// records a run (heliflex-monitor, heliflex-sim; deploy/README.md "Run folder").
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "heliflex/recorder.hpp"

namespace heliflex {

struct RecordCli {
  std::vector<std::string> record;
  std::string format = "csv";

  void add(CLI::App& app) {
    app.add_option("--record", record, record_rate_help());
    app.add_option("--format", format,
                   "csv (a file per topic) or hdf5 (recording.h5; heliflex-report --to-csv "
                   "converts)")
        ->capture_default_str();
  }
  // After parsing; ConfigError naming --record or --format and what is allowed.
  RecordRates rates() const {
    RecordRates r;
    for (const std::string& spec : record) parse_record_rate(spec, "--record", r);
    return r;
  }
  RecordFormat record_format() const { return parse_record_format(format, "--format"); }
};

}  // namespace heliflex
