#pragma once
//! The worker threads of the console. DbWorker reads the database (campaigns, maps, trials) every
//! poll period and on request; RunWorker runs one campaign at a time. Both publish their results
//! (Published<T>); the screen only reads those and sends requests, so it never blocks on their
//! work.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "console/tui/data.hpp"
#include "console/tui/guide.hpp"
#include "console/tui/log.hpp"
#include "console/tui/published.hpp"

namespace graspctl::tui {

struct CampaignsData {
  std::vector<CampaignInfo> campaigns;
  std::vector<TrialPace> paces;  //!< the stored trials' pace, for estimates
  bool loaded = false;           //!< false until the first read finished
  std::string error;             //!< the last read's error, if any
  std::string hint;              //!< no error but no database yet: what to do (press n)
};

struct MapsData {
  std::string campaign;
  std::vector<SuccessMap> maps;
  bool loaded = false;
  std::string error;
};

//! How the last job of the database worker (a map written as PNG) ended.
struct JobData {
  std::string message;  //!< what it did, or why it failed
  bool error = false;
};

struct TableData {
  std::string campaign;  //!< whose trials ("" for all)
  Table table;
  bool loaded = false;
  std::string error;
};

class DbWorker {
 public:
  //! Starts the thread; the data source is made in it. poll is how often it re-reads.
  DbWorker(DataSourceFactory factory, Log& log,
           std::chrono::milliseconds poll = std::chrono::milliseconds(500));
  ~DbWorker();
  DbWorker(const DbWorker&) = delete;
  DbWorker& operator=(const DbWorker&) = delete;

  //! Which campaign the map and query panes show; re-read at once.
  void focus(const std::string& campaign);
  //! Re-read now rather than at the next poll.
  void refresh();
  //! Writes a map as PNG in the worker thread; the outcome is published in jobs.
  void write_map(MapImageRequest request);

  Published<CampaignsData> campaigns;
  Published<MapsData> maps;
  Published<TableData> trials;
  Published<JobData> jobs;  //!< a new version after every finished job

 private:
  void loop();

  DataSourceFactory factory_;
  Log& log_;
  std::chrono::milliseconds poll_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string focus_;
  std::deque<MapImageRequest> images_;
  bool focus_set_ = false;
  bool dirty_ = true;
  bool quit_ = false;
  std::thread thread_;
};

class RunWorker {
 public:
  RunWorker(CampaignRunFn run, Log& log);
  //! Asks a running campaign to stop after its trials in progress and waits for it.
  ~RunWorker();
  RunWorker(const RunWorker&) = delete;
  RunWorker& operator=(const RunWorker&) = delete;

  //! Starts (or resumes) a campaign; false if one is running already. operator_name is who
  //! judges its real-hand trials.
  bool start(const RunRequest& request, const std::string& operator_name = {});
  //! Asks the running campaign to stop after the trials in progress (a real-hand trial still
  //! waiting for its object ends at once, unstored).
  void request_stop() noexcept;
  //! Stops the run without waiting for the operator: as request_stop, and a real-hand trial
  //! waiting for its verdict ends unstored too (quitting, a termination signal).
  void abandon() noexcept;
  //! The emergency stop: a real-hand trial stops the hand in its next control cycle and ends as
  //! an error "emergency_stop"; other work stops as request_stop stops it. Only atomics: it works
  //! however busy the worker is. The flag stays set until the next start().
  void emergency_stop() noexcept;
  bool emergency() const noexcept { return emergency_; }
  bool running() const noexcept { return running_; }
  bool stopping() const noexcept { return stop_ && running_; }
  //! The operator's side of the run's real-hand trials.
  ConsoleGuide& guide() noexcept { return guide_; }

  Published<RunProgress> progress;
  Published<LiveView> live;

 private:
  void join();

  CampaignRunFn run_;
  Log& log_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> emergency_{false};
  std::atomic<bool> running_{false};
  ConsoleGuide guide_;
  std::thread thread_;
};

}  // namespace graspctl::tui
