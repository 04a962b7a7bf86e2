#include "signals.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <vector>

#include <signal.h>
#include <unistd.h>

namespace flexsim {

namespace {

// The handler may only touch these: lock-free atomics (a signal may arrive on any thread, and
// between any two instructions), fixed buffers, and write, unlink, raise.
constexpr int slots = 4;
char temporaries[slots][4096];
std::atomic<int> in_use[slots];  // a slot's name is complete before it is set
std::atomic<int> holding{0};     // outputs with rows to keep
std::atomic<int> complete{0};    // outputs complete under their names
std::atomic<int> stop{0};        // the signal that asked to stop at the next row
char names[NSIG][24];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

void say(const char* text) { (void)!::write(STDERR_FILENO, text, std::strlen(text)); }

extern "C" void on_signal(int signal)
{
  const int saved = errno;
  int none = 0;
  if (holding > 0 && stop.compare_exchange_strong(none, signal)) {
    say("\nflexsim: ");
    say(names[signal]);
    say(": stopping at the next output row (send the signal again to stop at once)\n");
    errno = saved;
    return;
  }
  for (int i = 0; i < slots; ++i)
    if (in_use[i]) ::unlink(temporaries[i]);
  say("\nflexsim: interrupted by ");
  say(names[signal]);
  say(holding > 0 ? ": stopped at once; the rows so far are not kept\n"
      : complete  ? ": stopped at once; the outputs already complete are kept\n"
                  : ": stopped at once; nothing was written\n");
  std::signal(signal, SIG_DFL);  // die of it: the exit status says which (128 + n)
  std::raise(signal);
}

}  // namespace

void catch_signals()
{
  std::vector<int> ending{SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGXCPU, SIGPOLL};
#ifdef SIGPWR
  ending.push_back(SIGPWR);
#endif
#ifdef SIGSTKFLT
  ending.push_back(SIGSTKFLT);
#endif
  for (int s = SIGRTMIN; s <= SIGRTMAX; ++s) ending.push_back(s);
  for (int s = 1; s < NSIG; ++s) {
    const char* abbreviation = ::sigabbrev_np(s);
    if (s >= SIGRTMIN && s <= SIGRTMAX) std::snprintf(names[s], sizeof names[s], "SIGRTMIN+%d", s - SIGRTMIN);
    else if (abbreviation) std::snprintf(names[s], sizeof names[s], "SIG%s", abbreviation);
    else std::snprintf(names[s], sizeof names[s], "signal %d", s);
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);  // one handler at a time: a second signal waits for the first's return
  for (int s : ending) sigaddset(&action.sa_mask, s);
  action.sa_flags = SA_RESTART;
  for (int s : ending) {
    struct sigaction before {};
    if (sigaction(s, nullptr, &before) == 0 && before.sa_handler == SIG_IGN) continue;
    sigaction(s, &action, nullptr);
  }
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

void stop_if_asked()
{
  if (const int signal = stop; signal != 0) throw Interruption{signal};
}

std::string signal_name(int signal) { return signal > 0 && signal < NSIG ? names[signal] : "a signal"; }

namespace signal_state {

int remember_temporary(const std::string& name)
{
  if (name.empty() || name.size() >= sizeof temporaries[0]) return -1;
  for (int i = 0; i < slots; ++i)
    if (in_use[i] == 0) {
      std::memcpy(temporaries[i], name.c_str(), name.size() + 1);
      in_use[i] = 1;
      return i;
    }
  return -1;
}

void forget_temporary(int slot)
{
  if (slot >= 0) in_use[slot] = 0;
}

void hold_rows() { ++holding; }
void release_rows() { --holding; }
void completed() { complete = 1; }

}  // namespace signal_state

EndingSignalsHeld::EndingSignalsHeld()
{
  sigset_t all;
  sigfillset(&all);
  for (const int fault : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP}) sigdelset(&all, fault);
  sigprocmask(SIG_BLOCK, &all, &before_);
}

EndingSignalsHeld::~EndingSignalsHeld() { sigprocmask(SIG_SETMASK, &before_, nullptr); }

}  // namespace flexsim
