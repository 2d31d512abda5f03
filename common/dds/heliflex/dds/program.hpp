// One main() for the heliflex programs that join a domain (the role services, the supervisor, the
// monitor, the view, the bridge, the stick): the command line, logging, signals and exit codes
// (deploy/README.md "Exit codes") in one place.
#pragma once

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <string>

#include "heliflex/dds/service_base.hpp"
#include "heliflex/errors.hpp"

namespace heliflex::dds {

// Parses the command line (--help and --version: exit 0; an error: its message, exit 2), sets
// up logging as `log_name` at `log_level` (read after parsing: the option's variable) and the
// signal handlers, then returns body()'s exit code. A ConfigError from the body is logged and
// exits 2, any other exception is logged as an internal error and exits 4. `internal_prefix`:
// what such a log line starts with.
template <class Body>
int program_main(CLI::App& app, int argc, char** argv, const std::string& log_name,
                 const std::string& log_level, Body&& body,
                 const char* internal_prefix = "internal error: ") {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? exit_code::kOk : exit_code::kConfig;
  }
  setup_logging(log_name, log_level);
  install_signal_handlers();
  try {
    return body();
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return exit_code::kConfig;
  } catch (const std::exception& e) {
    spdlog::error("{}{}", internal_prefix, e.what());
    return exit_code::kInternal;
  }
}

}  // namespace heliflex::dds
