#pragma once
//! Where a campaign's trials run: the one dispatch point from a campaign's backend field to the
//! trial function the runner calls. "sim": each trial in its own ODE world. "can:IFACE": the real
//! hand on a SocketCAN interface, one trial at a time with an operator (trials/hand_trial.hpp).
//! "emulator": the very same real-hand path (the CAN driver, the hand's protocol, the operator's
//! guide and verdict) against the hand emulator on an in-process virtual bus, serving a held
//! simulated hand (sim/held_hand.hpp) with the object at the trial's offset: a rehearsal of a
//! real-hand campaign without the hand.

#include <string_view>

#include "trials/campaign.hpp"
#include "trials/hand_trial.hpp"
#include "trials/runner.hpp"

namespace graspctl {

//! What a real-hand backend needs from whoever runs the campaign (the console, the CLI).
struct RealHandSetup {
  //! The operator's side of every trial. Required by a real-hand backend; it must outlive the
  //! trial function, which calls it from the runner's one worker thread.
  TrialGuide* guide = nullptr;
  //! The trial's script and its emergency-stop flag (which must outlive the trial function too).
  HandTrialOptions trial;
  //! "emulator" only: the emulated hand keeps to the wall clock as the real hand does (false: it
  //! runs as fast as the machine computes it, for tests).
  bool real_time = true;
};

//! True for a backend whose trials run on a hand with an operator: "can:IFACE" and "emulator".
//! Such a backend is one hand: the runner runs its trials on one worker.
bool is_real_hand(std::string_view backend) noexcept;

//! Checks a campaign against what its backend can do, before anything is stored: the objects
//! exist in the catalogue (on every backend: the grasp is planned from the catalogue's dimensions
//! of the expected object, so a real object needs its entry in data/objects.toml too), the hand
//! has the forms, every offset is within the hand's reach and the controller overrides are known
//! parameters with valid values, and on "sim" every control cycle (fixed or swept) is a whole
//! number of physics steps. Throws ConfigError naming the problem.
void check_campaign(const Campaign& campaign);

//! The trial function of a backend. "sim" runs each trial in its own ODE world (sim/trial.hpp)
//! and ignores real_hand. "can:IFACE" opens the interface now (CanError when it cannot) and
//! drives that one hand for the whole run: it enables the hand at the first trial, clears a
//! fault the hand latched between trials (its watchdog while the result was stored, or an
//! emergency stop the operator has acknowledged by clearing the flag) before the next, and runs
//! each trial through run_hand_trial with real_hand's guide. "emulator" runs each trial through
//! run_hand_trial on a fresh emulated hand. A real-hand trial function throws (which stops the
//! campaign, storing nothing more) when a trial would start while the emergency-stop flag is
//! still set, or when the hand does not come back. Throws ConfigError for an unknown backend or a
//! real-hand backend without a guide.
TrialFunction trial_function(std::string_view backend, const RealHandSetup& real_hand = {});

}  // namespace graspctl
