#pragma once
//! The console's view of a trial database, through the storage layer's read API. Opens the file
//! read-only (the console's own writes go through the campaign runner's connection), so a campaign
//! that runs in another process or in the console's run worker writes while this one reads.

#include <filesystem>
#include <memory>
#include <optional>

#include "console/tui/data.hpp"
#include "storage/database.hpp"

namespace graspctl::tui {

class StorageSource final : public DataSource {
 public:
  //! Remembers the path; the file is opened on first use and re-opened after an error, so that a
  //! database created after the console started (by its first campaign) is picked up.
  explicit StorageSource(std::filesystem::path path);

  std::vector<CampaignInfo> campaigns() override;
  std::vector<SuccessMap> maps(const std::string& campaign) override;
  Table trials(const std::string& campaign) override;
  std::string write_map(const MapImageRequest& request) override;
  std::vector<TrialPace> trial_paces() override;

 private:
  Database& db();
  std::filesystem::path path_;
  std::optional<Database> db_;
};

//! Converts a database value to the text the console shows ("" for NULL, numbers without
//! trailing zeros).
std::string to_text(const SqlValue& value);

}  // namespace graspctl::tui
