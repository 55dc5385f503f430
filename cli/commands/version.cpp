// `smear version`: prints the version and the library build configuration.
#include <iostream>

#include "commands.hpp"

namespace smear::cli {
namespace {

void add_version_command(CLI::App& root) {
  auto* cmd = root.add_subcommand("version", "Print the smear version");
  cmd->callback([] { std::cout << "smear " << version_string() << "\n"; });
}

CommandRegistration registration{"version", 100, &add_version_command};

}  // namespace
}  // namespace smear::cli
