#include "console/tui/verdict_form.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"

namespace graspctl::tui {
namespace {

constexpr Style kBox{ColorPair::kDefault, false, true};
constexpr Style kBoxBold{ColorPair::kDefault, true, true};
constexpr Style kBoxField{ColorPair::kSelected, true};
constexpr Style kStop{ColorPair::kAlert, true};

constexpr Outcome kOutcomes[] = {Outcome::kSuccess, Outcome::kFailure, Outcome::kError};
constexpr int kFields = 4;
// the manual bump or pull's choices, in the order Left/Right walks them
constexpr int kDisturbances[] = {-1, 1, 0};
constexpr const char* kDisturbanceWords[] = {"not tried", "held", "lost"};

int disturbance_place(int judgement) {
  return judgement < 0 ? 0 : judgement == 1 ? 1 : 2;
}

std::string describe(const TrialSpec& s) {
  return fmt::format("{} form {} {} {} ({:+.0f}, {:+.0f}) mm seed {}", s.object, s.form,
                     to_string(s.approach), to_string(s.strategy), s.offset_x * 1e3,
                     s.offset_y * 1e3, s.seed);
}

// what the hand measured, in one line: the first contact and the grasp forces
std::string measured_text(const TrialResult& r) {
  const HandModel& hand = default_hand_model();
  const TrialMetrics& m = r.metrics;
  std::string out;
  if (m.first_contact_finger >= 0 && m.first_contact_finger < hand.finger_count()) {
    out = fmt::format("first contact {}, {}", hand.finger(m.first_contact_finger).name,
                      contact_time_text(m.first_contact_time, 2));
  } else {
    out = "no contact measured";
  }
  std::string forces;
  for (int f = 0; f < hand.finger_count(); ++f) {
    const double n = m.grasp_force[static_cast<std::size_t>(f)];
    if (std::isfinite(n)) {
      forces += fmt::format("{}{} {:.2f} N", forces.empty() ? "" : ", ", hand.finger(f).name, n);
    }
  }
  if (!forces.empty()) out += "; grasp forces " + forces;
  return out;
}

// a reason is one word of lowercase letters, digits and underscores, as the physics' reasons are
bool is_reason_word(const std::wstring& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](wchar_t c) {
    return (c >= L'a' && c <= L'z') || (c >= L'0' && c <= L'9') || c == L'_';
  });
}

}  // namespace

const std::vector<std::string>& reason_words(Outcome outcome) {
  static const std::vector<std::string> kFailure{"slid_out",    "dropped",         "tipped",
                                                 "missed",      "not_lifted",      "tilted",
                                                 "pushed_away", "rotated_in_hand", "slipping"};
  static const std::vector<std::string> kError{"hand_fault", "bus_error", "stale_state"};
  static const std::vector<std::string> kNone;
  switch (outcome) {
    case Outcome::kFailure:
      return kFailure;
    case Outcome::kError:
      return kError;
    case Outcome::kSuccess:
      break;
  }
  return kNone;
}

VerdictForm::VerdictForm(std::uint64_t number, TrialSpec spec, TrialResult measured)
    : number_(number), spec_(std::move(spec)), measured_(std::move(measured)) {}

void VerdictForm::cycle_reason(int step) {
  if (!outcome_) return;
  const auto& words = reason_words(*outcome_);
  if (words.empty()) return;
  const int n = static_cast<int>(words.size());
  reason_index_ = reason_index_ < 0 ? (step > 0 ? 0 : n - 1) : (reason_index_ + step + n) % n;
  reason_ = widen(words[static_cast<std::size_t>(reason_index_)]);
}

void VerdictForm::check() const {
  if (!outcome_) throw ConfigError("choose an outcome first: s success, f failure, e error");
  if (*outcome_ == Outcome::kSuccess) return;
  if (reason_.empty()) {
    throw ConfigError(fmt::format("a {} needs a reason: pick one with Left/Right or type it",
                                  to_string(*outcome_)));
  }
  if (!is_reason_word(reason_)) {
    throw ConfigError(
        "the reason is one word of a-z, 0-9 and _ (e.g. slid_out); say more in "
        "the note");
  }
}

bool VerdictForm::handle(const Key& key) {
  using K = Key::Kind;
  const int field = static_cast<int>(field_);
  // the reason is skipped on a success (there is none), the bump or pull on anything else
  // (there was no grasp to test)
  const auto move = [&](int step) {
    int f = field;
    do {
      f = (f + step + kFields) % kFields;
    } while ((f == static_cast<int>(Field::kReason) && outcome_ == Outcome::kSuccess) ||
             (f == static_cast<int>(Field::kDisturbance) && outcome_ != Outcome::kSuccess));
    field_ = static_cast<Field>(f);
  };
  switch (key.kind) {
    case K::kEnter:
      check();
      return true;
    case K::kTab:
    case K::kDown:
      move(1);
      return false;
    case K::kBackTab:
    case K::kUp:
      move(-1);
      return false;
    default:
      break;
  }
  switch (field_) {
    case Field::kOutcome: {
      int i = -1;
      if (outcome_) i = static_cast<int>(*outcome_);
      if (key.kind == K::kLeft) i = i < 0 ? 0 : (i + 2) % 3;
      if (key.kind == K::kRight) i = (i + 1) % 3;
      if (key.is(U's')) i = 0;
      if (key.is(U'f')) i = 1;
      if (key.is(U'e')) i = 2;
      if (i >= 0 && (!outcome_ || static_cast<int>(*outcome_) != i)) {
        outcome_ = kOutcomes[i];
        // a word of the old outcome's list does not fit the new one; typed text stays
        if (reason_index_ >= 0 || *outcome_ == Outcome::kSuccess) {
          reason_.clear();
          reason_index_ = -1;
        }
        if (*outcome_ != Outcome::kSuccess) disturbance_ = -1;
      }
      return false;
    }
    case Field::kDisturbance: {
      const int at = disturbance_place(disturbance_);
      if (key.kind == K::kLeft) disturbance_ = kDisturbances[(at + 2) % 3];
      if (key.kind == K::kRight) disturbance_ = kDisturbances[(at + 1) % 3];
      if (key.is(U'n')) disturbance_ = -1;
      if (key.is(U'h')) disturbance_ = 1;
      if (key.is(U'l')) disturbance_ = 0;
      return false;
    }
    case Field::kReason:
      if (key.kind == K::kLeft) cycle_reason(-1);
      if (key.kind == K::kRight) cycle_reason(1);
      if (key.kind == K::kBackspace && !reason_.empty()) {
        reason_.pop_back();
        reason_index_ = -1;
      }
      if (key.kind == K::kChar) {
        reason_.push_back(static_cast<wchar_t>(key.ch));
        reason_index_ = -1;
      }
      return false;
    case Field::kNote:
      if (key.kind == K::kBackspace && !note_.empty()) note_.pop_back();
      if (key.kind == K::kChar) note_.push_back(static_cast<wchar_t>(key.ch));
      return false;
  }
  return false;
}

Verdict VerdictForm::verdict(const std::string& operator_name) const {
  check();
  Verdict v;
  v.outcome = *outcome_;
  if (v.outcome != Outcome::kSuccess) v.reason = narrow(reason_);
  v.note = narrow(note_);
  v.operator_name = operator_name;
  if (v.outcome == Outcome::kSuccess) v.manual_disturbance = disturbance_;
  return v;
}

void VerdictForm::draw(Canvas& c, const std::string& operator_name) const {
  std::string choices;
  for (const Outcome o : kOutcomes) {
    choices += fmt::format("{}{} {}", choices.empty() ? "" : "  ", outcome_ == o ? "(•)" : "( )",
                           to_string(o));
  }
  const bool no_reason = outcome_ == Outcome::kSuccess;
  const std::string reason = no_reason ? "(none on a success)" : narrow(reason_);
  std::string bump = "(a success only)";
  if (outcome_ == Outcome::kSuccess) {
    bump.clear();
    for (int i = 0; i < 3; ++i)
      bump +=
          fmt::format("{}{} {}", i == 0 ? "" : "  ",
                      disturbance_place(disturbance_) == i ? "(•)" : "( )", kDisturbanceWords[i]);
  }
  struct Line {
    std::string text;
    Style style;
    bool field;
  };
  const auto field_line = [&](Field f, const std::string& label, const std::string& value,
                              const std::string& hint) {
    const bool here = field_ == f;
    const bool typed = f == Field::kReason ? !no_reason : f == Field::kNote;
    const std::string shown = value + (here && typed ? "_" : "");
    return Line{fmt::format("{} {:<9} {:<40} {}", here ? ">" : " ", label, shown, hint),
                here ? kBoxField : kBox, true};
  };
  const std::vector<Line> lines{
      {"Judge the trial", kBoxBold, false},
      {describe(spec_), kBox, false},
      {"The hand holds the grasp: lift and test it, then judge it.", kBox, false},
      {"Measured: " + measured_text(measured_), kBox, false},
      {"", kBox, false},
      field_line(Field::kOutcome, "Outcome", choices, "s/f/e or Left/Right"),
      field_line(Field::kReason, "Reason", reason, "Left/Right pick, or type"),
      field_line(Field::kDisturbance, "Bump/pull", bump, "h/l/n or Left/Right"),
      field_line(Field::kNote, "Note", narrow(note_), "type"),
      {fmt::format("  {:<9} {}", "Operator", operator_name), kBox, false},
      {"", kBox, false},
      {"Up/Down field   Enter store the verdict   Esc hide the form", kBox, false},
      {"F12 EMERGENCY STOP", kStop, false},
  };
  int width = 0;
  for (const Line& l : lines)
    width = std::max(width, display_width(l.text));
  width = std::min(width + 4, c.cols());
  const int height = static_cast<int>(lines.size()) + 2;
  const int top = std::max(1, (c.rows() - height) / 2);
  const int left = std::max(0, (c.cols() - width) / 2);
  for (int i = 0; i < height; ++i)
    c.fill(top + i, left, width, kBox);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int y = top + 1 + static_cast<int>(i);
    if (lines[i].field) c.fill(y, left + 1, width - 2, lines[i].style);
    c.put(y, left + 2, fit(lines[i].text, width - 4), lines[i].style);
  }
}

}  // namespace graspctl::tui
