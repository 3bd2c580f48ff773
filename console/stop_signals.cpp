#include "console/stop_signals.hpp"

#include <unistd.h>

#include "controller/errors.hpp"
#include "controller/output_file.hpp"
#include "storage/database.hpp"

namespace graspctl {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_abort{false};
std::atomic<bool> g_hand_moving{false};
std::atomic<bool> g_closing_ordered{false};
std::atomic<bool> g_emergency_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

namespace {

extern "C" void on_stop_signal(int) {
  // Ctrl-C while a real hand's fingers move, or from the go on, stops the hand at once
  if (g_hand_moving.load() || g_closing_ordered.load()) g_emergency_stop.store(true);
  if (!g_stop.exchange(true)) return;
  // a second Ctrl-C ends the trials in progress at once, unstored, and the run closes the
  // database as ever (no -wal or -shm left behind); a third quits there and then
  if (g_abort.exchange(true)) _exit(kExitInterrupted);
}

extern "C" void on_read_signal(int) {
  if (g_stop.exchange(true)) _exit(kExitInterrupted);
  interrupt_open_databases();
}

// installs handler for SIGINT and SIGTERM, keeping the old actions; restore() puts them back
void install(void (*handler)(int), struct sigaction& old_int, struct sigaction& old_term) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

void restore(const struct sigaction& old_int, const struct sigaction& old_term) {
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

}  // namespace

ReadSignals::ReadSignals() {
  g_stop = false;
  install(on_read_signal, old_int_, old_term_);
  stop_outputs_on(&g_stop);
}

ReadSignals::~ReadSignals() {
  stop_outputs_on(nullptr);
  restore(old_int_, old_term_);
}

StopSignals::StopSignals() {
  g_stop = false;
  g_abort = false;
  g_hand_moving = false;
  g_closing_ordered = false;
  g_emergency_stop = false;
  install(on_stop_signal, old_int_, old_term_);
}

StopSignals::~StopSignals() {
  restore(old_int_, old_term_);
}

}  // namespace graspctl
