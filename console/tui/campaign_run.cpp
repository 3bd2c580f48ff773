#include "console/tui/campaign_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stop_token>
#include <thread>

#include "console/tui/guide.hpp"
#include "controller/grasp_controller.hpp"
#include "protocol/data_files.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"
#include "storage/trial_store.hpp"
#include "trials/backend.hpp"
#include "trials/campaign.hpp"
#include "trials/campaign_start.hpp"
#include "trials/hand_trial.hpp"
#include "trials/runner.hpp"

namespace graspctl::tui {
namespace {

// how often the live view is published at most [s]: a screen redraws about ten times a second
constexpr double kLivePeriod = 0.05;

std::string describe(const TrialSpec& s) {
  return fmt::format("{} form {} {} {} ({:+.0f}, {:+.0f}) mm seed {}", s.object, s.form,
                     to_string(s.approach), to_string(s.strategy), s.offset_x * 1e3,
                     s.offset_y * 1e3, s.seed);
}

}  // namespace

LiveView live_view(const TrialSpec& spec, const TrialCycle& cycle, const HandModel& hand,
                   const Eigen::Vector3d& object_start, double wall) {
  LiveView v;
  v.trial = describe(spec);
  v.phase = to_string(cycle.stage);
  v.elapsed = cycle.time;
  v.wall = wall;
  const Diagnostics* d = cycle.diagnostics;
  if (d != nullptr) {
    v.phase += std::string("/") + to_string(d->phase);
    v.energy = d->spring_energy;
  }
  if (cycle.scene != nullptr && cycle.scene->has_object()) {
    const Eigen::Vector3d p = cycle.scene->object_pose().translation();
    v.object_displacement = std::hypot(p.x() - object_start.x(), p.y() - object_start.y());
  }
  int in_form = 0;
  for (int f = 0; f < hand.finger_count(); ++f) {
    const FingerModel& fm = hand.finger(f);
    LiveFinger lf;
    lf.name = fm.name;
    const std::size_t fi = static_cast<std::size_t>(f);
    if (d != nullptr) {
      lf.in_form = d->fingers[fi].mode != FingerMode::kParked;
      lf.contact = d->fingers[fi].in_contact;
    }
    in_form += lf.in_form ? 1 : 0;
    for (int j = 0; j < kDofPerFinger; ++j) {
      const std::size_t k = static_cast<std::size_t>(j);
      lf.q_lower[k] = fm.joints[k].lower;
      lf.q_upper[k] = fm.joints[k].upper;
      lf.tau_max[k] = fm.joints[k].max_torque;
      if (cycle.state != nullptr) {
        lf.q[k] = cycle.state->q(j, f);
        lf.tau[k] = cycle.state->tau(j, f);
      }
    }
    v.fingers.push_back(std::move(lf));
  }
  if (d != nullptr) {
    // the n - 1 grasp springs come first, then the n - 2 collision springs (2n - 3 in all)
    const int grasp = std::max(in_form - 1, 0);
    for (int i = 0; i < d->spring_count; ++i) {
      const SpringReading& r = d->springs[static_cast<std::size_t>(i)];
      const bool collision = i >= grasp;
      v.springs.push_back(LiveSpring{fmt::format("{} {}", collision ? "collision" : "grasp",
                                                 collision ? i - grasp + 1 : i + 1),
                                     collision, r.length, r.rest_length, r.force, r.damping_force});
    }
  }
  return v;
}

namespace {

// runs one trial and shows it live: a frame every kLivePeriod of wall time (paced to the wall
// clock when real_time), then a last frame with the outcome
TrialResult run_watched(const TrialSpec& spec, const std::atomic<bool>* stop, bool real_time,
                        const HandModel& hand, const std::function<void(const LiveView&)>& live) {
  TrialOptions options;
  options.stop = stop;
  const auto start = std::chrono::steady_clock::now();
  double last = -1.0;
  bool have_start = false;
  Eigen::Vector3d object_start = Eigen::Vector3d::Zero();
  LiveView latest;
  options.observer = [&](const TrialCycle& cycle) {
    if (!have_start && cycle.scene != nullptr && cycle.scene->has_object()) {
      object_start = cycle.scene->object_pose().translation();
      have_start = true;
    }
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (real_time && cycle.time > wall) {
      std::this_thread::sleep_for(std::chrono::duration<double>(cycle.time - wall));
      wall = cycle.time;
    }
    if (wall - last < kLivePeriod) return;
    last = wall;
    latest = live_view(spec, cycle, hand, object_start, wall);
    live(latest);
  };
  TrialResult result = run_trial(spec, options);
  latest.finished = true;
  latest.outcome = to_string(result.outcome);
  if (!result.failure_reason.empty()) latest.outcome += " (" + result.failure_reason + ")";
  live(latest);
  return result;
}

// the live view of real-hand trials: the guide keeps each trial's latest cycle; this turns it
// into the live view every kLivePeriod, until the run ends. A trial's last frame (with its
// outcome) is published by the trial function's wrapper; the gate keeps the watcher from
// covering it with an older cycle until the next trial asks for its object.
struct LiveGate {
  std::mutex mutex;
  std::uint64_t finished_at = std::numeric_limits<std::uint64_t>::max();  // guide request number
};

LiveView guide_view(const ConsoleGuide& guide, const HandModel& hand, double wall) {
  const GuideCycle c = guide.last_cycle();
  const GuideRequest r = guide.request();
  if (!c.valid) {
    LiveView v;
    v.trial = describe(r.spec);
    v.phase = "starting";
    v.wall = wall;
    return v;
  }
  TrialCycle cycle;
  cycle.time = c.time;
  cycle.stage = c.stage;
  cycle.state = &c.state;
  cycle.diagnostics = c.has_diagnostics ? &c.diagnostics : nullptr;
  // nothing measures the object on a hand: its displacement stays 0
  LiveView v = live_view(r.spec, cycle, hand, Eigen::Vector3d::Zero(), wall);
  if (r.stage == GuideStage::kPlace) v.phase = "waiting for the object";
  if (r.stage == GuideStage::kJudge) v.phase = "holding: waiting for the verdict";
  return v;
}

void watch_guide(const std::stop_token& token, const ConsoleGuide& guide, const HandModel& hand,
                 LiveGate& gate, const std::function<void(const LiveView&)>& live) {
  const auto start = std::chrono::steady_clock::now();
  while (!token.stop_requested()) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kLivePeriod));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::lock_guard lock(gate.mutex);
    if (guide.number() == gate.finished_at || guide.number() == 0) continue;
    live(guide_view(guide, hand, wall));
  }
}

// the backend's trial function for a hand, guided by the console's guide, stopped by its
// emergency stop
TrialFunction hand_trial_function(const std::string& backend, const RunContext& context) {
  RealHandSetup setup;
  setup.guide = &context.guide;
  setup.trial.emergency_stop = &context.emergency_stop;
  // the emulator keeps to the wall clock, as the hand it stands in for does
  setup.real_time = true;
  return trial_function(backend, setup);
}

// one trial on its own: watched live, paced to the wall clock if asked, not stored; a stop ends it
// at once
void run_single(const RunRequest& request, const RunContext& context) {
  const auto& progress = context.progress;
  const auto& live = context.live;
  const std::atomic<bool>& stop = context.stop;
  const HandModel& hand = default_hand_model();
  tui::RunProgress state;
  state.campaign = "single trial";
  state.total = 1;
  state.started = true;
  progress(state);
  const auto start = std::chrono::steady_clock::now();
  const TrialResult result = run_watched(request.trial, &stop, request.real_time, hand, live);
  state.done = 1;
  state.successes = result.outcome == Outcome::kSuccess ? 1 : 0;
  state.failures = result.outcome == Outcome::kFailure ? 1 : 0;
  state.errors = result.outcome == Outcome::kError ? 1 : 0;
  state.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress(state);
}

}  // namespace

CampaignRunFn make_campaign_runner(const std::filesystem::path& db) {
  return [db](const RunRequest& request, const RunContext& context) {
    const auto& progress = context.progress;
    const auto& live = context.live;
    if (request.single) {
      run_single(request, context);
      return;
    }
    // the campaign is read and checked before the database is opened: a campaign refused
    // leaves no new file behind
    const CampaignStart start =
        request.campaign.empty()
            ? start_campaign(db, checked_campaign(request.file, request.preset),
                             request.new_revision ? Revision::kNew : Revision::kResume)
            : resume_campaign(db, request.campaign);
    const graspctl::CampaignInfo& info = start.info;
    {
      tui::RunProgress first;
      first.campaign = info.name;
      first.done = start.progress.done;
      first.total = start.progress.planned;
      first.real_hand = start.real_hand;
      first.started = true;
      progress(first);
    }
    const bool real_hand = start.real_hand;
    const HandModel& hand = default_hand_model();
    // the backend's dispatch point refuses what this build cannot run
    const TrialFunction backend =
        real_hand ? hand_trial_function(info.backend, context) : trial_function(info.backend);
    std::atomic<bool> live_taken{false};
    LiveGate gate;
    TrialFunction fn = backend;
    if (real_hand) {
      fn = [&](const TrialSpec& spec) {
        TrialResult result = backend(spec);
        const std::lock_guard lock(gate.mutex);
        gate.finished_at = context.guide.number();
        LiveView last = guide_view(context.guide, hand, result.timing.total);
        last.trial = describe(spec);
        last.phase = "released";
        last.finished = true;
        last.outcome = to_string(result.outcome);
        if (!result.failure_reason.empty()) last.outcome += " (" + result.failure_reason + ")";
        live(last);
        return result;
      };
    } else {
      fn = [&](const TrialSpec& spec) {
        if (live_taken.exchange(true)) return backend(spec);
        // this worker shows its trial
        TrialResult result = run_watched(spec, nullptr, false, hand, live);
        live_taken = false;
        return result;
      };
    }
    tui::RunProgress state;
    state.campaign = info.name;
    state.real_hand = real_hand;
    state.started = true;
    RunOptions options;
    options.stop = &context.stop;
    // a real hand is one hand, and one operator guides its trials: one at a time
    options.jobs = campaign_workers(start, 0).workers;
    // the real hand's cycles come to the guide; a watcher turns the latest into the live view
    std::jthread watcher;
    if (real_hand) {
      watcher = std::jthread([&context, &hand, &gate, &live](const std::stop_token& token) {
        watch_guide(token, context.guide, hand, gate, live);
      });
    }
    options.on_progress = [&](const graspctl::RunProgress& p) {
      state.done = p.done;
      state.total = p.planned;
      state.elapsed = p.elapsed;
      if (p.last.result) {
        const std::string& o = p.last.result->outcome;
        if (o == "success") ++state.successes;
        if (o == "failure") ++state.failures;
        if (o == "error") ++state.errors;
      }
      progress(state);
    };
    const RunSummary summary = run_campaign(db, info.id, fn, options);
    if (watcher.joinable()) {
      watcher.request_stop();
      watcher.join();
    }
    state.total = summary.planned;
    state.done = summary.planned - summary.remaining;
    state.elapsed = summary.elapsed;
    progress(state);
  };
}

}  // namespace graspctl::tui
