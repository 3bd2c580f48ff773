#pragma once
//! SIGINT and SIGTERM on rank 0, as the local runner takes them: the first stops the campaign
//! after the trials in progress (stop), the second ends them at once, unstored (abort), the third
//! quits there and then with status 130.

#include <atomic>
#include <csignal>

namespace graspctl::cluster {

//! Installs the handlers; the old ones come back when it goes.
class StopSignals {
 public:
  StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals();
  static const std::atomic<bool>& stop();
  static const std::atomic<bool>& abort();

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace graspctl::cluster
