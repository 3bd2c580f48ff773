#pragma once
//! What the console shows, as plain values: the values that worker threads publish and the
//! screen draws. Offsets here are millimetres, because they are shown to the operator; joint
//! values are SI (rad, Nm, m, N) and converted where they are drawn.

#include <array>
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "controller/hand_model.hpp"
#include "protocol/trial_types.hpp"
#include "storage/trial_store.hpp"

namespace graspctl::tui {

//! Successes out of attempts of one strategy.
struct StrategyScore {
  std::string strategy;  //!< "adaptive" or "non_adaptive"
  int successes = 0;
  int attempts = 0;  //!< finished trials (errors included)
};

//! One campaign of the database with its progress.
struct CampaignInfo {
  std::string name;
  std::string label;
  std::string backend;  //!< "sim" or "can:IFACE"
  int done = 0;         //!< trials stored
  int total = 0;        //!< trials planned
  std::vector<StrategyScore> scores;
  //! who else runs it now (other processes' live runners), e.g. "graspctl pid 1234 on host
  //! lab-3 since ..."
  std::vector<std::string> runners;
};

//! One cell of a success map: the trials at one offset, per strategy.
struct MapCell {
  double x_mm = 0.0;  //!< object's offset from the expected position along x [mm]
  double y_mm = 0.0;  //!< along y [mm]
  int adaptive_successes = 0;
  int adaptive_attempts = 0;
  int non_adaptive_successes = 0;
  int non_adaptive_attempts = 0;
};

//! The success map of one object, form and approach of a campaign (and one combination of its
//! swept values, for a campaign with a [sweep]).
struct SuccessMap {
  std::string object;
  int form = 0;
  std::string approach;
  double step_mm = 0.0;  //!< grid step; 0 for random placements
  std::vector<MapCell> cells;
  std::string params = "{}";   //!< the swept values, canonical JSON (the params column)
  std::string params_label{};  //!< the same for people; empty when nothing is swept
};

//! Rows of the trial_results view (or a part of it), every value as text.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

//! A success map to write as PNG: one object, form and approach of a campaign (and one
//! combination of swept values).
struct MapImageRequest {
  //! the success map (graspctl export map) or the grasp quality against the offset (graspctl
  //! export quality)
  enum class Picture : std::uint8_t { kMap, kQuality };
  Picture picture = Picture::kMap;
  std::string campaign;
  std::string object;
  int form = 0;
  std::string approach;
  std::filesystem::path path;  //!< the PNG file
  int width = 1024;            //!< [pixels]
  int height = 1024;           //!< [pixels]
  std::string params = "{}";   //!< the swept values, canonical JSON
};

//! Thrown by a DataSource whose database does not exist yet: a hint for the operator (press n),
//! not an error.
class NoDatabaseYet : public StorageError {
 public:
  using StorageError::StorageError;
};

//! The database as the console reads it. An instance lives in one worker thread; its calls may
//! block on the database and throw graspctl::Error.
class DataSource {
 public:
  virtual ~DataSource() = default;
  DataSource() = default;
  DataSource(const DataSource&) = delete;
  DataSource& operator=(const DataSource&) = delete;

  virtual std::vector<CampaignInfo> campaigns() = 0;
  //! The maps of one campaign, one per object, form and approach (and swept values).
  virtual std::vector<SuccessMap> maps(const std::string& campaign) = 0;
  //! The trial_results rows of one campaign (every campaign when the name is empty).
  virtual Table trials(const std::string& campaign) = 0;
  //! Writes one map of a campaign as PNG (the picture of `graspctl export map`); returns a line
  //! saying what was written. Throws graspctl::Error when it cannot (by default: always).
  virtual std::string write_map(const MapImageRequest& request);
  //! The pace of the stored trials per form and engine, for the estimate before a run (by
  //! default: none known).
  virtual std::vector<TrialPace> trial_paces();
};

//! Makes a DataSource; called in the worker thread that uses it.
using DataSourceFactory = std::function<std::unique_ptr<DataSource>()>;

//! One finger of the live view.
struct LiveFinger {
  std::string name;
  bool in_form = false;
  bool contact = false;                         //!< the controller's contact state
  std::array<double, kDofPerFinger> q{};        //!< joint positions [rad]
  std::array<double, kDofPerFinger> q_lower{};  //!< joint limits [rad]
  std::array<double, kDofPerFinger> q_upper{};
  std::array<double, kDofPerFinger> tau{};      //!< joint torques [Nm]
  std::array<double, kDofPerFinger> tau_max{};  //!< torque limits [Nm]
};

//! One virtual spring of the live view.
struct LiveSpring {
  std::string name;            //!< e.g. "thumb-index"
  bool collision = false;      //!< a collision-avoidance spring (eq. 15-17)
  double length = 0.0;         //!< [m]
  double rest_length = 0.0;    //!< [m]
  double force = 0.0;          //!< spring force [N]
  double damping_force = 0.0;  //!< [N]
};

//! The latest cycle of the trial that runs.
struct LiveView {
  std::string trial;  //!< what runs, e.g. "glue_stick form 2 top adaptive (+20, 0) mm seed 7"
  std::string phase;
  double elapsed = 0.0;              //!< simulated time [s]
  double wall = 0.0;                 //!< wall-clock time since the trial started [s]
  double energy = 0.0;               //!< V of the spring network (eq. 12) [J]
  double object_displacement = 0.0;  //!< [m]
  std::vector<LiveFinger> fingers;
  std::vector<LiveSpring> springs;
  bool finished = false;
  std::string outcome;  //!< when finished: "success", "failure (tipped)", ...
};

//! Progress of the campaign that runs from the console.
struct RunProgress {
  std::string campaign;
  std::string what;   //!< the request as RunRequest::describe() says it ("preset demo", ...)
  int done = 0;       //!< trials stored, this run and earlier ones
  int total = 0;      //!< trials planned
  int successes = 0;  //!< this run's (so are failures and errors)
  int failures = 0;
  int errors = 0;
  double elapsed = 0.0;  //!< wall-clock time of this run [s]
  bool started = false;  //!< the trials began: the plan is checked and stored
  bool finished = false;
  bool stopped = false;    //!< it ended because a stop was asked for
  bool real_hand = false;  //!< the campaign's backend is a hand (CAN or the emulator): guided
  std::string error;       //!< why it could not run, if so
};

//! What to run: an existing campaign (resumed), or a new one from a preset or a campaign file.
struct RunRequest {
  std::string campaign;    //!< name of a campaign in the database
  std::string preset;      //!< or the name of a shipped preset
  std::string file;        //!< or a campaign file (TOML)
  bool single = false;     //!< or one simulated trial, not stored, watched live
  TrialSpec trial;         //!< the single trial
  bool real_time = false;  //!< the single trial paced to the wall clock (else as fast as it runs)
  //! a preset or file whose campaign is stored already: store its plan as the next revision
  bool new_revision = false;
  //! "campaign NAME", "preset NAME", "file PATH" or "single trial", for messages and the log.
  std::string describe() const {
    if (single) return "single trial";
    const std::string revision = new_revision ? " (new revision)" : "";
    if (!preset.empty()) return "preset " + preset + revision;
    if (!file.empty()) return "file " + file + revision;
    return "campaign " + campaign;
  }
};

class ConsoleGuide;

//! What a run gets from the console's run worker.
struct RunContext {
  const std::atomic<bool>& stop;  //!< stop after the trials in progress
  //! stop the hand at once: a real-hand trial reads it every control cycle and ends as an error
  //! "emergency_stop"
  const std::atomic<bool>& emergency_stop;
  ConsoleGuide& guide;        //!< the operator's side of real-hand trials
  std::string operator_name;  //!< who runs the trials (the console's session operator)
  std::function<void(const RunProgress&)> progress;
  std::function<void(const LiveView&)> live;
};

//! Runs (or resumes) a campaign in the calling worker thread until it is done or context.stop
//! becomes true (then it returns after the trials in progress); reports progress and the live
//! view of a trial as it goes. Throws graspctl::Error when the campaign cannot run.
using CampaignRunFn = std::function<void(const RunRequest& request, const RunContext& context)>;

}  // namespace graspctl::tui
