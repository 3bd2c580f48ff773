// The live pane: the trial that runs now, cycle by cycle: phase, each finger's joint angles and
// torques as bars, contacts, every spring, the energy V and the object's displacement.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "console/tui/panes.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_types.hpp"
#include "protocol/object_catalogue.hpp"

namespace graspctl::tui {
namespace {

constexpr Style kHeading{ColorPair::kDefault, true};
// contact by the marker's shape (● in contact, ○ free), not by a colour that means success or
// failure elsewhere
constexpr Style kContact{ColorPair::kDefault, true};
constexpr Style kFree{ColorPair::kDefault, false, false, true};
constexpr Style kBarStyle{ColorPair::kInfo};
constexpr Style kTorqueStyle{ColorPair::kInfo};

double deg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

// the placement drawing: the table seen from above, x to the right and y up, the expected place
// at the centre (+) and the object's centre where it goes (●); the half range is a round number
// of millimetres that holds the offset, at least 10 mm
constexpr int kPlanCols = 25;  // odd: a middle column for the expected place
constexpr int kPlanRows = 11;

std::vector<std::string> placement_drawing(double x_mm, double y_mm, double& half_range_mm) {
  const double largest = std::max(std::abs(x_mm), std::abs(y_mm));
  half_range_mm = std::max(10.0, std::ceil(largest * 1.2 / 10.0) * 10.0);
  const int cx = kPlanCols / 2;
  const int cy = kPlanRows / 2;
  const int ox = cx + static_cast<int>(std::lround(x_mm / half_range_mm * cx));
  const int oy = cy - static_cast<int>(std::lround(y_mm / half_range_mm * cy));
  std::vector<std::string> rows;
  rows.push_back("┌" + [] {
    std::string s;
    for (int i = 0; i < kPlanCols; ++i)
      s += "─";
    return s;
  }() + "┐");
  for (int r = 0; r < kPlanRows; ++r) {
    std::string line = "│";
    for (int k = 0; k < kPlanCols; ++k) {
      if (k == ox && r == oy) {
        line += "●";
      } else if (k == cx && r == cy) {
        line += "+";
      } else if (r == cy) {
        line += "┈";
      } else if (k == cx) {
        line += "┊";
      } else {
        line += " ";
      }
    }
    rows.push_back(line + "│");
  }
  rows.push_back("└" + [] {
    std::string s;
    for (int i = 0; i < kPlanCols; ++i)
      s += "─";
    return s;
  }() + "┘");
  return rows;
}

constexpr Style kGuideTitle{ColorPair::kWarn, true};

// the guide's request to place the object; returns the row after it
int draw_placement(Canvas& c, int y, int bottom, const TrialSpec& spec,
                   const std::string& operator_name) {
  const double x_mm = spec.offset_x * 1e3;
  const double y_mm = spec.offset_y * 1e3;
  c.put(y++, 1,
        fmt::format("PLACE THE OBJECT: {}, form {}, approach {}, strategy {}, seed {}", spec.object,
                    spec.form, to_string(spec.approach), to_string(spec.strategy), spec.seed),
        kGuideTitle);
  c.put(y++, 1,
        fmt::format("Offset from the expected place: x {:+.0f} mm, y {:+.0f} mm (seen from above: "
                    "x right, y up)",
                    x_mm, y_mm),
        kBold);
  double half = 0.0;
  const std::vector<std::string> drawing = placement_drawing(x_mm, y_mm, half);
  const std::vector<std::string> legend{
      "",
      "+  the expected place",
      "●  the object's centre goes here",
      "",
      fmt::format("the frame spans ±{:.0f} mm", half),
      "",
      "Enter: the object is placed, run the trial",
      "s: stop the campaign here (not stored)",
      "F12: emergency stop",
      "",
      operator_name.empty() ? "operator: not set (Enter asks)" : "operator: " + operator_name,
  };
  for (std::size_t i = 0; i < drawing.size() && y < bottom; ++i, ++y) {
    const int x = c.put(y, 3, drawing[i], kPlain);
    if (i < legend.size()) c.put(y, x + 3, legend[i], i == 2 ? kBold : kPlain);
  }
  return y + 1;
}

// the campaign's line: its count (every run's) apart from this run's outcomes, and its error
int draw_progress(Canvas& c, int y, const RunProgress& progress) {
  const bool single = progress.campaign == "single trial";
  const int this_run = progress.successes + progress.failures + progress.errors;
  const std::string outcomes = fmt::format(
      "{}, {}, {}", plural(progress.successes, "success", "successes"),
      plural(progress.failures, "failure", "failures"), plural(progress.errors, "error", "errors"));
  const std::string ended =
      progress.finished ? (progress.stopped ? " (stopped)" : " (finished)") : "";
  c.put(
      y++, 1,
      fit(single ? fmt::format("Single trial: {} of 1 done{}", progress.done, ended)
                 : fmt::format("Campaign {}{}: {} of {} stored; this run: {} stored ({}), {:.0f} s",
                               progress.campaign, ended, progress.done, progress.total, this_run,
                               outcomes, progress.elapsed),
          c.cols() - 2),
      kHeading);
  if (!progress.error.empty())
    c.put(y++, 1, fit(progress.error, c.cols() - 2), Style{ColorPair::kBad, true});
  return y;
}

void draw_no_trial(Canvas& c, int y, bool guided) {
  if (guided) {
    c.put(y + 1, 1, "The hand is starting: the first trial asks for its object in a moment.",
          kDimmed);
    return;
  }
  c.put(y + 1, 1, "No trial is running.", kDimmed);
  c.put(y + 2, 1, "Start a campaign in the Campaigns pane (n a new one, r a stored one)", kDimmed);
  c.put(y + 3, 1, "to watch its trials here, or set up a single trial with t.", kDimmed);
}

// the trial, its phase, time and energy, and how far the object is off its start
int draw_trial_header(Canvas& c, int y, const LiveView& live) {
  c.put(y++, 1, fit("Trial: " + live.trial, c.cols() - 2), kBold);
  c.put(y++, 1,
        fmt::format("Phase {:<12} t {:6.3f} s (wall {:5.1f} s)   V {:8.5f} J", live.phase,
                    live.elapsed, live.wall, live.energy),
        kPlain);
  // not the approach displacement of the stored results: this one is measured from the start
  // of the trial to now, through every stage
  c.put(y++, 1,
        fit(fmt::format("{}object off its start {:.1f} mm (horizontal, since the trial began)",
                        live.finished ? "outcome: " + live.outcome + "   " : "",
                        live.object_displacement * 1e3),
            c.cols() - 2),
        live.finished ? kBold : kPlain);
  return y + 1;
}

// the torque bars' full scale: the smallest of 10, 25, 50 and 100 % of each joint's limit that
// holds every torque shown (a grasp uses little of the limits: bars of the whole limit stay empty)
double torque_scale(const LiveView& live) {
  double used = 0.0;
  for (const LiveFinger& f : live.fingers)
    for (std::size_t k = 0; k < f.tau.size(); ++k)
      if (f.tau_max[k] > 0) used = std::max(used, std::abs(f.tau[k]) / f.tau_max[k]);
  for (const double s : {0.1, 0.25, 0.5})
    if (used <= s) return s;
  return 1.0;
}

// one finger's row: contact marker, then the three joints as angle bars and torque bars
void draw_finger(Canvas& c, int y, const LiveFinger& f, int bar_w, double scale) {
  int x = c.put(y, 1, fmt::format("{:<8}", f.name), f.in_form ? kBold : kDimmed);
  x = c.put(y, x, f.contact ? "● " : "○ ", f.contact ? kContact : kFree);
  for (std::size_t k = 0; k < f.q.size(); ++k) {
    const double span = f.q_upper[k] - f.q_lower[k];
    const double frac = span > 0 ? (f.q[k] - f.q_lower[k]) / span : 0.0;
    x = c.put(y, x + 1, bar(frac, bar_w), kBarStyle);
    x = c.put(y, x, fmt::format("{:5.1f}", deg(f.q[k])), kPlain);
  }
  x += 2;
  for (std::size_t k = 0; k < f.tau.size(); ++k) {
    const double frac = f.tau_max[k] > 0 ? std::abs(f.tau[k]) / f.tau_max[k] / scale : 0.0;
    x = c.put(y, x + 1, bar(frac, bar_w / 2), kTorqueStyle);
    x = c.put(y, x, fmt::format("{:+6.3f}", f.tau[k]), kPlain);
  }
}

int draw_fingers(Canvas& c, int y, int bottom, const LiveView& live) {
  // each angle takes a bar, a space and 5 digits; each torque half a bar and 6 digits
  const int bar_w = std::clamp((c.cols() - 30) / 6 - 8, 4, 14);
  c.put(y, 1, "finger", kHeading);
  // the angles' heading in the columns of the three angle bars, shortened to fit them
  const int angles_w = 3 * (bar_w + 6);
  const std::string angles = "joint angles [deg]: abduction, base, medial";
  c.put(y, 11,
        display_width(angles) <= angles_w ? angles : fit("angles [deg]: abd, base, med", angles_w),
        kHeading);
  const double scale = torque_scale(live);
  c.put(y++, 11 + 3 * (bar_w + 6) + 2,
        fmt::format("joint torques [Nm], bars full at {:.0f}% of the limit", scale * 100.0),
        kHeading);
  for (const LiveFinger& f : live.fingers) {
    if (y >= bottom) return y;
    draw_finger(c, y++, f, bar_w, scale);
  }
  return y + 1;
}

void draw_springs(Canvas& c, int y, int bottom, const LiveView& live) {
  if (y >= bottom) return;
  c.put(y++, 1,
        fmt::format("{:<16} {:>10} {:>10} {:>10} {:>12}", "spring", "length mm", "rest mm",
                    "force N", "damping N"),
        kHeading);
  for (const LiveSpring& s : live.springs) {
    if (y >= bottom) return;
    c.put(y++, 1,
          fmt::format("{:<16} {:>10.1f} {:>10.1f} {:>10.3f} {:>12.3f}", s.name, s.length * 1e3,
                      s.rest_length * 1e3, s.force, s.damping_force),
          s.collision ? kDimmed : kPlain);
  }
}

}  // namespace

void LivePane::draw(Canvas& c, int top, int height) {
  const auto live = app_.runner().live.get();
  const auto progress = app_.runner().progress.get();
  const int bottom = top + height;
  int y = top;
  const bool guided = app_.runner().running() && progress->real_hand;
  const GuideStage stage = guided ? app_.runner().guide().stage() : GuideStage::kIdle;
  if (app_.runner().running() || progress->done > 0 || !progress->campaign.empty())
    y = draw_progress(c, y, *progress);
  if (stage == GuideStage::kPlace) {
    y = draw_placement(c, y + 1, bottom, app_.guide_request().spec, app_.operator_name());
  } else if (stage == GuideStage::kJudge) {
    c.put(y++, 1,
          "The hand holds the grasp: lift and test it, then judge it (Enter opens the form).",
          kGuideTitle);
  } else if (guided) {
    c.put(y++, 1, "Real-hand trial: keep clear of the hand.   F12: emergency stop", kGuideTitle);
  }
  if (y >= bottom) return;
  if (live->trial.empty()) {
    draw_no_trial(c, y, guided);
    return;
  }
  y = draw_trial_header(c, y, *live);
  y = draw_fingers(c, y, bottom, *live);
  draw_springs(c, y, bottom, *live);
}

namespace {

// whether word begins one of names (a word still being typed is not wrong yet)
bool begins_one_of(const std::string& word, const std::vector<std::string>& names) {
  return std::any_of(names.begin(), names.end(),
                     [&](const std::string& n) { return n.rfind(word, 0) == 0; });
}

// checks the words given so far, in order, so that a prompt can name the first wrong one as it
// is typed; with open, the last word may be unfinished, and one that begins a valid value passes
void check_trial_words(const std::vector<std::string>& w, RunRequest& r, bool open = false) {
  const auto& catalogue = ObjectCatalogue::default_catalogue();
  const auto typing = [&](std::size_t i, const std::vector<std::string>& names) {
    return open && i + 1 == w.size() && begins_one_of(w[i], names);
  };
  std::vector<std::string> ids;
  for (const auto& o : catalogue.objects())
    ids.push_back(o.id);
  if (w.size() == 1 && typing(0, ids)) return;
  if (w.size() == 3 && typing(2, {"top", "side"})) return;
  if (w.size() == 4 && typing(3, {"adaptive", "non_adaptive"})) return;
  if (!w.empty() && !catalogue.contains(w[0])) {
    std::string known;
    for (const auto& o : catalogue.objects())
      known += (known.empty() ? "" : ", ") + o.id;
    throw ConfigError("object '" + w[0] + "': not in the catalogue (" + known + ")");
  }
  if (!w.empty()) r.trial.object = w[0];
  if (w.size() > 1) {
    const auto form = parse_number(w[1]);
    if (!form || (*form != 2 && *form != 3 && *form != 5)) {
      throw ConfigError("form '" + w[1] + "': expected 2, 3 or 5");
    }
    r.trial.form = static_cast<int>(*form);
  }
  if (w.size() > 2) {
    const auto approach = parse_approach(w[2]);
    if (!approach) throw ConfigError("approach '" + w[2] + "': expected top or side");
    r.trial.approach = *approach;
  }
  if (w.size() > 3) {
    const auto strategy = parse_strategy(w[3]);
    if (!strategy) throw ConfigError("strategy '" + w[3] + "': expected adaptive or non_adaptive");
    r.trial.strategy = *strategy;
  }
  if (w.size() > 4) {
    const std::size_t comma = w[4].find(',');
    const auto x = parse_number(w[4].substr(0, comma));
    const auto y = comma == std::string::npos ? std::nullopt : parse_number(w[4].substr(comma + 1));
    if (!x || !y || std::abs(*x) > 100 || std::abs(*y) > 100) {
      throw ConfigError("offset '" + w[4] + "': expected X,Y in mm within +-100, e.g. 20,0");
    }
    // millimetres at the operator's edge, metres inside
    r.trial.offset_x = *x * 1e-3;
    r.trial.offset_y = *y * 1e-3;
  }
  if (w.size() > 5) {
    const auto seed = parse_number(w[5]);
    if (!seed || *seed < 0 || *seed != std::floor(*seed)) {
      throw ConfigError("seed '" + w[5] + "': expected a whole number >= 0");
    }
    r.trial.seed = static_cast<std::uint64_t>(*seed);
  }
}

// the words of a trial line, split at blanks
std::vector<std::string> words_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> w;
  for (std::string word; in >> word;)
    w.push_back(word);
  return w;
}

// "OBJECT FORM APPROACH STRATEGY X,Y SEED [rt]", offsets in mm
RunRequest parse_trial(const std::string& text) {
  const std::vector<std::string> w = words_of(text);
  RunRequest r;
  r.single = true;
  check_trial_words(w, r);
  if (w.size() < 6 || w.size() > 7 || (w.size() == 7 && w[6] != "rt")) {
    throw ConfigError(
        "expected OBJECT FORM APPROACH STRATEGY X,Y SEED [rt], e.g. glue_stick 2 top adaptive "
        "20,0 7 rt");
  }
  r.real_time = w.size() == 7;
  return r;
}

}  // namespace

bool LivePane::handle(const Key& key) {
  const bool guided = app_.runner().running() && app_.runner().progress.get()->real_hand;
  if (guided && key.kind == Key::Kind::kEnter) {
    ConsoleGuide& guide = app_.runner().guide();
    if (guide.stage() == GuideStage::kPlace) {
      if (app_.operator_name().empty()) {
        app_.ask_operator();
      } else {
        guide.confirm_placed(app_.guide_request().number);
        app_.log().write("object placed; trial " + std::to_string(app_.guide_request().number) +
                         " runs");
        app_.message("The trial runs: the fingers close.");
      }
    } else if (!app_.open_form()) {
      app_.message("The trial is not waiting for you now.");
    }
    return true;
  }
  if (key.is(U't')) {
    if (!app_.config().run) {
      app_.message("This console was started without a runner.", true);
    } else if (app_.runner().running()) {
      app_.message("Work is running already; stop it first (s).", true);
    } else {
      // the last trial offered again; each word checked as it is typed
      const std::string last = app_.last_entry("trial");
      PromptOptions options{"trial", {}, [](const std::string& text) -> std::string {
                              try {
                                // the last word, not yet followed by a space, may be unfinished
                                RunRequest r;
                                const std::vector<std::string> w = words_of(text);
                                check_trial_words(w, r, !text.empty() && text.back() != ' ');
                                // unfinished is not wrong: Enter says what is missing
                                if (w.size() < 6) return {};
                                parse_trial(text);
                                return {};
                              } catch (const Error& e) {
                                return e.what();
                              }
                            }};
      app_.prompt(
          "Trial (OBJECT FORM APPROACH STRATEGY X,Y[mm] SEED [rt]): ",
          last.empty() ? "glue_stick 2 top adaptive 0,0 1 rt" : last,
          [this](const std::string& text) {
            const RunRequest r = parse_trial(text);
            app_.runner().start(r);
            app_.message("Starting the single trial...");
          },
          std::move(options));
    }
    return true;
  }
  if (key.is(U's') && app_.runner().running()) {
    app_.runner().request_stop();
    app_.message(app_.runner().progress.get()->campaign == "single trial"
                     ? "Stopping the single trial now..."
                     : "Stopping after the trials in progress...");
    return true;
  }
  return false;
}

std::vector<KeyHint> LivePane::hints() const {
  if (app_.runner().running() && app_.runner().progress.get()->real_hand) {
    return {{"Enter", "Placed/Judge"}, {"s", "Stop"}};
  }
  const bool running = app_.runner().running();
  return {{"t", "Trial", running}, {"s", "Stop", !running}};
}

std::vector<KeyHint> LivePane::help() const {
  return {{"t", "set up and run one simulated trial (not stored); rt paces it to real time"},
          {"s", "stop: a campaign after the trials in progress, a single trial at once"},
          {"Enter", "real hand: the object is placed, run the trial; or open the verdict form"},
          {"F12", "emergency stop: the hand stops at once, the trial ends as an error"}};
}

}  // namespace graspctl::tui
