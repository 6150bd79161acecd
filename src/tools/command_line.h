// What every command-line tool of the package shares: parsing with CLI11 under the package's
// exit codes (0 for --help, 2 for bad input).
#pragma once

#include <CLI/CLI.hpp>

namespace pomdp_rl {
namespace tools {

constexpr int kBadInput = 2;

// Parses the command line; returns -1 to go on, or the code the tool should exit with
// (after CLI11 printed the help or the error).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  return -1;
}

}  // namespace tools
}  // namespace pomdp_rl
