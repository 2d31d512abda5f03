// `--validate FILE` and `--print-schema TYPE` for every heliflex program that reads a
// configuration file. Both act as soon as they are parsed and end the program: 0 when the file is
// valid (or the schema printed), 2 with the error naming file, key and allowed range.
#pragma once

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "heliflex/config_check.hpp"
#include "heliflex/errors.hpp"
#include "heliflex/schema.hpp"

namespace heliflex {

inline void add_config_tools(CLI::App& app) {
  app.add_option_function<std::string>(
         "--validate",
         [](const std::string& file) {
           try {
             const ConfigCheck c = validate_config_file(file);
             std::string with;
             for (const auto& f : c.files) with += (with.empty() ? "" : ", ") + f;
             fmt::print("{}: valid {} file{}\n", file, c.type,
                        with.empty() ? "" : " (checked with " + with + ")");
           } catch (const ConfigError& e) {
             fmt::print(stderr, "{}\n", e.what());
             throw CLI::RuntimeError(exit_code::kConfig);
           }
           throw CLI::Success();
         },
         "check a scenario, aircraft, blade or stick mapping file (the type from its keys; a "
         "scenario with every file it names) and exit: 0 valid, 2 not")
      ->type_name("FILE")
      ->trigger_on_parse();
  app.add_option_function<std::string>(
         "--print-schema",
         [](const std::string& type) {
           fmt::print("{}\n", schema_named(type)->json_schema().dump(2));
           throw CLI::Success();
         },
         "print the JSON Schema of a file type and exit")
      ->type_name("scenario|aircraft|blade|stick")
      ->check(CLI::IsMember(schema_names()))
      ->trigger_on_parse();
}

}  // namespace heliflex
