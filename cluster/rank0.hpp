#pragma once
//! Rank 0 of an MPI campaign: gathers the other ranks' hellos, stores the plan (or resumes it),
//! runs the campaign through the local runner with the dispatcher's trial function while its
//! main thread serves the other ranks, then stops them and reports.

#include <ostream>

#include "cluster/mpi_campaign.hpp"
#include "cluster/mpi_link.hpp"

namespace graspctl::cluster {

//! Rank 0's part; returns its exit status (see run_mpi_campaign). Bad input is reported on err
//! and every other rank is stopped before anything is stored. Throws MessageError when a rank's
//! hello does not decode (another layout, another program).
int run_rank0(const MpiSession& session, MpiLink& link, const MpiRunOptions& options,
              std::ostream& out, std::ostream& err);

}  // namespace graspctl::cluster
