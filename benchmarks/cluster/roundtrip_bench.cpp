// A trial's round trip to another rank: rank 0's dispatcher hands TRIALS trivial trials (a
// canned result, no physics) to rank 1, IN_FLIGHT at a time, as the runner's threads do, and
// times each from the hand-off to its result: encoding, MPI_Isend, the worker's poll, decoding,
// its thread, and the same way back. That is what running a trial on another rank adds to it.
//   mpirun -n 2 build/benchmarks/cluster/bench_cluster_roundtrip [TRIALS [IN_FLIGHT]]
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "cluster/dispatcher.hpp"
#include "cluster/mpi_link.hpp"
#include "cluster/worker_rank.hpp"

namespace graspctl::cluster {
namespace {

using Clock = std::chrono::steady_clock;

void worker(MpiLink& link, int in_flight) {
  run_worker_rank(link, in_flight, [](const TrialSpec& spec, const std::atomic<bool>&) {
    TrialResult r;
    r.spec = spec;
    r.outcome = Outcome::kSuccess;
    return r;
  });
}

// the time of every trial [us]
std::vector<double> hand_out(Dispatcher& dispatcher, int trials, int in_flight) {
  std::vector<double> times;
  std::mutex mutex;
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(in_flight));
  const TrialFunction run = dispatcher.trial_function();
  for (int t = 0; t < in_flight; ++t)
    threads.emplace_back([&] {
      TrialSpec spec;
      spec.params = {{"grasp_stiffness", 110.0}};
      while (next.fetch_add(1) < trials) {
        const auto t0 = Clock::now();
        run(spec);
        const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        std::lock_guard lock(mutex);
        times.push_back(us);
      }
    });
  for (std::thread& t : threads)
    t.join();
  return times;
}

void rank0(MpiLink& link, int trials, int in_flight) {
  Dispatcher dispatcher(link, {{0, "", getpid(), 0}, {1, "", 0, in_flight}}, nullptr);
  link.send(1, encode_control(MessageKind::kStart));
  std::atomic<bool> finished{false};
  const std::atomic<bool> no_abort{false};
  std::vector<double> times;
  const auto t0 = Clock::now();
  std::thread client([&] {
    times = hand_out(dispatcher, trials, in_flight);
    finished = true;
    dispatcher.wake();
  });
  dispatcher.serve(finished, no_abort);
  client.join();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  link.send(1, encode_control(MessageKind::kStop));
  for (;;) {
    std::optional<Received> r = link.poll();
    if (r && r->message.kind == MessageKind::kBye) break;
    if (!r) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::sort(times.begin(), times.end());
  double sum = 0;
  for (double t : times)
    sum += t;
  const auto pct = [&](double p) {
    return times[static_cast<std::size_t>(p * (times.size() - 1))];
  };
  fmt::print(
      "{} trials, {} in flight: round trip mean {:.0f} us, median {:.0f} us, "
      "p10 {:.0f} us, p90 {:.0f} us; {:.0f} trials/s\n",
      times.size(), in_flight, sum / static_cast<double>(times.size()), pct(0.5), pct(0.1),
      pct(0.9), static_cast<double>(times.size()) / wall);
}

}  // namespace
}  // namespace graspctl::cluster

int main(int argc, char** argv) {
  graspctl::cluster::MpiSession session(argc, argv);
  const int trials = argc > 1 ? std::max(1, std::atoi(argv[1])) : 2000;
  const int in_flight = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  if (session.size() != 2) {
    if (session.rank() == 0) fmt::print(stderr, "run it on 2 ranks: mpirun -n 2 {}\n", argv[0]);
    return 2;
  }
  graspctl::cluster::MpiLink link;
  if (session.rank() == 0)
    graspctl::cluster::rank0(link, trials, in_flight);
  else
    graspctl::cluster::worker(link, in_flight);
  return 0;
}
