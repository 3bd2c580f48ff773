#include "console/tui/quality_image.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "console/tui/map_image.hpp"
#include "controller/errors.hpp"
#include "trials/quality_summary.hpp"

namespace graspctl {
namespace {

constexpr double kBinMm = 5.0;  // the medians' bins for random placements

// where a record lies on the plot's axis, or NaN when it lies off the plotted row
struct Placement {
  bool random = false;
  bool along_x = true;
  double row_mm = 0.0;  // the other axis' offset of the plotted row
  double at(const QualityRecord& r) const {
    if (random) return std::round(std::hypot(r.offset_x_mm, r.offset_y_mm) / kBinMm) * kBinMm;
    const double across = along_x ? r.offset_y_mm : r.offset_x_mm;
    if (std::abs(across - row_mm) > 1e-6) return std::nan("");
    return along_x ? r.offset_x_mm : r.offset_y_mm;
  }
};

Placement placement_of(const std::vector<const QualityRecord*>& records, bool random) {
  Placement p;
  p.random = random;
  if (random) return p;
  // the row nearest each axis, and how many offsets it has
  const auto line = [&](bool along_x, double& row) {
    row = std::numeric_limits<double>::infinity();
    for (const QualityRecord* r : records) {
      const double across = along_x ? r->offset_y_mm : r->offset_x_mm;
      if (std::abs(across) < std::abs(row) - 1e-9) row = across;
    }
    std::vector<double> along;
    for (const QualityRecord* r : records) {
      const double across = along_x ? r->offset_y_mm : r->offset_x_mm;
      const double a = along_x ? r->offset_x_mm : r->offset_y_mm;
      if (std::abs(across - row) < 1e-6 && std::find(along.begin(), along.end(), a) == along.end())
        along.push_back(a);
    }
    return along.size();
  };
  double row_x = 0.0;
  double row_y = 0.0;
  const std::size_t nx = line(true, row_x);
  const std::size_t ny = line(false, row_y);
  p.along_x = nx >= ny;
  p.row_mm = p.along_x ? row_x : row_y;
  return p;
}

render::QualitySeries series_of(const std::vector<const QualityRecord*>& records,
                                const std::string& strategy, const Placement& where) {
  render::QualitySeries s;
  s.name = strategy == "adaptive" ? "adaptive" : "non-adaptive";
  std::map<double, std::vector<double>> held;  // every offset on the row, held grasps or none
  for (const QualityRecord* r : records) {
    const double at = where.at(*r);
    if (!std::isfinite(at) || r->strategy != strategy) continue;
    std::vector<double>& here = held[at];
    if (!r->success || !std::isfinite(r->grasp_epsilon)) continue;
    here.push_back(r->grasp_epsilon);
    s.offset_mm.push_back(at);
    s.epsilon.push_back(r->grasp_epsilon);
  }
  for (auto& [at, values] : held) {
    s.median_offset_mm.push_back(at);
    s.median.push_back(quartiles(std::move(values)).median);
  }
  return s;
}

}  // namespace

render::QualityPlot build_quality_plot(const TrialStore& store, const CampaignInfo& campaign,
                                       const GraspSetting& setting) {
  const std::vector<QualityRecord> all = store.quality_records(campaign.id);
  std::vector<const QualityRecord*> records;
  for (const QualityRecord& r : all)
    if (r.setting == setting) records.push_back(&r);
  const Placement where = placement_of(records, campaign.placement == "random");
  render::QualityPlot plot;
  const std::string swept = params_label(setting.params);
  plot.title = fmt::format("Grasp quality: {}, {} fingers, {}{}{} (campaign {})", setting.object,
                           setting.form, setting.approach, swept.empty() ? "" : ", " + swept,
                           engine_suffix(setting), campaign.name);
  plot.x_label = where.random
                     ? "distance from the expected position [mm]"
                     : fmt::format("offset along {} [mm], {} = {:g} mm", where.along_x ? "x" : "y",
                                   where.along_x ? "y" : "x", where.row_mm);
  for (const char* strategy : {"adaptive", "non_adaptive"}) {
    render::QualitySeries s = series_of(records, strategy, where);
    if (!s.median.empty()) plot.series.push_back(std::move(s));
  }
  const bool any = std::any_of(plot.series.begin(), plot.series.end(),
                               [](const auto& s) { return !s.epsilon.empty(); });
  if (!any)
    throw ConfigError(fmt::format(
        "campaign '{}', {}: no grasp held with a measured quality (a real hand measures none)",
        campaign.name, setting_name(setting)));
  return plot;
}

QualityPlotCounts write_quality_image(const TrialStore& store, const CampaignInfo& campaign,
                                      const GraspSetting& setting,
                                      const std::filesystem::path& path, int width, int height) {
  const render::QualityPlot plot = build_quality_plot(store, campaign, setting);
  render::write_quality_plot(plot, path, width, height);
  QualityPlotCounts n;
  for (const render::QualitySeries& s : plot.series)
    (s.name == "adaptive" ? n.adaptive : n.non_adaptive) = static_cast<int>(s.epsilon.size());
  return n;
}

}  // namespace graspctl
