#pragma once
//! The line an operator types on the status line (a filter, a path, a trial): the editing keys of
//! a shell (Backspace, Ctrl-U the whole line, Ctrl-W the last word), Up and Down through what was
//! typed before at the same prompt, and Tab completing from a list of candidates. Pure state, no
//! drawing, so that it can be tested on its own.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "console/tui/terminal.hpp"

namespace graspctl::tui {

class LineEditor {
 public:
  //! Starts editing text; Up recalls the entries of history (oldest first).
  void start(std::string text, std::vector<std::string> history = {},
             std::vector<std::string> candidates = {});
  //! Handles an editing key; false for a key it has no use for (Enter, Esc, ...).
  bool handle(const Key& key);
  const std::string& text() const noexcept { return text_; }
  //! The candidates that start with the text typed so far.
  std::vector<std::string> matches() const;

 private:
  void complete();
  std::string text_;
  std::vector<std::string> history_;
  std::vector<std::string> candidates_;
  std::size_t recalled_ = 0;  // history_.size(): the line being typed, not a recalled one
  std::string typed_;         // the line being typed while a recalled one shows
};

//! What was entered at each prompt, by the prompt's name; repeated and empty entries are not kept
//! twice.
class PromptHistory {
 public:
  void add(const std::string& prompt, const std::string& entry);
  std::vector<std::string> of(const std::string& prompt) const;

 private:
  std::map<std::string, std::vector<std::string>> entries_;
};

}  // namespace graspctl::tui
