#include "cluster/dispatcher.hpp"

#include <fmt/format.h>

#include <chrono>
#include <numeric>
#include <variant>

#include "controller/errors.hpp"

namespace graspctl::cluster {
namespace {

// how long the MPI loop sleeps when nothing happens: a result waits at most this long
constexpr auto kPollInterval = std::chrono::microseconds(500);

}  // namespace

Dispatcher::Dispatcher(MpiLink& link, std::vector<RankInfo> ranks, TrialFunction local)
    : link_(link), local_(std::move(local)), ranks_(std::move(ranks)) {}

int Dispatcher::slots() const {
  std::lock_guard lock(mutex_);
  return std::accumulate(ranks_.begin(), ranks_.end(), 0,
                         [](int n, const RankInfo& r) { return n + r.jobs; });
}

TrialFunction Dispatcher::trial_function() {
  return [this](const TrialSpec& spec) { return run(spec); };
}

std::vector<RankInfo> Dispatcher::ranks() const {
  std::lock_guard lock(mutex_);
  return ranks_;
}

void Dispatcher::wake() {
  std::lock_guard lock(mutex_);
  queued_.notify_all();
}

TrialResult Dispatcher::run_here(const TrialSpec& spec, std::unique_lock<std::mutex>& lock) {
  RankInfo& self = ranks_.front();
  ++self.busy;
  lock.unlock();
  TrialResult result;
  try {
    result = local_(spec);
  } catch (...) {
    lock.lock();
    --self.busy;
    throw;
  }
  lock.lock();
  --self.busy;
  ++self.done;
  return result;
}

TrialResult Dispatcher::run(const TrialSpec& spec) {
  std::unique_lock lock(mutex_);
  if (broken_) std::rethrow_exception(broken_);
  // rank 0's own threads first: no message at all. The runner has no more threads than there are
  // slots, so when rank 0's are busy another rank has one free.
  if (ranks_.front().busy < ranks_.front().jobs) return run_here(spec, lock);
  auto job = std::make_shared<Job>();
  job->sequence = next_sequence_++;
  job->spec = spec;
  queue_.push_back(job);
  queued_.notify_all();
  answered_.wait(lock, [&] { return job->result || job->error; });
  if (job->error) std::rethrow_exception(job->error);
  return std::move(*job->result);
}

void Dispatcher::hand_out() {
  while (!queue_.empty()) {
    // the rank with the most free slots: a rank gets a trial only when it has a thread for it
    RankInfo* best = nullptr;
    for (std::size_t i = 1; i < ranks_.size(); ++i) {
      RankInfo& r = ranks_[i];
      if (r.busy < r.jobs && (best == nullptr || r.jobs - r.busy > best->jobs - best->busy))
        best = &r;
    }
    if (best == nullptr) return;
    std::shared_ptr<Job> job = std::move(queue_.front());
    queue_.pop_front();
    link_.send(best->rank, encode_trial(job->sequence, job->spec));
    ++best->busy;
    const std::uint64_t sequence = job->sequence;
    in_flight_.emplace(sequence, std::pair{best->rank, std::move(job)});
  }
}

std::shared_ptr<Dispatcher::Job> Dispatcher::take_job(std::uint64_t sequence, int from) {
  const auto it = in_flight_.find(sequence);
  if (it == in_flight_.end() || it->second.first != from)
    throw MessageError(
        fmt::format("rank {} answered trial {}, which it was not given", from, sequence));
  std::shared_ptr<Job> job = std::move(it->second.second);
  in_flight_.erase(it);
  RankInfo& rank = ranks_.at(static_cast<std::size_t>(from));
  --rank.busy;
  return job;
}

void Dispatcher::receive(const Received& r) {
  const Message& m = r.message;
  if (m.kind == MessageKind::kResult) {
    std::shared_ptr<Job> job = take_job(m.sequence, r.from);
    job->result = std::get<TrialResult>(m.body);
    job->result->spec = job->spec;
    ++ranks_.at(static_cast<std::size_t>(r.from)).done;
  } else if (m.kind == MessageKind::kTrialError) {
    std::shared_ptr<Job> job = take_job(m.sequence, r.from);
    const auto& e = std::get<TrialError>(m.body);
    const std::string what = fmt::format("rank {}: {}", r.from, e.what);
    job->error = e.config ? std::make_exception_ptr(ConfigError(what))
                          : std::make_exception_ptr(Error(what));
  } else {
    throw MessageError(fmt::format("rank {} sent a {} message while trials ran (expected a result)",
                                   r.from, to_string(m.kind)));
  }
  answered_.notify_all();
}

void Dispatcher::fail_all(std::exception_ptr error) {
  broken_ = std::move(error);
  for (auto& job : queue_)
    job->error = broken_;
  queue_.clear();
  for (auto& [sequence, entry] : in_flight_)
    entry.second->error = broken_;
  in_flight_.clear();
  answered_.notify_all();
}

void Dispatcher::serve(const std::atomic<bool>& finished, const std::atomic<bool>& abort) {
  bool aborted = false;
  std::unique_lock lock(mutex_);
  while (!finished.load()) {
    if (abort.load() && !aborted) {
      aborted = true;
      for (std::size_t i = 1; i < ranks_.size(); ++i)
        link_.send(ranks_[i].rank, encode_control(MessageKind::kAbort));
    }
    bool any = false;
    try {
      if (!broken_) hand_out();
      link_.progress();
      while (std::optional<Received> r = link_.poll()) {
        // once broken, what still arrives answers trials that have failed already
        if (!broken_) receive(*r);
        any = true;
      }
    } catch (...) {
      fail_all(std::current_exception());
    }
    if (!any) queued_.wait_for(lock, kPollInterval);
  }
}

}  // namespace graspctl::cluster
