#pragma once
//! A rank other than 0: runs the trials rank 0 sends on its own threads, several at a time, and
//! sends each result back as soon as it is there. It never opens the database; everything a
//! trial needs is in its message.

#include <functional>
#include <string>

#include "cluster/mpi_link.hpp"
#include "sim/trial.hpp"

namespace graspctl::cluster {

//! Runs one trial on a worker rank; it ends the trial early (reason "stopped") once stop is set.
using RankTrialFunction =
    std::function<TrialResult(const TrialSpec& spec, const std::atomic<bool>& stop)>;

//! The worker's life after its hello: waits for kStart (or kStop: returns at once), then runs
//! every kTrial on one of jobs threads until kStop, which it answers with kBye once its threads
//! have ended. kAbort ends the trials in progress at once. A message it cannot decode, or one it
//! does not expect, throws MessageError (after its threads have ended).
void run_worker_rank(MpiLink& link, int jobs, const RankTrialFunction& run_trial);

}  // namespace graspctl::cluster
