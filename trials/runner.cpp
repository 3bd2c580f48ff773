#include "trials/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stop_token>
#include <thread>
#include <vector>

#include "controller/errors.hpp"
#include "trials/backend.hpp"

namespace graspctl {
namespace {

constexpr double kMm = 1e3;  // m to mm
constexpr double kDeg = 180.0 / std::numbers::pi;

// a per-finger array as JSON, null where a value was not seen
std::string finger_array(const std::array<double, kMaxFingers>& values, double scale) {
  nlohmann::json j = nlohmann::json::array();
  for (double v : values) {
    if (std::isfinite(v))
      j.push_back(v * scale);
    else
      j.push_back(nullptr);
  }
  return j.dump();
}

}  // namespace

PreparedCampaign prepare_campaign(TrialStore& store, const Campaign& campaign, Revision mode,
                                  const std::atomic<bool>* stop) {
  const bool new_revision = mode != Revision::kResume;
  // another run may store the same revision between the look and the store: look again then
  for (int attempt = 0;; ++attempt) {
    const std::optional<CampaignInfo> stored = store.find_campaign(campaign.name);
    const int revision = !stored ? 1 : stored->revision + 1;
    if (stored && mode == Revision::kNewIfChanged && stored->plan == campaign.plan_json())
      throw ConfigError(fmt::format(
          "campaign '{}': revision {} is stored with this same plan; --new-revision would store a "
          "copy and run every trial again (leave it out to resume revision {}, or change the "
          "plan)",
          campaign.name, stored->revision, stored->revision));
    if (stored && !new_revision) {
      if (stored->plan != campaign.plan_json())
        throw ConfigError(fmt::format(
            "campaign '{}': revision {} is stored with a different plan; run with --new-revision "
            "to store this plan as revision {}, or give the campaign another name",
            campaign.name, stored->revision, stored->revision + 1));
      return {*stored, false};
    }
    try {
      return {store.create_campaign(campaign.info(revision), campaign.expand(), stop), true};
    } catch (const StorageError&) {
      // stored by another run meanwhile: look again (a new revision then takes the next number)
      if (attempt >= 2 || store.find_campaign(campaign.name, revision) == std::nullopt) throw;
    }
  }
}

std::vector<std::pair<std::string, double>> controller_overrides(const CampaignInfo& campaign) {
  std::vector<std::pair<std::string, double>> out;
  const nlohmann::json plan = nlohmann::json::parse(campaign.plan, nullptr, false);
  if (plan.is_discarded() || !plan.is_object())
    throw StorageError(
        fmt::format("campaign '{}': the stored plan is not valid JSON", campaign.name));
  if (auto it = plan.find("controller"); it != plan.end() && it->is_object())
    for (const auto& [k, v] : it->items())
      out.emplace_back(k, v.get<double>());
  return out;
}

DisturbanceParams campaign_disturbance(const CampaignInfo& campaign) {
  DisturbanceParams d;
  const nlohmann::json plan = nlohmann::json::parse(campaign.plan, nullptr, false);
  const auto it = plan.is_object() ? plan.find("disturbance") : plan.end();
  if (!plan.is_object() || it == plan.end()) return d;
  try {
    const auto kind = parse_disturbance_kind(it->at("kind").get<std::string>());
    if (!kind) throw std::invalid_argument("unknown kind");
    d.kind = *kind;
    d.magnitude = it->at("magnitude").get<double>();
    d.duration = it->at("duration_s").get<double>();
    d.move_threshold = it->at("move_threshold_mm").get<double>() / kMm;
    d.recover_time = it->at("recover_time_s").get<double>();
  } catch (const std::exception& e) {
    throw StorageError(fmt::format("campaign '{}': the stored plan's disturbance is not valid: {}",
                                   campaign.name, e.what()));
  }
  return d;
}

TrialSpec to_trial_spec(const PlannedTrial& trial,
                        const std::vector<std::pair<std::string, double>>& params,
                        const DisturbanceParams& disturbance) {
  TrialSpec spec;
  spec.object = trial.object;
  spec.form = trial.form;
  spec.approach = parse_approach(trial.approach).value_or(Approach::kTop);
  spec.strategy = parse_strategy(trial.strategy).value_or(Strategy::kAdaptive);
  spec.engine = parse_engine(trial.engine).value_or(Engine::kOde);
  spec.offset_x = trial.offset_x_mm / kMm;
  spec.offset_y = trial.offset_y_mm / kMm;
  spec.seed = static_cast<std::uint64_t>(trial.seed);
  // the campaign's [controller] overrides, then the trial's own swept values on top
  spec.params = params;
  for (auto& swept : decode_params(trial.params))
    spec.params.push_back(std::move(swept));
  spec.disturbance = disturbance;
  return spec;
}

StoredResult to_stored_result(const TrialResult& result, double wall_time_s) {
  const TrialMetrics& m = result.metrics;
  StoredResult r;
  r.outcome = to_string(result.outcome);
  r.failure_reason = result.outcome == Outcome::kSuccess ? "" : result.failure_reason;
  r.wall_time_s = wall_time_s;
  r.approach_displacement_mm = m.approach_displacement * kMm;
  r.approach_tilt_deg = m.approach_tilt * kDeg;
  if (m.first_contact_finger >= 0) r.first_contact_finger = m.first_contact_finger;
  r.first_contact_time_s = m.first_contact_time;
  r.contact_times_s = finger_array(m.contact_time, 1.0);
  r.grasp_forces_n = finger_array(m.grasp_force, 1.0);
  r.lift_height_mm = m.lift_height * kMm;
  r.hold_slip_mm = m.hold_slip * kMm;
  r.grasp_tilt_deg = m.grasp_tilt * kDeg;  // NaN (stored as NULL) when the lift never began
  r.final_tilt_deg = m.final_tilt * kDeg;
  r.simulated_time_s = m.simulated_time;
  r.solver_messages = m.solver_messages;
  r.note = result.note;
  r.judged_by = result.judged_by;
  r.grasp_epsilon = m.grasp_epsilon;
  r.grasp_volume = m.grasp_volume;
  if (m.grasp_contacts >= 0) r.grasp_contacts = m.grasp_contacts;
  const DisturbanceKind kind = result.spec.disturbance.kind;
  if (kind != DisturbanceKind::kNone) {
    r.disturbance = std::string(to_string(kind));
    r.disturbance_passed = disturbance_passed(kind, m);
  } else if (result.manual_disturbance >= 0) {
    r.disturbance = "manual";
    r.disturbance_passed = result.manual_disturbance == 1;
  }
  r.pull_held_n = m.pull_held_force;
  return r;
}

namespace {

// One run of one campaign: its workers share one connection, one registration as a runner and
// the progress, all under one mutex; a heartbeat thread renews the registration.
class CampaignRun {
 public:
  CampaignRun(const std::filesystem::path& db_path, std::int64_t campaign_id,
              const TrialFunction& run_trial, const RunOptions& options)
      : db_(Database::open(db_path, Database::Mode::kReadWrite)),
        at_start_(TrialStore(db_).progress(campaign_id)),
        params_(controller_overrides(at_start_.campaign)),
        disturbance_(campaign_disturbance(at_start_.campaign)),
        one_hand_(is_real_hand(at_start_.campaign.backend)),
        claims_(db_, campaign_id, one_hand_),
        run_trial_(run_trial),
        options_(options) {}

  RunSummary run();

 private:
  using Clock = std::chrono::steady_clock;
  int worker_count(int pending) const;
  bool stop_requested() const {
    return failed_ || stopped_by_trial_ ||
           (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed));
  }
  void notice(const std::string& line);  // mutex_ held
  void report_others();                  // mutex_ held
  // starts up to jobs workers; how many started (fewer when the system refuses more)
  int start_workers(std::vector<std::jthread>& threads, int jobs);
  void worker();
  void work();
  bool wait_for_others();
  void finish_trial(const PlannedTrial& planned, const TrialResult& result, double wall);
  void fail(std::exception_ptr error);  // mutex_ held
  void heartbeat(const std::stop_token& token);

  Database db_;
  CampaignProgress at_start_;
  std::vector<std::pair<std::string, double>> params_;
  DisturbanceParams disturbance_;
  bool one_hand_;
  RunnerClaims claims_;
  const TrialFunction& run_trial_;
  const RunOptions& options_;
  std::mutex mutex_;  // guards everything below, the connection and the claims
  std::condition_variable_any beat_;
  RunProgress progress_;
  Clock::time_point start_ = Clock::now();
  std::exception_ptr first_error_;
  bool failed_ = false;
  bool stopped_by_trial_ = false;
  bool waiting_told_ = false;
};

int CampaignRun::worker_count(int pending) const {
  // a real hand is one hand: its trials run one after the other
  if (one_hand_ && options_.jobs > 1)
    throw ConfigError(fmt::format(
        "campaign '{}': backend '{}' is one hand, which runs one trial at a time; asked for {} "
        "workers (use --jobs 1, or leave --jobs out)",
        at_start_.campaign.name, at_start_.campaign.backend, options_.jobs));
  int jobs = options_.jobs > 0
                 ? options_.jobs
                 : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  if (one_hand_) jobs = 1;
  return std::max(1, std::min(jobs, pending));
}

void CampaignRun::notice(const std::string& line) {
  if (!options_.on_notice) return;
  try {
    options_.on_notice(line);
  } catch (...) {
    fail(std::current_exception());
  }
}

void CampaignRun::report_others() {
  for (const TakenOver& gone : claims_.take_taken_over())
    notice(fmt::format("taking over from {}: {}; its {} trial{} in progress run again here",
                       describe(gone.runner), gone.reason, gone.runner.claims,
                       gone.runner.claims == 1 ? "" : "s"));
}

void CampaignRun::fail(std::exception_ptr error) {
  if (!first_error_) first_error_ = std::move(error);
  failed_ = true;
}

// true when it is worth looking for a trial again: some are still running in another run, which
// may store them or be found gone (its trials then free); false when the rest are this run's own
bool CampaignRun::wait_for_others() {
  {
    std::lock_guard lock(mutex_);
    if (claims_.claimed_by_others() == 0) return false;
    if (!waiting_told_) {
      waiting_told_ = true;
      for (const RunnerRecord& r : claims_.others())
        if (r.claims > 0)
          notice(fmt::format("waiting for the {} trial{} that {} runs", r.claims,
                             r.claims == 1 ? "" : "s", describe(r)));
    }
  }
  // in short steps, so that a stop (a signal handler's flag) is seen soon
  for (int i = 0; i < 5 && !stop_requested(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return true;
}

int CampaignRun::start_workers(std::vector<std::jthread>& threads, int jobs) {
  for (int i = 0; i < jobs; ++i) {
    try {
      threads.emplace_back([this] { worker(); });
    } catch (const std::exception& e) {
      // no memory or no threads left for more (a limit on processes or on address space): the
      // run goes on with those that started, and says so
      if (threads.empty()) throw;
      std::lock_guard lock(mutex_);
      notice(
          fmt::format("started {} of {} workers: the system refused more ({}); the run goes "
                      "on with {}",
                      threads.size(), jobs, e.what(), threads.size()));
      break;
    }
  }
  return static_cast<int>(threads.size());
}

void CampaignRun::worker() {
  // nothing may escape a worker's thread (it would end the process): a failure ends the run,
  // with the trials stored before it kept
  try {
    work();
  } catch (...) {
    std::lock_guard lock(mutex_);
    fail(std::current_exception());
  }
}

void CampaignRun::work() {
  for (;;) {
    std::optional<PlannedTrial> planned;
    {
      std::lock_guard lock(mutex_);
      if (stop_requested()) return;
      try {
        planned = claims_.claim_next();
        report_others();
      } catch (...) {
        fail(std::current_exception());
        return;
      }
      if (planned) ++progress_.in_progress;
    }
    if (!planned) {
      bool again = false;
      try {
        again = wait_for_others();
      } catch (...) {
        std::lock_guard lock(mutex_);
        fail(std::current_exception());
        return;
      }
      if (!again) return;
      continue;
    }
    TrialResult result;
    const auto t0 = Clock::now();
    try {
      result = run_trial_(to_trial_spec(*planned, params_, disturbance_));
    } catch (...) {
      std::lock_guard lock(mutex_);
      --progress_.in_progress;
      fail(std::current_exception());
      return;
    }
    finish_trial(*planned, result, std::chrono::duration<double>(Clock::now() - t0).count());
  }
}

void CampaignRun::finish_trial(const PlannedTrial& planned, const TrialResult& result,
                               double wall) {
  const StoredResult stored = to_stored_result(result, wall);
  std::lock_guard lock(mutex_);
  --progress_.in_progress;
  try {
    if (result.outcome == Outcome::kError && result.failure_reason == "stopped") {
      // the trial was stopped before it could end: nothing to store, and no new trial starts
      stopped_by_trial_ = true;
      claims_.release(planned.id);
      return;
    }
    if (claims_.store(planned.id, stored)) {
      ++progress_.done_this_run;
      if (stored.outcome == "success") ++progress_.successes;
    }
    // done counts every stored trial, this run's and those of any other run
    const auto [planned_count, unfinished] = claims_.planned_and_unfinished();
    progress_.done = planned_count - unfinished;
  } catch (...) {
    fail(std::current_exception());
    return;
  }
  progress_.elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  progress_.rate = progress_.elapsed > 0 ? progress_.done_this_run / progress_.elapsed : 0.0;
  const int left = progress_.planned - progress_.done;
  progress_.remaining = progress_.rate > 0 ? left / progress_.rate : std::nan("");
  progress_.last.trial = planned;
  progress_.last.result = stored;
  if (!options_.on_progress) return;
  try {
    options_.on_progress(progress_);
  } catch (...) {
    fail(std::current_exception());
  }
}

void CampaignRun::heartbeat(const std::stop_token& token) {
  const auto period = std::chrono::duration<double>(kRunnerHeartbeatS);
  std::unique_lock lock(mutex_);
  while (!beat_.wait_for(lock, token, period, [] { return false; })) {
    if (token.stop_requested()) return;
    try {
      claims_.heartbeat();
    } catch (...) {
      // a heartbeat that cannot be written now is written at the next store, or found stale
    }
  }
}

RunSummary CampaignRun::run() {
  const auto [planned_count, unfinished] = claims_.planned_and_unfinished();
  const int jobs = worker_count(unfinished);
  progress_.planned = planned_count;
  progress_.done = planned_count - unfinished;
  progress_.pending_at_start = unfinished;
  progress_.remaining = std::nan("");
  {
    std::lock_guard lock(mutex_);
    report_others();
    for (const RunnerRecord& r : claims_.others())
      notice(
          fmt::format("{} runs this campaign too ({} trial{} now); this run takes only the "
                      "trials nobody runs",
                      describe(r), r.claims, r.claims == 1 ? "" : "s"));
  }
  int started = 0;
  {
    std::jthread beat([this](const std::stop_token& token) { heartbeat(token); });
    std::vector<std::jthread> threads;
    threads.reserve(static_cast<std::size_t>(jobs));
    started = start_workers(threads, jobs);
  }
  if (first_error_) std::rethrow_exception(first_error_);
  RunSummary summary;
  summary.workers = started;
  const auto [planned_end, unfinished_end] = claims_.planned_and_unfinished();
  summary.planned = planned_end;
  summary.ran = progress_.done_this_run;
  summary.remaining = unfinished_end;
  summary.stopped = summary.remaining > 0;
  summary.others = claims_.others();
  summary.elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  return summary;
}

}  // namespace

RunSummary run_campaign(const std::filesystem::path& db_path, std::int64_t campaign_id,
                        const TrialFunction& run_trial, const RunOptions& options) {
  CampaignRun run(db_path, campaign_id, run_trial, options);
  return run.run();
}

}  // namespace graspctl
