#pragma once
//! The four panes of the console, and the small drawing rules they share.

#include <string>
#include <vector>

#include "console/tui/app.hpp"
#include "console/tui/filter.hpp"
#include "console/tui/list_view.hpp"

namespace graspctl::tui {

//! A horizontal bar of width columns, filled to fraction (clamped to [0, 1]) with eighth blocks.
std::string bar(double fraction, int width);

//! What a map cell shows.
enum class CellClass {
  kNotRun,           //!< no trial finished there yet
  kNeither,          //!< trials ran, neither strategy reached a 50% success rate
  kBoth,             //!< both strategies succeed (green)
  kAdaptiveOnly,     //!< only the adaptive strategy succeeds (red)
  kNonAdaptiveOnly,  //!< only the non-adaptive one succeeds (blue)
};
//! A strategy succeeds in a cell when at least half of its trials there succeed (the rule of the
//! summaries' success area).
CellClass classify(const MapCell& cell) noexcept;
//! The two-column glyph of a cell: its density shows the success rate of the strategies that
//! succeed there (the terminal's version of the image's opacity).
std::string cell_glyph(const MapCell& cell);

class CampaignsPane final : public Pane {
 public:
  using Pane::Pane;
  std::string title() const override { return "Campaigns"; }
  void draw(Canvas& canvas, int top, int height) override;
  bool handle(const Key& key) override;
  std::vector<KeyHint> hints() const override;
  std::vector<KeyHint> help() const override;
  bool filterable() const override { return true; }
  std::string filter() const override { return filter_; }
  void set_filter(const std::string& text) override;

 private:
  std::vector<CampaignInfo> visible() const;
  ListCursor cursor_;
  std::string filter_;
};

class LivePane final : public Pane {
 public:
  using Pane::Pane;
  std::string title() const override { return "Live"; }
  void draw(Canvas& canvas, int top, int height) override;
  bool handle(const Key& key) override;
  std::vector<KeyHint> hints() const override;
  std::vector<KeyHint> help() const override;
};

class MapPane final : public Pane {
 public:
  using Pane::Pane;
  std::string title() const override { return "Map"; }
  void draw(Canvas& canvas, int top, int height) override;
  bool handle(const Key& key) override;
  std::vector<KeyHint> hints() const override;
  std::vector<KeyHint> help() const override;
  //! Asks where to write the map shown as PNG (the picture of `graspctl export map`), then has the
  //! database worker write it; the status line says where it went.
  void export_png();

 private:
  int map_ = 0;  // which of the campaign's maps
  int cx_ = 0;   // cursor cell, counted from the smallest offset
  int cy_ = 0;
  bool placed_ = false;  // the cursor starts on the zero-offset cell
};

class QueryPane final : public Pane {
 public:
  using Pane::Pane;
  std::string title() const override { return "Query"; }
  void draw(Canvas& canvas, int top, int height) override;
  bool handle(const Key& key) override;
  std::vector<KeyHint> hints() const override;
  std::vector<KeyHint> help() const override;
  bool filterable() const override { return true; }
  std::string filter() const override { return filter_.text(); }
  void set_filter(const std::string& text) override;

 private:
  //! Rows of the current table that pass the filter.
  std::vector<const std::vector<std::string>*> rows(const Table& table) const;
  void export_csv(const std::string& path);

  ListCursor cursor_;
  Filter filter_;
  std::vector<std::string> filter_columns_;
  int first_column_ = 0;  // horizontal scroll
};

}  // namespace graspctl::tui
