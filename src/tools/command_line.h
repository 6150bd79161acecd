// What every command-line tool of the package shares: parsing with CLI11 under the package's
// exit codes (0 for --help, 2 for bad input).
#pragma once

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/tasks/task_file.h"
#include "pomdp_rl/tasks/tasks.h"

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

// Validators whose messages state the allowed values plainly.
// An integer >= minimum.
inline CLI::Validator at_least(long minimum) {
  const std::string allowed = "an integer >= " + std::to_string(minimum);
  return CLI::Validator(
      [minimum, allowed](std::string& text) -> std::string {
        // As every number the tools read: " 5", "5 ", "0x10" and "1e3" are refused alike.
        const auto value = base::strict_integer(text);
        if (!value || *value < minimum) return "must be " + allowed + ", got '" + text + "'";
        return "";
      },
      allowed);
}
// A seed: an integer in [0, 2^64 - 1] (a minus sign would wrap around to a huge seed).
inline CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        // As every number the tools read; beyond 2^64 - 1 refused, not capped.
        if (!base::strict_unsigned(text))
          return "must be an integer in [0, 2^64 - 1 = 18446744073709551615], got '" + text + "'";
        return "";
      },
      "SEED >= 0");
}

// A task: a registered name, or a task file (its content is checked when the task is built).
inline CLI::Validator task_value() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (tasks::is_task_file(text)) return "";
        for (const auto& name : tasks::task_names())
          if (name == text) return "";
        return "unknown task '" + text + "' (allowed: " + base::joined(tasks::task_names()) + ", or a task file .yaml)";
      },
      "TASK|FILE.yaml");
}

// An output file the tool is to write, checked before any work: its folder exists and takes a
// new file, and it is not itself a folder. Throws std::invalid_argument naming `option`.
inline void check_output_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) throw std::invalid_argument(option + ": " + path + " is a folder; give a file name");
  const fs::path folder = fs::absolute(path).parent_path();
  if (!fs::is_directory(folder))
    throw std::invalid_argument(option + ": " + path + ": its folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw std::invalid_argument(option + ": cannot write in " + folder.string() + ": " + std::strerror(errno));
}

// Runs a tool's body and turns what it throws into the package's exit codes: bad input
// (std::invalid_argument, whose message names the field) 2, any other error 1.
template <typename Body>
int run_tool(Body body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tools
}  // namespace pomdp_rl
