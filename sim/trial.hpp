#pragma once
//! One grasp trial in the simulation (its types are protocol/trial_types.hpp). The outcome comes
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
#include "controller/hand_model.hpp"
#include "protocol/disturbance.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_plan.hpp"
#include "protocol/trial_types.hpp"
#include "sim/scene.hpp"

namespace graspctl {

//! How to run a trial: the hand, the objects, the script's timing, the stability criterion, and
//! optional outputs. Every default is documented in docs/simulation.md.
struct TrialOptions {
  const HandModel* hand = nullptr;                  //!< null: default_hand_model()
  const ObjectCatalogue* objects = nullptr;         //!< null: the shipped catalogue
  std::filesystem::path trace_csv;                  //!< every cycle as CSV; empty: no trace
  std::function<void(const TrialCycle&)> observer;  //!< called after every cycle; may be empty
  const std::atomic<bool>* stop = nullptr;  //!< when it turns true the trial ends ("stopped")
  //! end the trial once its outcome can no longer change (the object left alone at rest out of
  //! the hand's reach) instead of running the script to its end; the outcome is the same
  bool end_when_decided = true;
  //! measure the grasp's quality at the end (TrialMetrics::grasp_epsilon; 3-18 ms a trial,
  //! docs/quality.md)
  bool grasp_quality = true;
  HandLink hand_link;          //!< empty: the controller talks to the simulated hand directly
  sim::PhysicsParams physics;  //!< the world's parameters

  // the script
  double settle_time = 0.2;         //!< fingers settle open before the arm moves [s]
  double approach_distance = 0.08;  //!< the arm starts this far back from the pre-grasp pose [m]
  double approach_time = 1.0;       //!< [s]
  double closing_timeout = 4.0;     //!< the arm lifts anyway after this long [s]
  //! the arm lifts as soon as the closing has come to rest (controller/closing_rest.hpp): every
  //! finger of the form has made its contact or given up, and every joint of the form has been
  //! slower than rest_speed for rest_duration, not before rest_earliest into the closing
  double rest_speed = ClosingRestParams{}.speed;        //!< [rad/s]
  double rest_duration = ClosingRestParams{}.duration;  //!< 0 turns the test off [s]
  double rest_earliest = ClosingRestParams{}.earliest;  //!< [s]
  double squeeze_wait = 0.4;                            //!< kGrasped to lift [s]
  double lift_height = 0.1;                             //!< [m]
  double lift_time = 1.0;                               //!< [s]
  double hold_time = 1.0;                               //!< [s]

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

}  // namespace graspctl
