// Starting one child process and waiting for it (POSIX posix_spawn + waitpid): what the
// batch runner's callback uses to run `smear sdem run` for a case.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace smear::calibrate {

struct ProcessOptions {
  /// File that receives the child's stdout and stderr (truncated first); empty: inherit.
  std::filesystem::path log_file;
  /// Environment variables set (or replaced) in the child; the rest is inherited.
  std::vector<std::pair<std::string, std::string>> environment;
  /// Wall-clock limit [s]; the child gets SIGTERM, then SIGKILL 5 s later. 0: no limit.
  double timeout_s = 0.0;
};

struct ProcessResult {
  bool started = false;   ///< false when the program could not be started
  int exit_code = -1;     ///< the exit status when it exited normally, else -1
  int signal = 0;         ///< the signal that ended it, else 0
  bool timed_out = false;
  double wall_s = 0.0;
  std::string error;  ///< why it could not start
  bool ok() const { return started && exit_code == 0 && !timed_out; }
};

/// Runs argv[0] (a path, not searched in PATH) with argv[1..] and waits for it.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// "exit code 3", "killed by signal 9 (Killed)", "timed out after 60 s", "could not start ...".
std::string describe(const ProcessResult& r);

/// The last `max_bytes` of a text file (for failure messages); "" if it cannot be read.
std::string file_tail(const std::filesystem::path& path, std::size_t max_bytes = 2000);

/// The absolute path of the running executable (/proc/self/exe).
std::filesystem::path self_executable();

}  // namespace smear::calibrate
