#include "cluster/stop_signals.hpp"

#include <unistd.h>

namespace graspctl::cluster {
namespace {

constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
std::atomic<bool> g_abort{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int) {
  if (!g_stop.exchange(true)) return;
  if (g_abort.exchange(true)) _exit(kExitInterrupted);
}

}  // namespace

StopSignals::StopSignals() {
  g_stop = false;
  g_abort = false;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>& StopSignals::stop() {
  return g_stop;
}

const std::atomic<bool>& StopSignals::abort() {
  return g_abort;
}

}  // namespace graspctl::cluster
