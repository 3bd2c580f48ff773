#pragma once
//! Ctrl-C and SIGTERM during `graspctl campaign run`: the flags the handler sets (lock-free) and
//! the guard that installs the handler for the length of a run. A first signal stops the run after
//! the trials in progress (and, while a real hand's fingers move or from the operator's go on, is
//! an emergency stop); a second ends the simulated trials in progress at once, unstored; a third
//! quits there and then.

#include <atomic>
#include <csignal>

namespace graspctl {

//! Exit status of a run that Ctrl-C (or SIGTERM) stopped early: 128 + SIGINT, as shells report it.
inline constexpr int kExitInterrupted = 130;

//! Set by the first signal: the run stops after the trials in progress.
extern std::atomic<bool> g_stop;
//! Set by a second signal: the simulated trials in progress end at their next cycle, unstored.
extern std::atomic<bool> g_abort;
//! On a real hand: the fingers are closing or squeezing now.
extern std::atomic<bool> g_hand_moving;
//! On a real hand: the operator has given the go and the trial has not yet run a closing cycle.
extern std::atomic<bool> g_closing_ordered;
//! The emergency-stop flag of the real-hand trial.
extern std::atomic<bool> g_emergency_stop;

//! Installs the stop handlers for SIGINT and SIGTERM (clearing every flag) and restores the old
//! ones when it goes.
class StopSignals {
 public:
  StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

//! Ctrl-C and SIGTERM during a command that reads the database (query, summary, export, campaign
//! list and show): the first interrupts the statement running (interrupt_open_databases), so that
//! the command unwinds, closes the database as ever (no -wal or -shm left behind) and exits 130;
//! an output not yet written is not written (stop_outputs_on). A second quits there and then.
//! Restores the old handlers when it goes.
class ReadSignals {
 public:
  ReadSignals();
  ReadSignals(const ReadSignals&) = delete;
  ReadSignals& operator=(const ReadSignals&) = delete;
  ~ReadSignals();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace graspctl
