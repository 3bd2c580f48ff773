#include "console/tui/workers.hpp"

#include <fmt/format.h>

#include <exception>

#include "controller/errors.hpp"

namespace graspctl::tui {

DbWorker::DbWorker(DataSourceFactory factory, Log& log, std::chrono::milliseconds poll)
    : factory_(std::move(factory)), log_(log), poll_(poll), thread_([this] { loop(); }) {}

DbWorker::~DbWorker() {
  {
    const std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void DbWorker::focus(const std::string& campaign) {
  {
    const std::lock_guard lock(mutex_);
    if (focus_set_ && focus_ == campaign) return;
    focus_ = campaign;
    focus_set_ = true;
    dirty_ = true;
  }
  wake_.notify_all();
}

void DbWorker::refresh() {
  {
    const std::lock_guard lock(mutex_);
    dirty_ = true;
  }
  wake_.notify_all();
}

void DbWorker::write_map(MapImageRequest request) {
  {
    const std::lock_guard lock(mutex_);
    images_.push_back(std::move(request));
  }
  wake_.notify_all();
}

void DbWorker::loop() {
  std::unique_ptr<DataSource> source;
  std::string last_error;
  for (;;) {
    std::string focus;
    bool focus_set = false;
    std::deque<MapImageRequest> images;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, poll_, [this] { return quit_ || dirty_ || !images_.empty(); });
      if (quit_) return;
      dirty_ = false;
      focus = focus_;
      focus_set = focus_set_;
      images.swap(images_);
    }
    for (const MapImageRequest& request : images) {
      JobData job;
      try {
        if (!source) source = factory_();
        job.message = source->write_map(request);
      } catch (const std::exception& e) {
        job.message = e.what();
        job.error = true;
      }
      log_.write(job.error ? "map export failed: " + job.message : job.message);
      jobs.publish(std::move(job));
    }
    // each read on its own: a failing map query must not hide the campaign list
    CampaignsData cs;
    try {
      if (!source) source = factory_();
      cs.campaigns = source->campaigns();
      cs.paces = source->trial_paces();
    } catch (const NoDatabaseYet& e) {
      cs.hint = e.what();
    } catch (const std::exception& e) {
      cs.error = e.what();
    }
    cs.loaded = true;
    if (cs.error != last_error && !cs.error.empty()) log_.write("database: " + cs.error);
    last_error = cs.error;
    const bool ok = cs.error.empty() && cs.hint.empty();
    campaigns.publish(std::move(cs));
    if (!ok || !focus_set) continue;

    MapsData ms;
    ms.campaign = focus;
    TableData ts;
    ts.campaign = focus;
    try {
      ms.maps = source->maps(focus);
    } catch (const std::exception& e) {
      ms.error = e.what();
    }
    try {
      ts.table = source->trials(focus);
    } catch (const std::exception& e) {
      ts.error = e.what();
    }
    ms.loaded = ts.loaded = true;
    maps.publish(std::move(ms));
    trials.publish(std::move(ts));
  }
}

std::vector<TrialPace> DataSource::trial_paces() {
  return {};
}

std::string DataSource::write_map(const MapImageRequest& /*request*/) {
  throw ConfigError("this view of the database cannot write images");
}

RunWorker::RunWorker(CampaignRunFn run, Log& log) : run_(std::move(run)), log_(log) {}

RunWorker::~RunWorker() {
  abandon();
  join();
}

void RunWorker::join() {
  if (thread_.joinable()) thread_.join();
}

bool RunWorker::start(const RunRequest& request, const std::string& operator_name) {
  if (running_) return false;
  join();  // the previous run's thread has ended; collect it
  stop_ = false;
  emergency_ = false;
  guide_.reset();
  running_ = true;
  RunProgress first;
  first.campaign = request.campaign;
  first.what = request.describe();
  progress.publish(first);
  live.publish(LiveView{});
  log_.write(request.describe() + ": run started from the console");
  thread_ = std::thread([this, request, operator_name] {
    RunProgress last;
    last.campaign = request.campaign;
    last.what = request.describe();
    const auto on_progress = [&](const RunProgress& p) {
      last = p;
      last.what = request.describe();
      progress.publish(last);
    };
    const auto on_live = [&](const LiveView& v) { live.publish(v); };
    try {
      run_(request, RunContext{stop_, emergency_, guide_, operator_name, on_progress, on_live});
    } catch (const std::exception& e) {
      last.error = e.what();
    }
    last.finished = true;
    last.stopped = stop_.load();
    guide_.reset();  // no request is pending once the run has ended
    const std::string stored = request.single
                                   ? std::string("not stored")
                                   : fmt::format("{} of {} stored", last.done, last.total);
    log_.write(fmt::format("{}: run ended, {}{}{}", request.describe(), stored,
                           last.stopped ? ", stopped by the operator" : "",
                           last.error.empty() ? "" : ", error: " + last.error));
    progress.publish(last);
    running_ = false;
  });
  return true;
}

void RunWorker::request_stop() noexcept {
  stop_ = true;
  guide_.stop();
}

void RunWorker::abandon() noexcept {
  request_stop();
  guide_.abandon();
}

void RunWorker::emergency_stop() noexcept {
  // the hand first: the trial reads this flag at the top of every control cycle
  emergency_ = true;
  stop_ = true;
}

}  // namespace graspctl::tui
