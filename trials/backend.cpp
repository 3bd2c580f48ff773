#include "trials/backend.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "drivers/can_hand_backend.hpp"
#include "drivers/clock.hpp"
#include "drivers/socketcan.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/held_hand.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"
#include "sim/trial_parameters.hpp"
#include "trials/can_link.hpp"

namespace graspctl {
namespace {

// a simulated hand that keeps to the wall clock, as the real hand's electronics do: each cycle
// ends no earlier than one period after the previous one (a hand that fell far behind starts
// afresh rather than rushing to catch up)
class WallClockHand final : public HandBackend {
 public:
  explicit WallClockHand(HandBackend& hand) : hand_(hand) {}
  const HandModel& model() const noexcept override { return hand_.model(); }
  double cycle_period() const noexcept override { return hand_.cycle_period(); }
  BackendStatus read(HandState& out) noexcept override { return hand_.read(out); }
  BackendStatus write(const TorqueCommand& command) noexcept override {
    return hand_.write(command);
  }
  BackendStatus wait_next_cycle() noexcept override {
    const BackendStatus st = hand_.wait_next_cycle();
    const double period = hand_.cycle_period();
    const double now = clock_.now();
    if (std::isnan(next_) || now > next_ + 10 * period) {
      next_ = now + period;
    } else {
      clock_.sleep_until(next_);
      next_ += period;
    }
    return st;
  }
  FaultReport fault() const noexcept override { return hand_.fault(); }

 private:
  HandBackend& hand_;
  can::SteadyClock clock_;
  double next_ = std::numeric_limits<double>::quiet_NaN();
};

void refuse_while_stopped(const HandTrialOptions& options) {
  if (options.emergency_stop != nullptr && options.emergency_stop->load())
    throw Error(
        "the emergency stop is still on: acknowledge it, then run the campaign again to resume "
        "with the next trial");
}

// the real hand on a SocketCAN interface, one for the whole run
struct CanSession {
  std::string backend;
  std::mutex mutex;  // one trial at a time: it is one hand
  std::unique_ptr<can::CanHandBackend> hand;
  bool started = false;
};

TrialResult run_on_can(CanSession& s, const RealHandSetup& setup, const TrialSpec& spec) {
  std::lock_guard lock(s.mutex);
  refuse_while_stopped(setup.trial);
  if (!s.started) {
    s.hand->start();
    s.started = true;
  } else {
    // between trials nobody commanded the hand: its watchdog may have made it limp, or an
    // emergency stop the operator has acknowledged is still latched; motion resumes only from
    // a fresh state
    s.hand->drain();
    if (s.hand->fault().code != FaultCode::kNone && s.hand->recover() != BackendStatus::kOk)
      throw can::CanError(fmt::format("{}: the hand did not come back after {} ({})", s.backend,
                                      to_string(s.hand->fault().code),
                                      s.hand->fault().message.data()));
  }
  return run_hand_trial(spec, *s.hand, *setup.guide, setup.trial);
}

// the emulated hand for one trial: the held simulated hand with the object at the trial's
// offset, served by the hand emulator on an in-process bus, driven through the CAN driver
TrialResult run_on_emulator(std::mutex& mutex, const RealHandSetup& setup, const TrialSpec& spec) {
  std::lock_guard lock(mutex);
  refuse_while_stopped(setup.trial);
  sim::HeldHandSetup held_setup;
  held_setup.object = &ObjectCatalogue::default_catalogue().get(spec.object);
  held_setup.form = spec.form;
  held_setup.approach = spec.approach;
  held_setup.offset_x = spec.offset_x;
  held_setup.offset_y = spec.offset_y;
  held_setup.seed = spec.seed;
  ControllerParams params;
  apply_trial_parameters(spec.params, {&params});
  held_setup.cycle_period = params.cycle_period;
  sim::HeldHand held(held_setup);
  WallClockHand paced(held.backend());
  HandBackend& served = setup.real_time ? static_cast<HandBackend&>(paced)
                                        : static_cast<HandBackend&>(held.backend());
  CanLinkConfig config;  // its generous lockstep deadlines: the machine may be busy
  CanLink link(served, config);
  return run_hand_trial(spec, link.driver(), *setup.guide, setup.trial);
}

// every grasp of the campaign can be planned (the plan depends on the expected object, form and
// approach, not on the offset): refused here, before anything is stored, and not after the
// trials of the grasps before it have run
void check_grasp_plans(const Campaign& campaign, const std::string& where) {
  for (const CampaignGrasp& g : campaign.grasps) {
    TrialSpec spec;
    spec.object = g.object;
    spec.form = g.form;
    spec.approach = g.approach;
    try {
      plan_trial(spec, default_hand_model(), ObjectCatalogue::default_catalogue());
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}: the {} {}-finger {} grasp cannot be planned: {}", where,
                                    g.object, g.form, to_string(g.approach), e.what()));
    }
  }
}

}  // namespace

bool is_real_hand(std::string_view backend) noexcept {
  return backend == "emulator" || backend.starts_with("can:");
}

void check_campaign(const Campaign& campaign) {
  const std::string where = fmt::format("campaign '{}'", campaign.name);
  // every backend plans its grasps from the catalogue's dimensions of the expected object
  const ObjectCatalogue& objects = ObjectCatalogue::default_catalogue();
  for (const CampaignGrasp& g : campaign.grasps)
    if (!objects.contains(g.object)) {
      std::string ids;
      for (const auto& o : objects.objects())
        ids += (ids.empty() ? "" : ", ") + o.id;
      throw ConfigError(fmt::format("{}: no object called '{}' in the catalogue (objects: {})",
                                    where, g.object, ids));
    }
  const HandModel& hand = default_hand_model();
  for (const CampaignGrasp& g : campaign.grasps)
    if (!hand.has_form(g.form))
      throw ConfigError(
          fmt::format("{}: the hand {} has no {}-finger form", where, hand.name(), g.form));
  // every offset within reach, in the same units the simulation checks
  const double reach_mm = max_offset(hand) * 1e3;
  double largest = 0.0;
  if (const auto* grid = std::get_if<GridPlacement>(&campaign.placement)) {
    largest = std::max({std::abs(grid->x_min_mm), std::abs(grid->x_max_mm),
                        std::abs(grid->y_min_mm), std::abs(grid->y_max_mm)});
  } else {
    largest = std::get<RandomPlacement>(campaign.placement).radius_mm;
  }
  if (largest > reach_mm + 1e-9)
    throw ConfigError(
        fmt::format("{}: offsets up to {:g} mm are beyond the hand's reach (at most "
                    "{:.0f} mm along each axis)",
                    where, largest, reach_mm));
  ControllerParams params;
  for (const auto& [name, value] : campaign.controller)
    params.set(name, value);
  try {
    params.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: [controller]: {}", where, e.what()));
  }
  // every combination of swept values is a setting a simulated trial can run (the campaign
  // reader refuses one at its line; a plan stored by an older build is checked here)
  if (campaign.backend == "sim") {
    for (const ParameterValues& combination : campaign.sweep_combinations()) {
      ParameterValues setting(campaign.controller.begin(), campaign.controller.end());
      setting.insert(setting.end(), combination.begin(), combination.end());
      try {
        check_simulated_setting(setting);
      } catch (const ConfigError& e) {
        throw ConfigError(fmt::format("{}: [sweep]: {}", where, e.what()));
      }
    }
  }
  check_grasp_plans(campaign, where);
}

TrialFunction trial_function(std::string_view backend, const RealHandSetup& real_hand) {
  if (backend == "sim") {
    return [](const TrialSpec& spec) { return run_trial(spec, TrialOptions{}); };
  }
  if (!is_real_hand(backend))
    throw ConfigError(
        fmt::format("backend '{}': unknown (expected 'sim', 'can:IFACE' or 'emulator')", backend));
  if (real_hand.guide == nullptr)
    throw ConfigError(fmt::format(
        "backend '{}': a real-hand campaign needs an operator to guide it (a terminal or the "
        "console)",
        backend));
  const RealHandSetup setup = real_hand;
  if (backend == "emulator") {
    auto mutex = std::make_shared<std::mutex>();
    return [setup, mutex](const TrialSpec& spec) { return run_on_emulator(*mutex, setup, spec); };
  }
  auto session = std::make_shared<CanSession>();
  session->backend = std::string(backend);
  session->hand = can::open_can_backend(std::string(backend), default_hand_model(),
                                        can::default_config(can::BusMode::kFd));
  return [setup, session](const TrialSpec& spec) { return run_on_can(*session, setup, spec); };
}

}  // namespace graspctl
