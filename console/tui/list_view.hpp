#pragma once
//! The cursor and scroll position of a list that is taller than its window: arrows move by one,
//! PgUp and PgDn by a page, Home and End to the ends; the window scrolls so that the cursor stays
//! visible. Pure state, no drawing, so that it can be tested on its own.

#include "console/tui/terminal.hpp"

namespace graspctl::tui {

class ListCursor {
 public:
  //! Number of items; the cursor is clamped into the new range.
  void set_count(int count) noexcept;
  //! Number of visible rows (at least 1); the scroll position follows.
  void set_page(int rows) noexcept;
  //! Moves for Up, Down, PgUp, PgDn, Home and End; returns false for any other key.
  bool handle(const Key& key) noexcept;
  void select(int index) noexcept;

  int count() const noexcept { return count_; }
  int page() const noexcept { return page_; }
  //! Index of the item under the cursor (0 when the list is empty).
  int selected() const noexcept { return selected_; }
  //! Index of the first visible item.
  int top() const noexcept { return top_; }
  bool empty() const noexcept { return count_ == 0; }

 private:
  void follow() noexcept;
  int count_ = 0;
  int page_ = 1;
  int selected_ = 0;
  int top_ = 0;
};

}  // namespace graspctl::tui
