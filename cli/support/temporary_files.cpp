#include "support/temporary_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

namespace smear::cli {
namespace {

constexpr std::size_t kSlots = 64, kPathBytes = 4096;
// slot states: 0 free, 1 being written, 2 holds a path
std::array<std::atomic<int>, kSlots> state{};
std::array<std::array<char, kPathBytes>, kSlots> paths{};

// C++ linkage: an extern "C" name is one global symbol whatever its namespace (the same
// lesson as calibrate/src/process.cpp's handler).
void remove_temporaries_and_die(int sig) {
  for (std::size_t i = 0; i < kSlots; ++i)
    if (state[i].load(std::memory_order_acquire) == 2) ::unlink(paths[i].data());
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

std::atomic<bool>* stop_flag = nullptr;
std::atomic<int> stop_signal{0};
const char* stop_message = "";
std::size_t stop_message_bytes = 0;

void request_graceful_stop(int sig) {
  int none = 0;
  if (stop_signal.compare_exchange_strong(none, sig)) {
    if (stop_flag) stop_flag->store(true);
    if (stop_message_bytes > 0) {
      const ssize_t written = ::write(2, stop_message, stop_message_bytes);
      (void)written;  // nothing to do about a closed stderr in a handler
    }
    return;
  }
  remove_temporaries_and_die(sig);  // the second signal: at once
}

bool ignored_at_start(int sig) {
  struct sigaction before {};
  return ::sigaction(sig, nullptr, &before) == 0 && before.sa_handler == SIG_IGN;
}

}  // namespace

void install_graceful_stop(std::atomic<bool>* flag, const char* message) {
  stop_flag = flag;
  stop_message = message ? message : "";
  stop_message_bytes = std::strlen(stop_message);
  struct sigaction sa {};
  sa.sa_handler = request_graceful_stop;
  sigemptyset(&sa.sa_mask);
  // the run goes on after the first signal: a write or wait it interrupted is restarted
  // (without it a progress line blocked on a full pipe failed with EINTR; review)
  sa.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    if (ignored_at_start(sig)) continue;
    ::sigaction(sig, &sa, nullptr);
  }
}

int graceful_stop_signal() { return stop_signal.load(); }

std::string ignored_stop_signals() {
  std::string names;
  for (const auto& [sig, name] : {std::pair{SIGINT, "SIGINT"}, {SIGTERM, "SIGTERM"}, {SIGHUP, "SIGHUP"}})
    if (ignored_at_start(sig)) names += (names.empty() ? "" : ", ") + std::string(name);
  return names;
}

void die_of_signal(int sig) {
  remove_temporaries_and_die(sig);
  std::_Exit(128 + sig);  // not reached: the default action of a stop signal ends the process
}

void install_temporary_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_die;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    // nohup ignores SIGHUP, `cmd &` in a script SIGINT: keep that (helper review)
    if (ignored_at_start(sig)) continue;
    ::sigaction(sig, &sa, nullptr);
  }
}

int register_temporary(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!state[i].compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;
    std::memcpy(paths[i].data(), path.c_str(), path.size() + 1);
    state[i].store(2, std::memory_order_release);
    return static_cast<int>(i);
  }
  return -1;
}

void unregister_temporary(int slot) {
  // by slot, never by comparing paths: another thread may be rewriting another slot
  if (slot < 0 || static_cast<std::size_t>(slot) >= kSlots) return;
  state[static_cast<std::size_t>(slot)].store(0, std::memory_order_release);
}

}  // namespace smear::cli
