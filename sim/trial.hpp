#pragma once
//! One grasp trial in the simulation: its inputs, its outcome and its metrics. The outcome comes
//! from the physics of the trial (where the object ended up relative to the hand), never from a
//! geometric shortcut.

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "controller/closing_rest.hpp"
#include "controller/contact_detector.hpp"
#include "controller/controller_params.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/grasp_types.hpp"
#include "controller/hand_backend.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"
#include "sim/object_catalogue.hpp"
#include "sim/scene.hpp"

namespace graspctl {

//! The inputs of one trial.
struct TrialSpec {
  std::string object = "glue_stick";  //!< object catalogue id
  int form = 2;                       //!< finger form: 2, 3 or 5
  Approach approach = Approach::kTop;
  Strategy strategy = Strategy::kAdaptive;
  double offset_x = 0.0;   //!< object's actual offset from its expected position
  double offset_y = 0.0;   //!<   along the table's x and y axes [m]
  std::uint64_t seed = 1;  //!< seeds placement jitter, friction spread, noise
  //! controller parameter overrides, by name (see ControllerParams), in SI units
  std::vector<std::pair<std::string, double>> params;
};

enum class Outcome : std::uint8_t { kSuccess = 0, kFailure = 1, kError = 2 };

//! "success", "failure" or "error".
const char* to_string(Outcome outcome) noexcept;

inline constexpr double kNotSeen = std::numeric_limits<double>::quiet_NaN();

//! What a trial measured. Times are from the start of the finger closing [s]; distances [m];
//! angles [rad]; forces [N]. Per-finger arrays are indexed by the hand model's finger index;
//! entries of fingers not in the form are NaN.
struct TrialMetrics {
  //! horizontal travel of the object's centre of mass while the fingers closed
  double approach_displacement = 0.0;
  double approach_tilt = 0.0;     //!< object's largest tilt while the fingers closed
  int first_contact_finger = -1;  //!< finger that touched first (-1: none did)
  double first_contact_time = kNotSeen;
  std::array<double, kMaxFingers> contact_time{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
  std::array<double, kMaxFingers> grasp_force{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
  double lift_height = 0.0;  //!< object's height gained by the end of the hold
  double hold_slip = 0.0;    //!< object's motion relative to the palm during the hold
  //! object's tilt relative to the palm when the lift began, against its pose when the closing
  //! began: the post-grasp pose by which the paper's Fig. 6 judges a grasp
  double grasp_tilt = 0.0;
  double final_tilt = 0.0;  //!< the same at the end of the trial
  //! object's rotation relative to the palm from the start of the lift to the end of the hold
  double lift_rotation = 0.0;
  double simulated_time = 0.0;  //!< [s]
  int solver_messages = 0;      //!< ODE messages (LCP warnings) during the trial
  //! the trial ended before its script did, once its outcome could no longer change (the object
  //! left alone at rest out of the hand's reach); simulated_time is then the time it ran
  bool ended_when_decided = false;
};

//! Wall-clock time a trial took, split by what it did [s]. Not part of the outcome: it differs
//! from run to run (everything else in a TrialResult replays exactly).
struct TrialTiming {
  double physics = 0.0;     //!< stepping the ODE world (SimBackend::wait_next_cycle)
  double controller = 0.0;  //!< the grasp controller's cycles
  double total = 0.0;       //!< the whole trial, set-up and trace included
};

//! The result of one trial.
struct TrialResult {
  TrialSpec spec;
  Outcome outcome = Outcome::kError;
  //! why it failed or erred: "tipped", "slid_out", "missed", "dropped", "not_lifted",
  //! "tilted", "rotated_in_hand", "slipping", "pushed_away", "blow_up", "stopped", or for a fault
  //! of the hand's backend the fault's name ("stale_state", "bus_error", "emergency_stop",
  //! "hand_fault"); empty on success
  std::string failure_reason;
  TrialMetrics metrics;
  TrialTiming timing;
  //! who judged the outcome: empty when the physics did (a simulated trial), else the operator
  std::string judged_by;
  std::string note;  //!< the operator's note on a judged trial
};

struct Diagnostics;

//! Stage of the trial script.
enum class TrialStage : std::uint8_t {
  kSettle = 0,    //!< fingers open, arm at the start pose
  kApproach = 1,  //!< the arm moves to the pre-grasp pose, fingers open
  kClose = 2,     //!< the controller closes the fingers
  kSqueeze = 3,   //!< grasped: the springs squeeze before the lift
  kLift = 4,      //!< the arm lifts
  kHold = 5,      //!< the arm holds still
};

//! "settle", "approach", "close", "squeeze", "lift", "hold".
const char* to_string(TrialStage stage) noexcept;

//! Puts another backend between the controller and the simulated hand: given the simulated
//! hand's backend, it returns the backend the controller talks to (a CAN driver whose hand
//! emulator serves the simulated hand, for example), which owns whatever it needs and lives until
//! the end of the trial. The returned backend must step the simulated hand only between the
//! controller's write() and the end of its wait_next_cycle(), as a hand in lockstep does, so that
//! the trial reads the world only while it stands still.
using HandLink = std::function<std::unique_ptr<HandBackend>(HandBackend& simulated)>;

//! What an observer sees after every control cycle (for a live view). The references are valid
//! during the call only. The scene gives every body's shape and pose (Scene::snapshot()).
struct TrialCycle {
  double time = 0.0;  //!< since the start of the trial [s]
  TrialStage stage = TrialStage::kSettle;
  const HandState* state = nullptr;          //!< what the controller measured
  const Diagnostics* diagnostics = nullptr;  //!< what the controller did
  const sim::Scene* scene = nullptr;         //!< the simulated world (ground truth)
};

//! How to run a trial: the hand, the objects, the script's timing, the stability criterion, and
//! optional outputs. Every default is documented in docs/simulation.md.
struct TrialOptions {
  const HandModel* hand = nullptr;                  //!< null: HandModel::default_model()
  const sim::ObjectCatalogue* objects = nullptr;    //!< null: the shipped catalogue
  std::filesystem::path trace_csv;                  //!< every cycle as CSV; empty: no trace
  std::function<void(const TrialCycle&)> observer;  //!< called after every cycle; may be empty
  const std::atomic<bool>* stop = nullptr;  //!< when it turns true the trial ends ("stopped")
  //! end the trial once its outcome can no longer change (the object left alone at rest out of
  //! the hand's reach) instead of running the script to its end; the outcome is the same
  bool end_when_decided = true;
  HandLink hand_link;          //!< empty: the controller talks to the simulated hand directly
  sim::PhysicsParams physics;  //!< the world's parameters

  // the script
  double settle_time = 0.2;         //!< fingers settle open before the arm moves [s]
  double approach_distance = 0.08;  //!< the arm starts this far back from the pre-grasp pose [m]
  double approach_time = 1.0;       //!< [s]
  double closing_timeout = 4.0;     //!< the arm lifts anyway after this long [s]
  //! the arm lifts as soon as the closing has come to rest (every finger of the form still)
  ClosingRestParams closing_rest;
  double squeeze_wait = 0.4;  //!< kGrasped to lift [s]
  double lift_height = 0.1;   //!< [m]
  double lift_time = 1.0;     //!< [s]
  double hold_time = 1.0;     //!< [s]

  // variability from the seed
  double placement_jitter = 0.0007;          //!< standard deviation per axis of the placement [m]
  double friction_spread = 0.05;             //!< relative standard deviation of the frictions [-]
  double torque_noise = kTorqueSensorNoise;  //!< joint torque sensor noise [Nm]

  // the stability criterion at the end of the hold
  double min_lift_fraction = 0.8;  //!< the object rose at least this share of the lift [-]
  //! the object turned at most this much relative to the palm since the closing began, both when
  //! the lift began (the grasp as made) and at the end of the hold [rad]
  double max_tilt = 15.0 * std::numbers::pi / 180.0;
  //! and at most this much relative to the palm while it was lifted and held [rad]
  double max_lift_rotation = 15.0 * std::numbers::pi / 180.0;
  double max_hold_slip = 0.005;  //!< it moved at most this much relative to the palm [m]
};

//! Runs one grasp trial in a fresh world and returns its outcome and metrics. Thread-safe: each
//! call has its own world; the same spec and options give the same result to the last digit.
//! Throws ConfigError for bad input only (an unknown object, a form the hand does not have, an
//! offset beyond the hand's reach, a bad controller parameter, an unwritable trace file); the
//! physics never throws: a blow-up is Outcome::kError with reason "blow_up".
TrialResult run_trial(const TrialSpec& spec, const TrialOptions& options = {});

//! What every trial checks and plans before the hand moves, in simulation and on a real hand.
struct TrialPlan {
  const sim::ObjectModel* object = nullptr;  //!< the catalogue's entry of spec.object
  ControllerParams params;                   //!< the defaults with spec's overrides, validated
  GraspPlan plan;                            //!< for the object where it is expected
};

//! Checks a trial's inputs and plans its grasp. Throws ConfigError for an unknown object, a form
//! the hand does not have, an offset beyond the hand's reach or a bad controller parameter.
TrialPlan plan_trial(const TrialSpec& spec, const HandModel& hand,
                     const sim::ObjectCatalogue& objects);

//! The largest offset along either table axis that the hand can reach: half the opening [m].
double max_offset(const HandModel& hand) noexcept;

}  // namespace graspctl
