// Temporary output files removed when the process is stopped by a signal. Every output is
// written to a temporary beside it and renamed into place (AtomicOutput, the figures'
// Canvas); a SIGINT or SIGTERM in between used to leave ".NAME.tmp-PID" files behind
// (helper qa). The registry is a fixed table that a signal handler can read.
#pragma once

#include <atomic>
#include <string>

namespace smear::cli {

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every registered temporary
/// and then die of the signal as before (default action, re-raised). A signal that is
/// ignored when smear starts (nohup, a script's `cmd &`) stays ignored. A command that
/// handles stop signals itself (calibrate run: calibrate::install_stop_handlers) installs
/// its own over these.
void install_temporary_cleanup();

/// For a command that stops at its next checkpoint (sdem run): the first SIGINT, SIGTERM or
/// SIGHUP sets `*flag`, records the signal (graceful_stop_signal) and writes `message` (a
/// string literal or other storage that outlives the handler) to stderr; a second one
/// removes the temporaries and dies at once, as install_temporary_cleanup's handlers do.
/// A signal ignored when smear started stays ignored.
void install_graceful_stop(std::atomic<bool>* flag, const char* message);
/// The signal that asked for the graceful stop, 0 when none has.
int graceful_stop_signal();
/// The signals ignored when smear started, among SIGINT, SIGTERM and SIGHUP (a script's
/// `cmd &` ignores SIGINT, nohup SIGHUP): their names, e.g. "SIGINT"; empty when none is.
std::string ignored_stop_signals();
/// Removes the registered temporaries and dies of `sig` (its default action), as if it had
/// not been caught: the end of a graceful stop, so a shell or a batch runner sees the signal.
[[noreturn]] void die_of_signal(int sig);

/// Registers `path` for removal on a signal; returns its slot for unregister_temporary, or
/// -1 when the table of 64 is full or the path is longer than 4095 bytes (the temporary is
/// then only removed by its owner).
int register_temporary(const std::string& path);
/// Forgets the slot register_temporary returned (after the temporary was renamed into place
/// or removed); -1 is ignored.
void unregister_temporary(int slot);

}  // namespace smear::cli
