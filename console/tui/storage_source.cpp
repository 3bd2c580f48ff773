#include "console/tui/storage_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include "console/tui/map_image.hpp"
#include "console/tui/quality_image.hpp"
#include "storage/output_guard.hpp"
#include "storage/runner_claims.hpp"
#include "storage/trial_store.hpp"

namespace graspctl::tui {

StorageSource::StorageSource(std::filesystem::path path) : path_(std::move(path)) {}

Database& StorageSource::db() {
  if (!db_) {
    std::error_code ec;
    if (!std::filesystem::exists(path_, ec)) {
      throw NoDatabaseYet(fmt::format(
          "database {} does not exist yet: press n to create a campaign (the file is made then)",
          path_.string()));
    }
    db_.emplace(Database::open(path_, Database::Mode::kReadOnly));
  }
  return *db_;
}

std::string to_text(const SqlValue& value) {
  if (std::holds_alternative<std::nullptr_t>(value)) return "";
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&value)) {
    if (!std::isfinite(*d)) return "";
    return fmt::format("{:g}", *d);
  }
  return std::get<std::string>(value);
}

namespace {

// another process's run of a campaign is said, not only seen as a bar that moves; a database of a
// schema before the runners table (read-only here, so not migrated) has none to say
std::vector<std::string> other_runners(const Database& db, std::int64_t campaign_id) {
  std::vector<std::string> out;
  if (db.schema_version() < 5) return out;  // the runners table came with version 5
  const ProcessIdentity self = this_process();
  for (const RunnerRecord& r : live_runners(db, campaign_id, self)) {
    if (r.process.pid != self.pid || r.process.host != self.host) out.push_back(describe(r));
  }
  return out;
}

}  // namespace

std::vector<CampaignInfo> StorageSource::campaigns() {
  try {
    const TrialStore store(db());
    std::vector<CampaignInfo> out;
    for (const CampaignProgress& p : store.list_campaigns()) {
      // the latest revision of each name stands for the campaign (they come by name, revision)
      if (!out.empty() && out.back().name == p.campaign.name) out.pop_back();
      CampaignInfo c;
      c.name = p.campaign.name;
      c.label = p.campaign.label;
      c.backend = p.campaign.backend;
      c.done = p.done;
      c.total = p.planned;
      for (const StrategyTally& t : p.strategies) {
        c.scores.push_back(StrategyScore{t.strategy, t.successes, t.attempts()});
      }
      c.runners = other_runners(db(), p.campaign.id);
      out.push_back(std::move(c));
    }
    return out;
  } catch (const Error&) {
    db_.reset();  // open again next time: the file may have been replaced or created
    throw;
  }
}

std::vector<TrialPace> StorageSource::trial_paces() {
  return TrialStore(db()).trial_paces();
}

std::vector<SuccessMap> StorageSource::maps(const std::string& campaign) {
  const TrialStore store(db());
  const graspctl::CampaignInfo info = store.require_campaign(campaign);
  std::vector<SuccessMap> out;
  // every planned cell, finished or not: the maps and their axes are the plan's from its start,
  // so that nothing moves under the operator as trials come in
  for (const graspctl::MapCell& cell : store.success_map(info.id)) {
    auto it = std::find_if(out.begin(), out.end(), [&](const SuccessMap& m) {
      return m.object == cell.setting.object && m.form == cell.setting.form &&
             m.approach == cell.setting.approach && m.params == cell.setting.params;
    });
    if (it == out.end()) {
      out.push_back(SuccessMap{cell.setting.object,
                               cell.setting.form,
                               cell.setting.approach,
                               cell.step_mm,
                               {},
                               cell.setting.params,
                               params_label(cell.setting.params)});
      it = out.end() - 1;
    }
    it->cells.push_back(MapCell{cell.offset_x_mm, cell.offset_y_mm, cell.adaptive.successes,
                                cell.adaptive.attempts(), cell.non_adaptive.successes,
                                cell.non_adaptive.attempts()});
  }
  return out;
}

Table StorageSource::trials(const std::string& campaign) {
  const TrialStore store(db());
  const QueryResult q =
      store.query(campaign.empty() ? std::nullopt : std::optional<std::string>(campaign), {});
  Table t;
  t.columns = q.columns;
  t.rows.reserve(q.rows.size());
  for (const auto& row : q.rows) {
    std::vector<std::string> text;
    text.reserve(row.size());
    for (const SqlValue& v : row)
      text.push_back(to_text(v));
    t.rows.push_back(std::move(text));
  }
  return t;
}

std::string StorageSource::write_map(const MapImageRequest& request) {
  check_command_files({{CommandFile::Kind::kDatabase, "the database", path_},
                       {CommandFile::Kind::kOutput, "the map", request.path, OutputFormat::kPng}});
  const TrialStore store(db());
  const graspctl::CampaignInfo info = store.require_campaign(request.campaign);
  const GraspSetting setting{request.object, request.form, request.approach, request.params};
  if (request.picture == MapImageRequest::Picture::kQuality) {
    const QualityPlotCounts n =
        write_quality_image(store, info, setting, request.path, request.width, request.height);
    return fmt::format(
        "Wrote {} ({}x{}): the grasp quality of {}, held: adaptive {}, "
        "non-adaptive {}.",
        request.path.string(), request.width, request.height, setting_name(setting), n.adaptive,
        n.non_adaptive);
  }
  const render::CoveredAreas a =
      write_campaign_map(store, info, setting, request.path, request.width, request.height);
  return fmt::format("Wrote {} ({}x{}): {} of {}, adaptive {:.0f} mm^2, non-adaptive {:.0f} mm^2.",
                     request.path.string(), request.width, request.height, setting_name(setting),
                     info.name, a.adaptive * 1e6, a.non_adaptive * 1e6);
}

}  // namespace graspctl::tui
