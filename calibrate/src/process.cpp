#include "smear/calibrate/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <thread>

extern char** environ;

namespace smear::calibrate {

namespace {

// What the stop handlers record: lock-free atomics, so the handler is async-signal-safe.
std::atomic<int> g_stop_signal{0};
std::atomic<unsigned> g_stop_count{0};  // how many stop signals arrived (each is forwarded)
std::atomic<bool> g_handlers_installed{false};
// After a timeout's SIGTERM a case has this long before SIGKILL [s]: `smear sdem run` first
// finishes its control step and writes a checkpoint, which for the medium and paper presets
// takes tens of seconds (it was 5 s: such a case was always killed mid-step; review).
constexpr int kTermGraceS = 120;
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<unsigned>::is_always_lock_free);

// C++ linkage, so that the anonymous namespace keeps it internal (an extern "C" name is one
// global symbol whatever its namespace: a consumer's own record_stop_signal clashed with it
// at link time; found by helper qa). sigaction takes a C++ function as well.
void record_stop_signal(int sig) {
  g_stop_signal.store(sig);
  g_stop_count.fetch_add(1);
}

}  // namespace

void install_stop_handlers() {
  if (g_handlers_installed.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = &record_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A hangup stops the batch like SIGTERM (passed on to the running cases, which were left
  // running as orphans before; helper review), unless it is ignored (nohup).
  struct sigaction hup {};
  if (sigaction(SIGHUP, nullptr, &hup) == 0 && hup.sa_handler != SIG_IGN) sigaction(SIGHUP, &sa, nullptr);
}

int stop_signal() { return g_stop_signal.load(); }

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  if (signal == SIGHUP) return "SIGHUP";
  return "signal " + std::to_string(signal);
}

ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options) {
  using Clock = std::chrono::steady_clock;
  ProcessResult result;
  if (argv.empty()) {
    result.error = "no program given";
    return result;
  }
  // Environment: inherited, with overrides.
  std::map<std::string, std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : options.environment) env[k] = v;
  std::vector<std::string> env_strings;
  env_strings.reserve(env.size());
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = argv;
  std::vector<char*> argp;
  for (auto& s : args) argp.push_back(s.data());
  argp.push_back(nullptr);

  const bool stoppable = g_handlers_installed.load();
  if (stoppable && stop_signal() != 0) {
    result.stop_signal = stop_signal();
    result.error = "not started: stopped by " + signal_name(result.stop_signal);
    return result;
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = options.log_file.string();
  if (!log.empty()) {
    // Appended to, after a header line per attempt: a re-run used to truncate the log of the
    // attempt before it (modeller review). The header is best effort (a log that cannot be
    // written is the child's error to report).
    {
      std::ofstream header(log, std::ios::app);
      const std::time_t now = std::time(nullptr);
      std::tm utc{};
      gmtime_r(&now, &utc);  // the pool's threads call this at once: not std::gmtime's buffer
      char when[32];
      std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
      header << "=== " << when << ":";
      for (const auto& a : argv) header << " " << a;
      header << "\n";
    }
    std::error_code size_ec;
    const auto size = std::filesystem::file_size(log, size_ec);
    result.log_offset = size_ec ? 0 : size;
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // SIGPIPE at its default in every child: smear ignores it itself (cli/main.cpp), and an
  // ignored disposition would be inherited by the runner program.
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  short flags = POSIX_SPAWN_SETSIGDEF;
  if (options.own_process_group) {
    // Its own process group, SIGINT/SIGTERM at their defaults (an ignored disposition would be
    // inherited) and nothing blocked (a thread's mask would be inherited too).
    sigset_t none;
    sigemptyset(&none);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setsigmask(&attr, &none);
    flags |= POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK;
  }
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, flags);
  const auto t0 = Clock::now();
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argp[0], &actions, &attr, argp.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    result.error = "could not start " + argv[0] + ": " + std::strerror(rc);
    return result;
  }
  result.started = true;
  // Signals go to the child's process group when it has one (reaching its own children).
  const pid_t target = options.own_process_group ? -pid : pid;

  int status = 0;
  if (options.timeout_s <= 0.0 && !stoppable) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  } else {
    bool term_sent = false;
    Clock::time_point term_time;
    unsigned forwarded = 0;  // stop signals sent on so far (one arriving before the start too)
    for (;;) {
      const pid_t w = waitpid(pid, &status, WNOHANG);
      if (w == pid) break;
      if (w < 0 && errno != EINTR) break;
      if (stoppable) {
        const unsigned received = g_stop_count.load();
        if (received != forwarded) {
          result.stop_signal = stop_signal();
          kill(target, result.stop_signal);
          forwarded = received;
        }
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      if (options.timeout_s <= 0.0) {
        // no limit: only stop signals to forward
      } else if (!term_sent && elapsed > options.timeout_s) {
        kill(target, SIGTERM);
        term_sent = true;
        term_time = Clock::now();
        result.timed_out = true;
      } else if (term_sent && Clock::now() - term_time > std::chrono::seconds(kTermGraceS)) {
        kill(target, SIGKILL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string describe(const ProcessResult& r) {
  if (!r.started) return r.error;
  if (r.stop_signal != 0 && !r.timed_out)
    return "stopped by " + signal_name(r.stop_signal) + " (forwarded to it; " +
           (r.signal != 0 ? "killed by signal " + std::to_string(r.signal)
                          : "exit code " + std::to_string(r.exit_code)) + ")";
  if (r.timed_out) return "timed out after " + std::to_string(static_cast<long>(r.wall_s)) + " s";
  if (r.signal != 0)
    return "killed by signal " + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")";
  return "exit code " + std::to_string(r.exit_code);
}

std::string file_tail(const std::filesystem::path& path, std::size_t max_bytes, std::uintmax_t from) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff first = std::min<std::streamoff>(size, static_cast<std::streamoff>(from));
  const std::streamoff start = size - first > static_cast<std::streamoff>(max_bytes)
                                   ? size - static_cast<std::streamoff>(max_bytes)
                                   : first;
  in.seekg(start);
  std::string out(static_cast<std::size_t>(size - start), '\0');
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  return out;
}

std::filesystem::path self_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : p;
}

}  // namespace smear::calibrate
