#pragma once
//! The four panes of the console, and the small drawing rules they share.

#include <string>
#include <string_view>
#include <vector>

#include "console/tui/app.hpp"
#include "console/tui/filter.hpp"
#include "console/tui/list_view.hpp"

namespace graspctl::tui {

//! "1 success", "2 successes": n and the word that goes with it.
std::string plural(int n, std::string_view one, std::string_view many);

//! A horizontal bar of width columns, filled to fraction (clamped to [0, 1]) with eighth blocks.
std::string bar(double fraction, int width);

//! What a map cell shows.
enum class CellClass {
  kNotRun,           //!< no trial finished there yet
  kNeither,          //!< trials ran, neither strategy reached a 50% success rate
  kBoth,             //!< both strategies succeed (green)
  kAdaptiveOnly,     //!< only the adaptive strategy succeeds (red, A, as in the PNG)
  kNonAdaptiveOnly,  //!< only the non-adaptive one succeeds (blue, N)
};
//! A strategy succeeds in a cell when at least half of its trials there succeed (the rule of the
//! summaries' success area).
CellClass classify(const MapCell& cell) noexcept;
//! The one-column glyph a cell is drawn with: its shape says the class (blocks: both succeed, A:
//! only adaptive, N: only non-adaptive, dots: neither), so that the map reads without colour;
//! its density or case the success rate (the terminal's version of the image's opacity).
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
  std::string filter() const override { return filter_.text(); }
  void set_filter(const std::string& text) override;
  //! Puts the cursor on the campaign once the list shows it (a campaign just started).
  void follow(const std::string& name) { follow_ = name; }

 private:
  std::vector<CampaignInfo> visible() const;
  //! Starts the campaign of a preset or a file; one stored already is offered to resume or to
  //! store as a new revision.
  void new_campaign(const std::string& text);
  void start(const RunRequest& request);
  ListCursor cursor_;
  Filter filter_;
  std::string follow_;  // the campaign the cursor goes to when it is listed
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
  void export_png(MapImageRequest::Picture picture = MapImageRequest::Picture::kMap);

 private:
  int map_ = 0;               // which of the campaign's maps
  double cursor_x_mm_ = 0.0;  // the cursor's offset: it starts on the zero-offset cell [mm]
  double cursor_y_mm_ = 0.0;
};

class QueryPane final : public Pane {
 public:
  using Pane::Pane;
  std::string title() const override { return "Query"; }
  void draw(Canvas& canvas, int top, int height) override;
  bool handle(const Key& key) override;
  std::vector<KeyHint> hints() const override;
  std::vector<KeyHint> help() const override;
  //! Not while the row view is open: its keys are its own.
  bool filterable() const override { return !detail_; }
  std::string filter() const override { return filter_.text(); }
  void set_filter(const std::string& text) override;

 private:
  //! Rows of the current table that pass the filter, in the order of the sort.
  std::vector<const std::vector<std::string>*> rows(const Table& table) const;
  void export_csv(const std::string& path);
  //! The detail view: every column of the row under the cursor, one per line.
  void draw_detail(Canvas& c, int top, int height, const Table& t,
                   const std::vector<std::string>& row);
  bool handle_detail(const Key& key);

  ListCursor cursor_;
  Filter filter_;
  std::vector<std::string> filter_columns_;
  std::vector<std::size_t> order_;  // the table's columns in the order shown: key columns first
  int column_ = 0;                  // the column cursor, an index into order_
  int first_column_ = 0;            // the first column shown (horizontal scroll)
  std::string sort_column_;         // sorted by this column ("": the database's order)
  bool sort_descending_ = false;
  bool detail_ = false;  // the detail view of the row under the cursor is open
  int detail_top_ = 0;   // its first line shown
};

//! The columns of a trial table in the order the query pane shows them: the ones a triage looks
//! at first (object, form, approach, strategy, offsets, outcome, failure reason), then the rest
//! in the table's order. Indices into columns.
std::vector<std::size_t> triage_order(const std::vector<std::string>& columns);
//! Rows sorted by one column (numbers as numbers, text as text; empty cells last), stable.
void sort_rows(std::vector<const std::vector<std::string>*>& rows, std::size_t column,
               bool descending);

}  // namespace graspctl::tui
