#include "cluster/mpi_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>

namespace graspctl::cluster {
namespace {

// every message travels under one tag: its kind is in its header
constexpr int kTag = 0;

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw Error(
        "the MPI library does not allow threads beside the one that calls it "
        "(MPI_THREAD_FUNNELED); graspctl-mpi needs it to run trials in threads");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

MpiLink::~MpiLink() {
  for (auto& p : pending_)
    MPI_Wait(&p->request, MPI_STATUS_IGNORE);
}

void MpiLink::send(int to, std::vector<std::byte> bytes) {
  auto p = std::make_unique<Pending>();
  p->bytes = std::move(bytes);
  MPI_Isend(p->bytes.data(), static_cast<int>(p->bytes.size()), MPI_BYTE, to, kTag, MPI_COMM_WORLD,
            &p->request);
  pending_.push_back(std::move(p));
}

void MpiLink::progress() {
  std::erase_if(pending_, [](const std::unique_ptr<Pending>& p) {
    int done = 0;
    MPI_Test(&p->request, &done, MPI_STATUS_IGNORE);
    return done != 0;
  });
}

std::optional<Received> MpiLink::poll() {
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &arrived, &status);
  if (arrived == 0) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<std::byte> bytes(static_cast<std::size_t>(std::max(count, 0)));
  MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, kTag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  try {
    return Received{status.MPI_SOURCE, decode(bytes)};
  } catch (const MessageError& e) {
    throw MessageError(fmt::format("from rank {}: {}", status.MPI_SOURCE, e.what()));
  }
}

}  // namespace graspctl::cluster
