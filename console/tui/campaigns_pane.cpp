// The campaigns pane: every campaign of the database with its progress and results so far; runs,
// resumes, stops and creates campaigns.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "console/tui/panes.hpp"
#include "console/tui/run_estimate.hpp"
#include "controller/errors.hpp"
#include "trials/campaign.hpp"

namespace graspctl::tui {
namespace {

constexpr Style kHeading{ColorPair::kDefault, true, false, false};
constexpr Style kCursor{ColorPair::kSelected};
constexpr Style kGoodText{ColorPair::kGood};
constexpr Style kRunningText{ColorPair::kWarn, true};
constexpr Style kFailedText{ColorPair::kBad, true};

std::string scores_text(const CampaignInfo& c) {
  std::string out;
  for (const StrategyScore& s : c.scores) {
    if (!out.empty()) out += "  ";
    out += fmt::format("{} {}/{}", s.strategy, s.successes, s.attempts);
  }
  return out;
}

// the presets, then the campaign files of the working directory
std::vector<std::string> campaign_sources() {
  std::vector<std::string> out = Campaign::preset_names();
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(".", ec)) {
    if (e.path().extension() == ".toml") files.push_back(e.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  out.insert(out.end(), files.begin(), files.end());
  return out;
}

}  // namespace

std::string bar(double fraction, int width) {
  static const char* const kEighths[] = {"", "▏", "▎", "▍", "▌", "▋", "▊", "▉"};
  if (width <= 0) return {};
  if (!(fraction > 0.0)) fraction = 0.0;  // NaN too
  fraction = std::min(fraction, 1.0);
  const int eighths = static_cast<int>(std::lround(fraction * width * 8.0));
  std::string out;
  int cols = 0;
  for (int i = 0; i < eighths / 8; ++i, ++cols)
    out += "█";
  if (eighths % 8 != 0 && cols < width) {
    out += kEighths[eighths % 8];
    ++cols;
  }
  out.append(static_cast<std::size_t>(width - cols), ' ');
  return out;
}

namespace {

// the columns a campaigns filter names, and a campaign's values in them
const std::vector<std::string> kFilterColumns{"campaign", "label", "backend", "done", "planned"};

std::vector<std::string> filter_row(const CampaignInfo& c) {
  return {c.name, c.label, c.backend, std::to_string(c.done), std::to_string(c.total)};
}

}  // namespace

std::vector<CampaignInfo> CampaignsPane::visible() const {
  const auto data = app_.db().campaigns.get();
  std::vector<CampaignInfo> out;
  for (const CampaignInfo& c : data->campaigns) {
    if (filter_.matches(filter_row(c))) out.push_back(c);
  }
  return out;
}

void CampaignsPane::set_filter(const std::string& text) {
  filter_ = Filter::parse(text, kFilterColumns);
  cursor_.select(0);
}

void CampaignsPane::draw(Canvas& c, int top, int height) {
  const auto data = app_.db().campaigns.get();
  const std::vector<CampaignInfo> list = visible();
  cursor_.set_count(static_cast<int>(list.size()));
  for (std::size_t i = 0; !follow_.empty() && i < list.size(); ++i) {
    if (list[i].name == follow_) {
      cursor_.select(static_cast<int>(i));
      follow_.clear();
    }
  }
  cursor_.set_page(height - 2);
  if (!list.empty()) app_.select_campaign(list[static_cast<std::size_t>(cursor_.selected())].name);

  // columns: name, label, backend, progress bar and counts, results per strategy; the results
  // come first when the screen is narrow: the bar shrinks, then the label, to make room for them
  int name_w = 8;
  int label_w = 5;
  int backend_w = 7;
  int results_w = 14;
  for (const CampaignInfo& ci : list) {
    name_w = std::max(name_w, display_width(ci.name));
    label_w = std::max(label_w, display_width(ci.label));
    backend_w = std::max(backend_w, display_width(ci.backend));
    results_w = std::max(results_w, display_width(scores_text(ci)));
  }
  name_w = std::min(name_w, 24);
  label_w = std::min(label_w, 28);
  backend_w = std::min(backend_w, 12);
  // what is left for the bar and the label once the rest has its width
  const int spare = c.cols() - (1 + name_w + 1 + backend_w + 1 + 10 + 1 + results_w);
  const int bar_w = std::clamp(spare - label_w - 2, 4, 12);
  label_w = std::min(label_w, spare - bar_w - 2);
  if (label_w < 5) label_w = 0;  // no room for a label worth reading
  const auto row_text = [&](const std::string& name, const std::string& label,
                            const std::string& backend, const std::string& progress,
                            const std::string& results) {
    return fmt::format(" {} {}{}{} {} {}", fit(name, name_w), fit(label, label_w),
                       label_w > 0 ? " " : "", fit(backend, backend_w), fit(progress, bar_w + 10),
                       results);
  };
  c.put(top, 0,
        fit(row_text("Campaign", "Label", "Backend", "Progress", "Results so far"), c.cols()),
        kHeading);
  if (!data->loaded) {
    c.put(top + 2, 1, "Reading the database...", kDimmed);
    return;
  }
  if (!data->error.empty() || !data->hint.empty()) {
    // the whole reason, over as many lines as it takes; a database not made yet is no error
    const bool error = !data->error.empty();
    int y = top + 2;
    for (const std::string& line : wrap_text(error ? data->error : data->hint, c.cols() - 2)) {
      if (y >= top + height) break;
      c.put(y++, 1, line, error ? Style{ColorPair::kBad, true} : kPlain);
    }
    return;
  }
  if (list.empty()) {
    c.put(top + 2, 1,
          filter_.empty()
              ? "No campaigns in this database yet. Press n to create one from a "
                "preset or a campaign file."
              : "No campaign matches the filter '" + filter_.text() + "' (Esc clears it).",
          kDimmed);
    return;
  }
  const auto run = app_.runner().progress.get();
  const std::string running = app_.runner().running() ? run->campaign : "";
  for (int i = 0; i < cursor_.page() && cursor_.top() + i < cursor_.count(); ++i) {
    const int index = cursor_.top() + i;
    CampaignInfo ci = list[static_cast<std::size_t>(index)];
    // the running campaign's count from its runner, as the title bar and the live pane say it
    if (ci.name == running && run->started) ci.done = run->done;
    const int y = top + 1 + i;
    const bool selected = index == cursor_.selected();
    const double fraction = ci.total > 0 ? static_cast<double>(ci.done) / ci.total : 0.0;
    const std::string progress =
        fmt::format("{} {:>4}/{:<4}", bar(fraction, bar_w), ci.done, ci.total);
    const bool failed = ci.name != running && !app_.run_failure(ci.name).empty();
    std::string line = row_text(ci.name, ci.label, ci.backend, progress, scores_text(ci));
    // a run that failed marks its row with '!' (the reason under the list), in any colours
    if (failed) line[0] = '!';
    Style style = selected ? kCursor : kPlain;
    if (!selected && (ci.name == running || !ci.runners.empty())) style = kRunningText;
    if (!selected && ci.name != running && ci.total > 0 && ci.done == ci.total) style = kGoodText;
    if (!selected && failed) style = kFailedText;
    c.put(y, 0, fit(line, c.cols()), style);
  }
  const int x =
      c.put(top + height - 1, 1,
            fmt::format("{} of {} campaigns", list.size(), data->campaigns.size()), kDimmed);
  const CampaignInfo& ci = list[static_cast<std::size_t>(cursor_.selected())];
  const std::string why = app_.run_failure(ci.name);
  if (!why.empty() && ci.name != running) {
    c.put(top + height - 1, x + 3, fit("! " + ci.name + " failed: " + why, c.cols() - x - 4),
          kFailedText);
  } else if (!ci.runners.empty()) {
    // another process runs it: who, not only a bar that moves
    std::string who;
    for (const std::string& r : ci.runners)
      who += (who.empty() ? "" : "; ") + r;
    c.put(top + height - 1, x + 3, fit(ci.name + " is run by " + who, c.cols() - x - 4),
          kRunningText);
  }
}

bool CampaignsPane::handle(const Key& key) {
  if (cursor_.handle(key)) return true;
  if (key.kind == Key::Kind::kEscape && !filter_.empty()) {
    filter_ = Filter{};
    return true;
  }
  const std::vector<CampaignInfo> list = visible();
  const CampaignInfo* selected =
      list.empty() ? nullptr : &list[static_cast<std::size_t>(cursor_.selected())];
  if (key.kind == Key::Kind::kEnter && selected != nullptr) {
    app_.select_campaign(selected->name);
    app_.show(App::kMap);
    return true;
  }
  if ((key.is(U'r') || key.is(U'n')) && !app_.config().run) {
    app_.message("This console reads the database only: it was started without a campaign runner.",
                 true);
    return true;
  }
  if ((key.is(U'r') || key.is(U'n')) &&
      app_.refuse_write(key.is(U'r') ? "run a campaign" : "create a campaign")) {
    return true;
  }
  if (key.is(U'r') && selected != nullptr) {
    if (app_.runner().running()) {
      app_.message("A campaign is running already; stop it first (s).", true);
    } else if (selected->total > 0 && selected->done >= selected->total) {
      app_.message(fmt::format("Campaign {} is complete: {} of {} trials stored.", selected->name,
                               selected->done, selected->total));
    } else {
      RunRequest request;
      request.campaign = selected->name;
      app_.runner().start(request);
      app_.message(fmt::format("Starting campaign {}...", selected->name));
    }
    return true;
  }
  if (key.is(U's')) {
    if (app_.runner().running()) {
      app_.runner().request_stop();
      app_.message("Stopping after the trials in progress...");
    } else {
      app_.message("No campaign is running.");
    }
    return true;
  }
  if (key.is(U'n')) {
    if (app_.runner().running()) {
      app_.message("A campaign is running already; stop it first (s).", true);
      return true;
    }
    app_.prompt(
        "New campaign from a preset name or a campaign file (Tab completes): ", "",
        [this](const std::string& text) { new_campaign(text); },
        PromptOptions{"new campaign", campaign_sources(), {}});
    return true;
  }
  return false;
}

void CampaignsPane::start(const RunRequest& request) {
  if (app_.runner().running())
    throw ConfigError("a campaign is running already; stop it first (s)");
  app_.runner().start(request);
  app_.message("Starting " + request.describe() + ": checking its plan...");
}

void CampaignsPane::new_campaign(const std::string& text) {
  if (text.empty()) throw ConfigError("type a preset name or a campaign file (Tab completes)");
  RunRequest request;
  if (text.ends_with(".toml")) {
    request.file = text;
  } else {
    request.preset = text;
  }
  // read now: a mistake in the name or the file is named at once, on the prompt
  const Campaign campaign =
      request.file.empty() ? Campaign::preset(text) : Campaign::from_file(request.file);
  const auto data = app_.db().campaigns.get();
  const auto stored = std::find_if(data->campaigns.begin(), data->campaigns.end(),
                                   [&](const CampaignInfo& c) { return c.name == campaign.name; });
  if (stored == data->campaigns.end()) {
    // nothing runs unseen: what it will run, and for how long, then r
    app_.choose(run_summary(campaign, data->paces),
                {{U'r', "run it", [this, request] { start(request); }}});
    return;
  }
  const CampaignInfo& info = *stored;
  const bool complete = info.total > 0 && info.done >= info.total;
  std::vector<Choice> choices;
  if (!complete) {
    choices.push_back({U'r', "resume it", [this, info] {
                         RunRequest r;
                         r.campaign = info.name;
                         start(r);
                       }});
  }
  choices.push_back({U'v', "store this plan as a new revision", [this, request]() mutable {
                       request.new_revision = true;
                       start(request);
                     }});
  app_.choose({fmt::format("Campaign {} is stored already: {} of {} trials{}.", info.name,
                           info.done, info.total, complete ? ", complete" : ""),
               complete ? "Store this plan again as its next revision, with trials of its own?"
                        : "Resume it (its stored plan), or store this plan as its next revision?"},
              std::move(choices));
}

std::vector<KeyHint> CampaignsPane::hints() const {
  // only what works now is bright: the others dimmed (each says why when pressed)
  const bool ro = !app_.config().read_only.empty();
  const bool running = app_.runner().running();
  const bool none = visible().empty();
  std::vector<KeyHint> out{{"r", "Run", ro || running || none},
                           {"s", "Stop", !running},
                           {"n", "New", ro || running},
                           {"Enter", "Map", none}};
  if (!filter_.empty()) out.push_back({"Esc", "Clear"});
  return out;
}

std::vector<KeyHint> CampaignsPane::help() const {
  return {{"r", "run or resume the campaign under the cursor"},
          {"s", "stop the running campaign after the trials in progress"},
          {"n", "create and run a campaign from a preset or a campaign file (Tab completes)"},
          {"Enter", "show the campaign's success map"},
          {"/", "filter as in the query pane: campaign= label~ backend= done< planned>, or a word"},
          {"Esc", "clear the filter"}};
}

}  // namespace graspctl::tui
