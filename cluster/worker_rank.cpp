#include "cluster/worker_rank.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "controller/errors.hpp"

namespace graspctl::cluster {
namespace {

constexpr auto kPollInterval = std::chrono::microseconds(500);

// The trials of one worker rank: a queue that its threads take from and an outbox of encoded
// answers that the MPI thread sends.
class WorkerRank {
 public:
  WorkerRank(MpiLink& link, const RankTrialFunction& run_trial)
      : link_(link), run_trial_(run_trial) {}
  WorkerRank(const WorkerRank&) = delete;
  WorkerRank& operator=(const WorkerRank&) = delete;
  ~WorkerRank() { end_threads(); }

  void run(int jobs);

 private:
  bool wait_for_start();
  bool handle(const Received& r);  // false on kStop
  void send_answers();
  void trial_thread();
  void end_threads();

  MpiLink& link_;
  const RankTrialFunction& run_trial_;
  std::atomic<bool> abort_{false};
  std::mutex mutex_;  // guards the queues and quit_
  std::condition_variable work_;
  std::condition_variable answered_;
  std::deque<std::pair<std::uint64_t, TrialSpec>> todo_;
  std::deque<std::vector<std::byte>> outbox_;
  bool quit_ = false;
  std::vector<std::thread> threads_;
};

void WorkerRank::trial_thread() {
  for (;;) {
    std::pair<std::uint64_t, TrialSpec> job;
    {
      std::unique_lock lock(mutex_);
      work_.wait(lock, [&] { return quit_ || !todo_.empty(); });
      if (quit_) return;
      job = std::move(todo_.front());
      todo_.pop_front();
    }
    std::vector<std::byte> answer;
    try {
      answer = encode_result(job.first, run_trial_(job.second, abort_));
    } catch (const ConfigError& e) {
      answer = encode_trial_error(job.first, {true, e.what()});
    } catch (const std::exception& e) {
      answer = encode_trial_error(job.first, {false, e.what()});
    }
    std::lock_guard lock(mutex_);
    outbox_.push_back(std::move(answer));
    answered_.notify_all();
  }
}

void WorkerRank::end_threads() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  abort_ = true;
  work_.notify_all();
  for (std::thread& t : threads_)
    t.join();
  threads_.clear();
}

bool WorkerRank::wait_for_start() {
  for (;;) {
    if (std::optional<Received> r = link_.poll()) {
      if (r->message.kind == MessageKind::kStart) return true;
      if (r->message.kind == MessageKind::kStop) return false;
      throw MessageError(fmt::format("rank {} sent a {} message before the start", r->from,
                                     to_string(r->message.kind)));
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

bool WorkerRank::handle(const Received& r) {
  switch (r.message.kind) {
    case MessageKind::kTrial: {
      std::lock_guard lock(mutex_);
      todo_.emplace_back(r.message.sequence, std::get<TrialSpec>(r.message.body));
      work_.notify_one();
      return true;
    }
    case MessageKind::kAbort:
      abort_ = true;
      return true;
    case MessageKind::kStop:
      return false;
    default:
      throw MessageError(fmt::format("rank {} sent a {} message to a worker rank", r.from,
                                     to_string(r.message.kind)));
  }
}

void WorkerRank::send_answers() {
  std::deque<std::vector<std::byte>> out;
  {
    std::lock_guard lock(mutex_);
    out.swap(outbox_);
  }
  for (auto& bytes : out)
    link_.send(0, std::move(bytes));
}

void WorkerRank::run(int jobs) {
  if (!wait_for_start()) return;
  for (int i = 0; i < jobs; ++i)
    threads_.emplace_back([this] { trial_thread(); });
  for (;;) {
    bool any = false;
    while (std::optional<Received> r = link_.poll()) {
      any = true;
      if (!handle(*r)) {
        // rank 0 stops only when it waits for no result of ours
        end_threads();
        return;
      }
    }
    send_answers();
    link_.progress();
    if (!any) {
      std::unique_lock lock(mutex_);
      answered_.wait_for(lock, kPollInterval, [&] { return !outbox_.empty(); });
    }
  }
}

}  // namespace

void run_worker_rank(MpiLink& link, int jobs, const RankTrialFunction& run_trial) {
  {
    WorkerRank worker(link, run_trial);
    worker.run(jobs);
  }
  link.send(0, encode_control(MessageKind::kBye));
}

}  // namespace graspctl::cluster
