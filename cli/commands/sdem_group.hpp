// The shared `smear sdem` sub-command group. Files in cli/commands/ that add an `sdem`
// sub-command (settle, biaxial, plot-biaxial: sdem.cpp; run: the sandbox) call
// sdem_group(root), which creates the group on first call, so registration order does
// not matter.
#pragma once

#include <CLI/CLI.hpp>

namespace smear::cli {

CLI::App* sdem_group(CLI::App& root);

}  // namespace smear::cli
