// smear: the command-line front end. It parses, validates, calls the libraries and writes;
// it owns the mapping of errors to exit codes (0 done, 2 bad input or usage, 1 internal).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "support/temporary_files.hpp"
#include "support/json_input.hpp"

namespace smear::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}
const char* version_string() { return SMEAR_VERSION; }
}  // namespace smear::cli

int main(int argc, char** argv) {
  using namespace smear::cli;
  // Standard input, output and error open: with one closed, the next file opened gets its
  // number and what is meant for stdout or stderr lands in it (a snapshot, a checkpoint;
  // review). A closed stdout becomes /dev/full, so that printing a result still fails
  // (exit 1, "standard output: write failed"); stdin and stderr become /dev/null.
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) >= 0 || errno != EBADF) continue;
    int opened = fd == 1 ? ::open("/dev/full", O_WRONLY) : -1;
    if (opened < 0) opened = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (opened >= 0 && opened != fd) {
      ::dup2(opened, fd);
      ::close(opened);
    }
  }
  // A closed pipe is a write error that every command reports (exit 1, temporaries removed),
  // not a silent death by SIGPIPE: `... 2>&1 | tee log` and Ctrl-C killed `sdem run` before
  // it could write its checkpoint (review). Children get it back at its default.
  ::signal(SIGPIPE, SIG_IGN);
  install_temporary_cleanup();  // a stop signal removes the outputs' temporaries
  CLI::App app{"smear: clay smear prediction along faults (Egholm et al., Mohr-Coulomb model)",
               "smear"};
  app.set_version_flag("--version", std::string("smear ") + SMEAR_VERSION);  // as `smear version`
  app.require_subcommand(1);
  auto& registry = command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return a.order < b.order; });
  for (const auto& entry : registry) entry.add(app);

  // An unknown command word gets its own message (CLI11 says only "A subcommand is
  // required"): `smear figures`, `smear sdem foo`.
  {
    // "predict, triangle, ...": the commands under one level
    auto command_names = [](CLI::App& level) {
      std::string names;
      for (CLI::App* sub : level.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
      return names;
    };
    CLI::App* level = &app;
    std::string path = "smear";
    for (int i = 1; i < argc && level->get_require_subcommand_min() > 0; ++i) {
      const std::string word = argv[i];
      if (word.empty() || word[0] == '-') break;
      CLI::App* next = nullptr;
      for (CLI::App* sub : level->get_subcommands({}))
        if (sub->get_name() == word) next = sub;
      const std::string names = command_names(*level);
      if (next == nullptr) {
        std::cerr << "smear: error: " << (path == "smear" ? std::string() : path + ": ")
                  << "unknown command '" << printable(word) << "' (commands: " << names << "; see " << path
                  << " --help)\n";
        return 2;
      }
      level = next;
      path += " " + word;
      if (i + 1 == argc && level->get_require_subcommand_min() > 0) {
        // `smear calibrate` alone: CLI11 says only "A subcommand is required"
        std::cerr << "smear: error: " << path << ": give one of its commands (" << command_names(*level) << "; see "
                  << path << " --help)\n";
        return 2;
      }
    }
    if (argc == 1) {
      std::cerr << "smear: error: give a command (" << command_names(app) << "; see smear --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help, --version: a text that did not arrive is a failure
      app.exit(e);
      std::cout.flush();
      if (!std::cout) {
        std::cerr << "smear: error: standard output: write failed\n";
        return 1;
      }
      return 0;
    }
    // the parser's own messages (a missing value, an unknown option) get the prefix every
    // other error has
    // name the command whose --help to read: the deepest sub-command parsed so far
    std::string command = "smear";
    for (const CLI::App* at = &app; at != nullptr;) {
      const auto subs = at->get_subcommands();
      at = subs.empty() ? nullptr : subs.front();
      if (at) command += " " + at->get_name();
    }
    std::cerr << "smear: error: " << printable(e.what()) << "\n(see `" << command << " --help`)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "smear: error: " << e.what() << "\n";
    return 2;
  } catch (const OutputError& e) {
    std::cerr << "smear: error: " << printable(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "smear: internal error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "smear: internal error: " << printable(e.what()) << "\n";
    return 1;
  }
  // A result printed to standard output that did not arrive (a full disk, a closed stdout)
  // is a failed run, not a silent success (helper qa).
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "smear: error: standard output: write failed\n";
    return 1;
  }
  return 0;
}
