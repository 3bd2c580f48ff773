#include "console/tui/line_editor.hpp"

#include <algorithm>

#include "console/tui/canvas.hpp"

namespace graspctl::tui {
namespace {

// drops the last UTF-8 character
void pop_character(std::string& s) {
  while (!s.empty()) {
    const auto c = static_cast<unsigned char>(s.back());
    s.pop_back();
    if ((c & 0xC0) != 0x80) return;  // not a continuation byte: the character's first
  }
}

std::string utf8(char32_t ch) {
  return narrow(std::wstring(1, static_cast<wchar_t>(ch)));
}

}  // namespace

void LineEditor::start(std::string text, std::vector<std::string> history,
                       std::vector<std::string> candidates) {
  text_ = std::move(text);
  history_ = std::move(history);
  candidates_ = std::move(candidates);
  recalled_ = history_.size();
  typed_.clear();
}

std::vector<std::string> LineEditor::matches() const {
  std::vector<std::string> out;
  for (const std::string& c : candidates_)
    if (c.starts_with(text_)) out.push_back(c);
  return out;
}

void LineEditor::complete() {
  const std::vector<std::string> m = matches();
  if (m.empty()) return;
  // the longest prefix that every match shares
  std::string common = m.front();
  for (const std::string& c : m) {
    std::size_t n = 0;
    while (n < common.size() && n < c.size() && common[n] == c[n])
      ++n;
    common.resize(n);
  }
  if (common.size() > text_.size()) text_ = common;
}

bool LineEditor::handle(const Key& key) {
  using K = Key::Kind;
  switch (key.kind) {
    case K::kChar:
      text_ += utf8(key.ch);
      return true;
    case K::kBackspace:
      pop_character(text_);
      return true;
    case K::kCtrlU:
      text_.clear();
      return true;
    case K::kCtrlW: {
      // the spaces before the cursor, then the word
      while (!text_.empty() && text_.back() == ' ')
        text_.pop_back();
      const std::size_t space = text_.find_last_of(' ');
      text_.resize(space == std::string::npos ? 0 : space + 1);
      return true;
    }
    case K::kTab:
      complete();
      return true;
    case K::kUp:
      if (recalled_ == 0) return true;
      if (recalled_ == history_.size()) typed_ = text_;
      text_ = history_[--recalled_];
      return true;
    case K::kDown:
      if (recalled_ >= history_.size()) return true;
      ++recalled_;
      text_ = recalled_ == history_.size() ? typed_ : history_[recalled_];
      return true;
    default:
      return false;
  }
}

void PromptHistory::add(const std::string& prompt, const std::string& entry) {
  if (entry.empty()) return;
  std::vector<std::string>& list = entries_[prompt];
  std::erase(list, entry);
  list.push_back(entry);
}

std::vector<std::string> PromptHistory::of(const std::string& prompt) const {
  const auto it = entries_.find(prompt);
  return it == entries_.end() ? std::vector<std::string>{} : it->second;
}

}  // namespace graspctl::tui
