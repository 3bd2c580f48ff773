#pragma once
//! The MPI side of a campaign across machines: the MPI session of the process and whole messages
//! (cluster/messages.hpp) between ranks of MPI_COMM_WORLD. Only the thread that initialised MPI
//! calls these (MPI_THREAD_FUNNELED); the trial threads never touch MPI. Receiving polls
//! (MPI_Iprobe) instead of blocking: Open MPI's blocking calls spin on a core, which the trials
//! need.

#include <mpi.h>

#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "cluster/messages.hpp"

namespace graspctl::cluster {

//! MPI_Init_thread (funneled) in the constructor, MPI_Finalize in the destructor.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession();
  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  //! How many ranks of the job run on this rank's node (MPI_COMM_TYPE_SHARED).
  int ranks_on_this_node() const noexcept { return local_size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
  int local_size_ = 1;
};

//! A message received, with the rank it came from.
struct Received {
  int from = 0;
  Message message;
};

//! Sends and receives whole messages; sends do not block (MPI_Isend, the bytes kept until the
//! send completes), so that two ranks sending to each other at once never wait for each other.
class MpiLink {
 public:
  MpiLink() = default;
  MpiLink(const MpiLink&) = delete;
  MpiLink& operator=(const MpiLink&) = delete;
  //! Completes the sends still pending (MPI_Wait).
  ~MpiLink();
  void send(int to, std::vector<std::byte> bytes);
  //! The next message that has arrived from any rank, if one has; throws MessageError naming the
  //! rank for one that does not decode.
  std::optional<Received> poll();
  //! Releases the sends that have completed.
  void progress();

 private:
  struct Pending {
    std::vector<std::byte> bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::vector<std::unique_ptr<Pending>> pending_;
};

}  // namespace graspctl::cluster
