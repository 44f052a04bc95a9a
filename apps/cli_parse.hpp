// How every program's main parses its command line: CLI11's parse, with one exit status for a bad
// option, 2 (docs: "bad options exit 2"), instead of CLI11's own codes (105, 106, 109...); --help
// and --version print and exit 0. Header-only (the mains link CLI11). Not RT-safe.
//
//   ADRC_CLI_PARSE(app, argc, argv);   // in main, where CLI11_PARSE would be
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace adrc::apps {

inline constexpr int kExitUsage = 2;

// nullopt: parsed, go on; else the status main returns (the message or help is printed).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace adrc::apps

#define ADRC_CLI_PARSE(app, argc, argv)                                                      \
  do {                                                                                       \
    if (const std::optional<int> adrc_cli_exit_ =                                            \
            ::adrc::apps::parse_command_line((app), (argc), (argv))) {                       \
      return *adrc_cli_exit_;                                                                \
    }                                                                                        \
  } while (false)
