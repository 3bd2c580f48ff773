#include "trials/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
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

PreparedCampaign prepare_campaign(TrialStore& store, const Campaign& campaign, bool new_revision) {
  const std::optional<CampaignInfo> stored = store.find_campaign(campaign.name);
  if (!stored) return {store.create_campaign(campaign.info(1), campaign.expand()), true};
  if (new_revision)
    return {store.create_campaign(campaign.info(stored->revision + 1), campaign.expand()), true};
  if (stored->plan != campaign.plan_json())
    throw ConfigError(fmt::format(
        "campaign '{}': revision {} is stored with a different plan; run with --new-revision to "
        "store this plan as revision {}, or give the campaign another name",
        campaign.name, stored->revision, stored->revision + 1));
  return {*stored, false};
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

TrialSpec to_trial_spec(const PlannedTrial& trial,
                        const std::vector<std::pair<std::string, double>>& params) {
  TrialSpec spec;
  spec.object = trial.object;
  spec.form = trial.form;
  spec.approach = parse_approach(trial.approach).value_or(Approach::kTop);
  spec.strategy = parse_strategy(trial.strategy).value_or(Strategy::kAdaptive);
  spec.offset_x = trial.offset_x_mm / kMm;
  spec.offset_y = trial.offset_y_mm / kMm;
  spec.seed = static_cast<std::uint64_t>(trial.seed);
  // the campaign's [controller] overrides, then the trial's own swept values on top
  spec.params = params;
  for (auto& swept : decode_params(trial.params))
    spec.params.push_back(std::move(swept));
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
  return r;
}

RunSummary run_campaign(const std::filesystem::path& db_path, std::int64_t campaign_id,
                        const TrialFunction& run_trial, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  Database db = Database::open(db_path, Database::Mode::kReadWrite);
  TrialStore store(db);
  const CampaignProgress at_start = store.progress(campaign_id);
  const auto params = controller_overrides(at_start.campaign);
  // the trials with the most fingers first (they cost the most per step), so that the last
  // trials to run are short ones and no worker waits long for the others at the end
  std::vector<PlannedTrial> pending = store.planned_trials(campaign_id, true);
  std::stable_sort(pending.begin(), pending.end(),
                   [](const PlannedTrial& a, const PlannedTrial& b) { return a.form > b.form; });

  // a real hand is one hand: its trials run one after the other
  const bool one_hand = is_real_hand(at_start.campaign.backend);
  if (one_hand && options.jobs > 1)
    throw ConfigError(fmt::format(
        "campaign '{}': backend '{}' is one hand, which runs one trial at a time; asked for {} "
        "workers (use --jobs 1, or leave --jobs out)",
        at_start.campaign.name, at_start.campaign.backend, options.jobs));
  int jobs = options.jobs > 0 ? options.jobs
                              : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  if (one_hand) jobs = 1;
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(pending.size())));

  RunProgress progress;
  progress.planned = at_start.planned;
  progress.done = at_start.done;
  progress.pending_at_start = static_cast<int>(pending.size());
  progress.remaining = std::nan("");
  const auto start = Clock::now();

  std::mutex mutex;  // guards next, progress, the connection and first_error
  std::size_t next = 0;
  std::exception_ptr first_error;
  bool failed = false;
  bool stopped_by_trial = false;
  auto stop_requested = [&] {
    return failed || stopped_by_trial ||
           (options.stop != nullptr && options.stop->load(std::memory_order_relaxed));
  };

  auto worker = [&] {
    for (;;) {
      std::size_t index = 0;
      {
        std::lock_guard lock(mutex);
        if (stop_requested() || next >= pending.size()) return;
        index = next++;
        ++progress.in_progress;
      }
      const PlannedTrial& planned = pending[index];
      TrialResult result;
      const auto t0 = Clock::now();
      try {
        result = run_trial(to_trial_spec(planned, params));
      } catch (...) {
        std::lock_guard lock(mutex);
        --progress.in_progress;
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      const StoredResult stored = to_stored_result(result, wall);
      std::lock_guard lock(mutex);
      --progress.in_progress;
      if (result.outcome == Outcome::kError && result.failure_reason == "stopped") {
        // the trial was stopped before it could end: nothing to store, and no new trial starts
        stopped_by_trial = true;
        return;
      }
      try {
        if (store.store_result(planned.id, stored)) {
          ++progress.done_this_run;
          ++progress.done;
          if (stored.outcome == "success") ++progress.successes;
        }
      } catch (...) {
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      progress.elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      progress.rate = progress.elapsed > 0 ? progress.done_this_run / progress.elapsed : 0.0;
      const int left = progress.pending_at_start - progress.done_this_run;
      progress.remaining = progress.rate > 0 ? left / progress.rate : std::nan("");
      progress.last.trial = planned;
      progress.last.result = stored;
      if (options.on_progress) {
        try {
          options.on_progress(progress);
        } catch (...) {
          if (!first_error) first_error = std::current_exception();
          failed = true;
          return;
        }
      }
    }
  };

  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(jobs));
  for (int i = 0; i < jobs; ++i)
    threads.emplace_back(worker);
  for (std::thread& t : threads)
    t.join();
  if (first_error) std::rethrow_exception(first_error);

  RunSummary summary;
  summary.planned = progress.planned;
  summary.ran = progress.done_this_run;
  summary.remaining = progress.planned - progress.done;
  summary.stopped = summary.remaining > 0;
  summary.elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace graspctl
