// Starting one child process and waiting for it (POSIX posix_spawn + waitpid): what the
// batch runner's callback uses to run `smear sdem run` for a case. A runner that must not
// leave its children behind when it is stopped installs the stop handlers below: SIGINT
// and SIGTERM are then forwarded to the running children, which are waited for.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace smear::calibrate {

struct ProcessOptions {
  /// File that receives the child's stdout and stderr, appended after a header line
  /// "=== <UTC time>: <command>" (so a re-run keeps the earlier attempts); empty: inherit.
  std::filesystem::path log_file;
  /// Environment variables set (or replaced) in the child; the rest is inherited.
  std::vector<std::pair<std::string, std::string>> environment;
  /// Wall-clock limit [s]; the child gets SIGTERM, then SIGKILL 120 s later (time for a
  /// `smear sdem run` to end its control step with a checkpoint). 0: no limit. The child
  /// starts with SIGPIPE at its default action.
  double timeout_s = 0.0;
  /// Start the child in a process group of its own (process group id = its pid), with
  /// SIGINT and SIGTERM at their default actions and no signal blocked, so that a forwarded
  /// stop signal reaches it and whatever it starts (a wrapper script's children). Use it
  /// together with install_stop_handlers(): a terminal's Ctrl-C then reaches the child only
  /// through the parent.
  bool own_process_group = false;
};

struct ProcessResult {
  bool started = false;   ///< false when the program could not be started
  int exit_code = -1;     ///< the exit status when it exited normally, else -1
  int signal = 0;         ///< the signal that ended it, else 0
  bool timed_out = false;
  /// The stop signal (SIGINT, SIGTERM or SIGHUP, see install_stop_handlers) that was forwarded to
  /// the child while it ran, or that kept it from being started; 0: none.
  int stop_signal = 0;
  double wall_s = 0.0;
  std::string error;  ///< why it could not start
  /// Size of ProcessOptions::log_file after this attempt's header line: where its own
  /// output begins (earlier attempts come before it).
  std::uintmax_t log_offset = 0;
  bool ok() const { return started && exit_code == 0 && !timed_out; }
};

/// Runs argv[0] (a path, not searched in PATH) with argv[1..] and waits for it. After
/// install_stop_handlers(), a stop signal received before the start keeps the child from
/// being started (started false), and each one received while it runs is sent on to it (to
/// its process group with own_process_group); the child is still waited for.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// From now on SIGINT, SIGTERM and SIGHUP (unless ignored, as under nohup) do not end this
/// process: they are recorded (see stop_signal) and run_process forwards them to its running
/// children. The caller starts no new work once stop_signal() is set and exits, by
/// convention with 128 + the signal, after its children are done. Idempotent; async-signal-safe handlers (sigaction, SA_RESTART).
void install_stop_handlers();

/// The last SIGINT, SIGTERM or SIGHUP received since install_stop_handlers(); 0 if none.
int stop_signal();

/// "SIGINT", "SIGTERM", else "signal N".
std::string signal_name(int signal);

/// "exit code 3", "killed by signal 9 (Killed)", "timed out after 60 s", "could not start ...".
std::string describe(const ProcessResult& r);

/// The last `max_bytes` of a text file from byte `from` on (for failure messages: from a
/// ProcessResult's log_offset, the attempt's own output); "" if it cannot be read.
std::string file_tail(const std::filesystem::path& path, std::size_t max_bytes = 2000,
                      std::uintmax_t from = 0);

/// The absolute path of the running executable (/proc/self/exe).
std::filesystem::path self_executable();

}  // namespace smear::calibrate
