#pragma once
//! The form in which the operator judges a real-hand trial: the outcome (success, failure,
//! error), a reason (picked from the words TrialResult uses, or typed), on a success the judgement
//! of a manual bump or pull of the held grasp (not tried, held, lost), and a note. It is drawn as a
//! dialog over the pane; the console gives it every key but the emergency stop.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "console/tui/canvas.hpp"
#include "console/tui/terminal.hpp"
#include "protocol/trial_types.hpp"
#include "trials/hand_trial.hpp"

namespace graspctl::tui {

//! The reasons offered for an outcome: the physical failures of TrialResult for a failure, the
//! hand's faults for an error, none for a success.
const std::vector<std::string>& reason_words(Outcome outcome);

class VerdictForm {
 public:
  enum class Field : std::uint8_t { kOutcome = 0, kReason = 1, kDisturbance = 2, kNote = 3 };

  VerdictForm() = default;
  //! A form for the judge request number about the trial spec, with the hand's measurements.
  VerdictForm(std::uint64_t number, TrialSpec spec, TrialResult measured);

  //! Handles one key. Returns true when the operator submitted the form (Enter) and verdict()
  //! is ready; throws ConfigError naming what is missing when Enter finds it incomplete (the form
  //! stays as it was).
  bool handle(const Key& key);
  //! The verdict as filled in, judged by operator_name.
  Verdict verdict(const std::string& operator_name) const;
  //! Draws the form as a dialog in the middle of the canvas.
  void draw(Canvas& canvas, const std::string& operator_name) const;

  std::uint64_t number() const noexcept { return number_; }
  Field field() const noexcept { return field_; }
  std::optional<Outcome> outcome() const noexcept { return outcome_; }

 private:
  void check() const;
  void cycle_reason(int step);

  std::uint64_t number_ = 0;
  TrialSpec spec_;
  TrialResult measured_;
  Field field_ = Field::kOutcome;
  std::optional<Outcome> outcome_;  // none until the operator picks one
  std::wstring reason_;
  std::wstring note_;
  int reason_index_ = -1;  // the word of reason_words() shown, -1 when typed
  int disturbance_ = -1;   // the manual bump or pull: 1 held, 0 lost, -1 not tried
};

}  // namespace graspctl::tui
