#include "console/trial_pictures.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/virtual_springs.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"

namespace graspctl {

TrialPictures::TrialPictures(const TrialSpec& spec, std::string snapshot_path,
                             const std::string& at, std::string plot_path)
    : snapshot_path_(std::move(snapshot_path)), plot_path_(std::move(plot_path)) {
  if (!at.empty()) {
    double seconds = 0.0;
    const auto [ptr, ec] = std::from_chars(at.data(), at.data() + at.size(), seconds);
    if (ec == std::errc() && ptr == at.data() + at.size()) {
      if (!std::isfinite(seconds) || seconds < 0) {
        throw ConfigError(fmt::format("--at {}: expected a time of at least 0 s", at));
      }
      at_time_ = seconds;
    } else {
      for (TrialStage s : {TrialStage::kSettle, TrialStage::kApproach, TrialStage::kClose,
                           TrialStage::kSqueeze, TrialStage::kLift, TrialStage::kHold}) {
        if (at == to_string(s)) at_stage_ = s;
      }
      if (!at_stage_) {
        throw ConfigError(fmt::format(
            "--at {}: expected seconds or a phase (settle, approach, close, squeeze, lift, hold)",
            at));
      }
    }
  }
  caption_ = fmt::format("{}, {} fingers, {}, {}, offset ({:.0f}, {:.0f}) mm", spec.object,
                         spec.form, to_string(spec.approach), to_string(spec.strategy),
                         spec.offset_x * 1e3, spec.offset_y * 1e3);
  if (!plot_path_.empty()) {
    // the spring network of the plan, for the springs' names and order
    const HandModel& hand = default_hand_model();
    const ObjectModel& o = ObjectCatalogue::default_catalogue().get(spec.object);
    const GraspPlan plan = plan_grasp(hand, spec.form, spec.approach, expected_object(o));
    const SpringNetwork springs(
        std::span<const int>(plan.form.data(), static_cast<std::size_t>(plan.form_size)),
        std::span<const double>(plan.rest_lengths.data(),
                                static_cast<std::size_t>(plan.form_size - 1)),
        ControllerParams{});
    trace_ = std::make_unique<render::TraceRecorder>(hand, springs, caption_);
    trace_->reserve(8000);
  }
}

void TrialPictures::observe(const TrialCycle& cycle) {
  if (trace_ && cycle.diagnostics != nullptr) trace_->record(cycle.time, *cycle.diagnostics);
  if (snapshot_path_.empty() || cycle.scene == nullptr) return;
  // the asked moment once, or the latest cycle when no moment was asked for
  const bool asked = at_time_ || at_stage_;
  if (asked && scene_) return;
  if (at_time_ && cycle.time < *at_time_) return;
  if (at_stage_ && cycle.stage != *at_stage_) return;
  if (!asked && std::lround(cycle.time * 1e3) % 20 != 0) return;  // every 20 ms is enough
  scene_ = render::scene_from_snapshot(
      cycle.scene->snapshot(),
      fmt::format("{}, {}, t = {:.2f} s", caption_, to_string(cycle.stage), cycle.time));
}

void TrialPictures::write() const {
  if (!snapshot_path_.empty()) {
    if (!scene_) {
      throw render::RenderError(fmt::format(
          "--snapshot {}: the trial ended before the moment asked for with --at", snapshot_path_));
    }
    render::render_snapshot(*scene_, render::View::three_quarter(*scene_), snapshot_path_);
  }
  if (trace_) render::render_trace_plot(trace_->data(), plot_path_);
}

}  // namespace graspctl
