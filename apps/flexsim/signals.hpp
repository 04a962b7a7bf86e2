#pragma once
// How flexsim answers the signals that would end it (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1,
// SIGUSR2, SIGALRM, SIGVTALRM, SIGXCPU, SIGPOLL, SIGPWR, the real-time signals), in every verb:
// - while no output holds rows (set-up, a pole search, an eigensolve, a verb that writes
//   nothing), at once: the temporary files are removed and a message says that nothing was
//   written; the process then dies of the signal (exit status 128 + n);
// - once an output holds rows, at the next row: stop_if_asked() throws Interruption there and
//   the verb keeps the rows (output_file.hpp); a second signal ends it at once, as above.
// SIGPIPE and SIGXFSZ are ignored: a closed pipe or the file-size limit (ulimit -f) then makes
// the write fail (EPIPE, EFBIG), which the verb reports as a write failure (exit 3).
#include <csignal>
#include <string>

namespace flexsim {

/// Installs the handlers, once at start-up. A signal ignored when flexsim started (a
/// background job of a script starts with SIGINT ignored) stays ignored.
void catch_signals();

/// Thrown at a row boundary when a signal asked to stop; unwinds to where the outputs are kept.
struct Interruption {
  int signal;
};

/// Throws Interruption when a signal arrived while an output held rows.
void stop_if_asked();

/// While it lives, the signals that would end flexsim wait (faults excepted): a file being
/// written whole (a sidecar, a sweep's task result) is then never cut, nor its temporary left.
class EndingSignalsHeld {
 public:
  EndingSignalsHeld();
  ~EndingSignalsHeld();
  EndingSignalsHeld(const EndingSignalsHeld&) = delete;
  EndingSignalsHeld& operator=(const EndingSignalsHeld&) = delete;

 private:
  sigset_t before_;
};

/// "SIGINT", "SIGHUP", … ("signal 40" for one without a name).
[[nodiscard]] std::string signal_name(int signal);

/// What the handler must know about the outputs (used by OutputFile).
namespace signal_state {
/// The handler removes `name` if it ends the process; returns the slot to forget.
int remember_temporary(const std::string& name);
void forget_temporary(int slot);
/// Between hold_rows() and release_rows() an output has rows to keep: a signal stops at the next row.
void hold_rows();
void release_rows();
/// An output is complete: a signal that ends the process later says so.
void completed();
}  // namespace signal_state

}  // namespace flexsim
