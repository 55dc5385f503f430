// Sub-command registry of the `smear` tool.
//
// Each file in cli/commands/ defines one top-level sub-command and registers it with a
// static CommandRegistration object:
//
//   static smear::cli::CommandRegistration reg{"predict", 10, &add_predict_command};
//
// where add_predict_command(CLI::App& root) adds the sub-command, its options and its
// callback. Callbacks parse and validate input (throwing InputError for bad input), call
// the libraries and write outputs. Only main.cpp turns errors into exit codes:
// 0 done, 2 bad input or usage, 1 internal failure.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace smear::cli {

struct CommandEntry {
  std::string name;
  int order;  // position in `smear --help`
  std::function<void(CLI::App&)> add;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistration {
  CommandRegistration(std::string name, int order, std::function<void(CLI::App&)> add) {
    command_registry().push_back({std::move(name), order, std::move(add)});
  }
};

/// The version string printed by `smear --version` and written into provenance blocks.
const char* version_string();

}  // namespace smear::cli
