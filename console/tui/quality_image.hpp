#pragma once
//! A setting's grasp-quality plot as an image (docs/quality.md): the epsilon of every grasp held
//! against the offset, per strategy, from the trial database. The one builder behind
//! `graspctl export quality` and the console map pane's quality view.

#include <filesystem>

#include "render/quality_plot.hpp"
#include "storage/trial_store.hpp"

namespace graspctl {

//! The quality plot of one setting. On a grid, along the axis the campaign spans more cells of
//! (x unless it spans more along y), on the row nearest that axis; for random placements,
//! against the distance from the expected position, with medians per 5 mm. Throws ConfigError
//! when no grasp of the setting held with a measured quality (a real hand measures none).
render::QualityPlot build_quality_plot(const TrialStore& store, const CampaignInfo& campaign,
                                       const GraspSetting& setting);

//! The figures of a written plot: how many held grasps it shows per strategy.
struct QualityPlotCounts {
  int adaptive = 0;
  int non_adaptive = 0;
};

//! Builds the plot and writes it as PNG to path at width x height pixels.
QualityPlotCounts write_quality_image(const TrialStore& store, const CampaignInfo& campaign,
                                      const GraspSetting& setting,
                                      const std::filesystem::path& path, int width, int height);

}  // namespace graspctl
