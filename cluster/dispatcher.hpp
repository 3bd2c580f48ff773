#pragma once
//! Rank 0's side of the trials: the trial function that the campaign runner (trials/runner.hpp)
//! calls from its worker threads hands each trial to a free slot (one of rank 0's own threads, or
//! a thread of another rank, which gets the trial as a message and sends its result back), and
//! the loop on the MPI thread that sends those trials and receives the results. The runner does
//! everything else as for a local run: the claims, the transactions, the heartbeat, the progress.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cluster/mpi_link.hpp"
#include "cluster/rank_info.hpp"
#include "trials/runner.hpp"

namespace graspctl::cluster {

class Dispatcher {
 public:
  //! ranks: every rank, rank 0 first, with its jobs; local runs rank 0's trials in the calling
  //! thread.
  Dispatcher(MpiLink& link, std::vector<RankInfo> ranks, TrialFunction local);
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  //! Every rank's slots together: the runner's worker count.
  int slots() const;
  //! The trial function for the runner: thread-safe; blocks until the trial's result is back.
  //! A trial that threw on its rank throws here (ConfigError for bad input).
  TrialFunction trial_function();
  //! The MPI loop, on the thread that initialised MPI: sends queued trials to ranks with a free
  //! slot, receives results, until finished turns true (the runner has returned). Sends kAbort
  //! once to every rank when abort turns true. An error of its own (a message that does not
  //! decode) fails every trial in progress and every later one with that error, and it goes on
  //! until finished.
  void serve(const std::atomic<bool>& finished, const std::atomic<bool>& abort);
  //! Wakes serve() (after setting its finished flag).
  void wake();
  //! Every rank with its counts, rank 0 first.
  std::vector<RankInfo> ranks() const;

 private:
  struct Job {
    std::uint64_t sequence = 0;
    TrialSpec spec;
    std::optional<TrialResult> result;
    std::exception_ptr error;
  };
  TrialResult run(const TrialSpec& spec);
  TrialResult run_here(const TrialSpec& spec, std::unique_lock<std::mutex>& lock);
  void hand_out();                                                  // mutex_ held
  void receive(const Received& r);                                  // mutex_ held
  std::shared_ptr<Job> take_job(std::uint64_t sequence, int from);  // mutex_ held
  void fail_all(std::exception_ptr error);                          // mutex_ held

  MpiLink& link_;
  TrialFunction local_;
  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable answered_;
  std::condition_variable queued_;
  std::vector<RankInfo> ranks_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::map<std::uint64_t, std::pair<int, std::shared_ptr<Job>>> in_flight_;
  std::uint64_t next_sequence_ = 1;
  //! the MPI loop failed (a message that did not decode): every trial handed out, queued or still
  //! to come throws this, so that the runner stops as after a failed trial
  std::exception_ptr broken_;
};

}  // namespace graspctl::cluster
