#include "console/tui/list_view.hpp"

#include <algorithm>

namespace graspctl::tui {

void ListCursor::set_count(int count) noexcept {
  count_ = std::max(count, 0);
  follow();
}

void ListCursor::set_page(int rows) noexcept {
  page_ = std::max(rows, 1);
  follow();
}

void ListCursor::select(int index) noexcept {
  selected_ = index;
  follow();
}

bool ListCursor::handle(const Key& key) noexcept {
  using K = Key::Kind;
  // j and k as in vi, htop and k9s
  if (key.is(U'j')) return handle(Key::of(K::kDown));
  if (key.is(U'k')) return handle(Key::of(K::kUp));
  switch (key.kind) {
    case K::kUp:
      selected_ -= 1;
      break;
    case K::kDown:
      selected_ += 1;
      break;
    case K::kPageUp:
      selected_ -= page_;
      break;
    case K::kPageDown:
      selected_ += page_;
      break;
    case K::kHome:
      selected_ = 0;
      break;
    case K::kEnd:
      selected_ = count_ - 1;
      break;
    default:
      return false;
  }
  follow();
  return true;
}

void ListCursor::follow() noexcept {
  selected_ = std::clamp(selected_, 0, std::max(count_ - 1, 0));
  // keep the cursor in the window, and the window as full as the list allows
  if (selected_ < top_) top_ = selected_;
  if (selected_ >= top_ + page_) top_ = selected_ - page_ + 1;
  top_ = std::clamp(top_, 0, std::max(count_ - page_, 0));
}

}  // namespace graspctl::tui
