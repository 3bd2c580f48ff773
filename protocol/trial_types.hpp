#pragma once
//! What a grasp trial is, on any backend: its inputs (TrialSpec), the stages of its script, what
//! it measured (TrialMetrics) and its result (TrialResult). The simulated and the real-hand trial
//! both speak these types; neither needs the other's libraries for them.

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controller/grasp_types.hpp"
#include "controller/hand_backend.hpp"
#include "controller/hand_state.hpp"
#include "protocol/disturbance.hpp"

namespace graspctl {

namespace sim {
class Scene;
}  // namespace sim

//! The physics engine a simulated trial runs on (docs/simulation.md); a real hand's trial has
//! none.
enum class Engine : std::uint8_t { kOde = 0, kMujoco = 1 };

//! "ode" or "mujoco".
const char* to_string(Engine engine) noexcept;
//! The engine of that name; nullopt for any other text.
std::optional<Engine> parse_engine(std::string_view name) noexcept;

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
  //! the disturbance test after the hold, on a success (docs/quality.md); a simulated trial's
  //! only: a real hand refuses any kind but none
  DisturbanceParams disturbance;
  //! the physics engine of a simulated trial; a real hand's trial ignores it
  Engine engine = Engine::kOde;
};

enum class Outcome : std::uint8_t { kSuccess = 0, kFailure = 1, kError = 2 };

//! "success", "failure" or "error".
const char* to_string(Outcome outcome) noexcept;

//! A contact time (TrialMetrics) as a person reads it: "0.44 s after the closing began", or
//! "0.08 s before the closing began" for a contact made while the hand still approached.
std::string contact_time_text(double time_from_closing, int decimals);

inline constexpr double kNotSeen = std::numeric_limits<double>::quiet_NaN();
//! TrialMetrics::approach_strike of the palm
inline constexpr int kPalmStrike = kMaxFingers;

//! What a trial measured. Times are from the start of the finger closing [s] (a contact made
//! while the hand still approached has a negative time); distances [m];
//! angles [rad]; forces [N]. Per-finger arrays are indexed by the hand model's finger index;
//! entries of fingers not in the form are NaN.
struct TrialMetrics {
  //! horizontal travel of the object's centre of mass while the fingers closed
  double approach_displacement = 0.0;
  double approach_tilt = 0.0;     //!< object's largest tilt while the fingers closed
  int first_contact_finger = -1;  //!< finger that touched first (-1: none did)
  //! what struck the object before the closing began with a part but a fingertip pad (the
  //! approach-clearance rule, docs/controller.md): a finger whose proximal or medial link did,
  //! kPalmStrike for the palm, -1 for nothing (simulation only; not stored)
  int approach_strike = -1;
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
  int solver_messages = 0;      //!< the engine's messages (LCP or other warnings) in the trial
  //! the grasp's quality from the fingers' contacts with the object at the end of the trial
  //! (docs/quality.md): the Ferrari-Canny epsilon [-], the wrench space's volume [-] and the
  //! contact points it was built from; NaN and -1 where not measured (a real hand, an error, a
  //! trial that did not ask for it)
  double grasp_epsilon = kNotSeen;
  double grasp_volume = kNotSeen;
  int grasp_contacts = -1;
  //! the disturbance test after the hold (protocol/disturbance.hpp), on a success only: per pull
  //! direction (kPullDirections) the largest force held before the object moved in the hand
  //! [N] (the ramp's end force when it never moved); NaN where not run
  std::array<double, 6> pull_held_force{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
  //! per pull direction: 1 when the object moved in the hand before the ramp ended, 0 when it
  //! never did; -1 where not run
  std::array<int, 6> pull_moved{-1, -1, -1, -1, -1, -1};
  //! whether the grasp recovered from the bump: 1 or 0; -1 where not run
  int bump_recovered = -1;
  //! the trial ended before its script did, once its outcome could no longer change (the object
  //! left alone at rest out of the hand's reach); simulated_time is then the time it ran
  bool ended_when_decided = false;
};

//! Wall-clock time a trial took, split by what it did [s]. Not part of the outcome: it differs
//! from run to run (everything else in a TrialResult replays exactly).
struct TrialTiming {
  double physics = 0.0;     //!< stepping the hand: the ODE world, or the real hand's cycles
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
  //! the operator's judgement of a manual bump or pull after the hold of a real-hand trial: 1
  //! the grasp held, 0 it did not; -1 not tried (and on every simulated trial)
  int manual_disturbance = -1;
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
//! during the call only.
struct TrialCycle {
  double time = 0.0;  //!< since the start of the trial [s]
  TrialStage stage = TrialStage::kSettle;
  const HandState* state = nullptr;          //!< what the controller measured
  const Diagnostics* diagnostics = nullptr;  //!< what the controller did
  //! the simulated world (ground truth: every body's shape and pose, Scene::snapshot()); null on
  //! a real hand
  const sim::Scene* scene = nullptr;
};

}  // namespace graspctl
