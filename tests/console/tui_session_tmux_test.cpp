// A whole operator session through a real terminal, every screen's text checked: a campaign
// created with n, run, stopped, resumed; its failures filtered, sorted, one opened, exported; the
// emergency stop; quit. With GRASPCTL_CONSOLE_CAPTURES set to a folder, each checked screen is
// written there too (the captures of docs/console.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/console/tui_fixture.hpp"
#include "tests/console/tui_tmux.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

using namespace std::chrono_literals;

// ten trials: five offsets along x, both strategies; the outer ones fail without adaptation
const GlueStickCampaign kSession{.name = "session",
                                 .label = "an operator's session",
                                 .strategies = R"(["adaptive", "non_adaptive"])",
                                 .x_min_mm = -40,
                                 .x_max_mm = 40,
                                 .step_mm = 20};

std::vector<std::string> lines_of(const std::string& screen) {
  std::vector<std::string> out;
  std::istringstream in(screen);
  for (std::string l; std::getline(in, l);)
    out.push_back(l);
  return out;
}

class Session : public ::testing::TestWithParam<std::pair<int, int>> {
 protected:
  void SetUp() override { std::ofstream(dir_ / "session.toml") << campaign_file_text(kSession); }
  // waits for a screen with every one of present and none of absent, then checks its top line,
  // status line and key bar; keeps a copy when captures are asked for
  void expect_screen(const std::string& name, const std::vector<std::string>& present,
                     const std::vector<std::string>& absent, const std::string& keys,
                     std::chrono::milliseconds deadline = 20s) {
    // the key bar is the last line drawn: waiting for it too keeps a capture taken halfway
    // through a redraw (the new pane above, the old pane's keys below) from being judged
    ASSERT_TRUE(t_->wait_for(
        [&](const std::string& s) {
          const std::vector<std::string> l = lines_of(s);
          if (l.empty() || l.back().rfind(keys, 0) != 0) return false;
          for (const std::string& p : present)
            if (s.find(p) == std::string::npos) return false;
          for (const std::string& a : absent)
            if (s.find(a) != std::string::npos) return false;
          return true;
        },
        deadline))
        << name << ":\n"
        << t_->screen();
    const std::vector<std::string> l = lines_of(t_->last_screen());
    ASSERT_EQ(static_cast<int>(l.size()), GetParam().second) << t_->last_screen();
    EXPECT_NE(l.front().find("1 Campaigns   2 Live   3 Map   4 Query"), std::string::npos)
        << name << ":\n"
        << t_->last_screen();
    EXPECT_EQ(l.back().rfind(keys, 0), 0U) << name << ":\n" << t_->last_screen();
    if (const char* dir = std::getenv("GRASPCTL_CONSOLE_CAPTURES"); dir != nullptr) {
      std::ofstream(std::filesystem::path(dir) / (name + ".txt")) << t_->last_screen();
    }
  }
  TempDir dir_;
  std::unique_ptr<TmuxConsole> t_;
};

TEST_P(Session, AnOperatorsSessionFromNewCampaignToQuit) {
  const auto [cols, rows] = GetParam();
  t_ = std::make_unique<TmuxConsole>(
      dir_.path(), cols, rows,
      "cd '" + dir_.path().string() + "' && " +
          graspctl_command({"console", "--db", (dir_ / "lab.db").string(), "--poll-ms", "100"}));
  ASSERT_NO_FATAL_FAILURE(expect_screen("01-empty",
                                        {"does not exist yet: press n", "the file is made then"},
                                        {}, "F1Help F12E-STOP TabPane /Filter rRun sStop nNew"));
  // n: the presets and the file, completed
  t_->keys({"n"});
  ASSERT_NO_FATAL_FAILURE(expect_screen(
      "02-new", {"New campaign from a preset", "Tab completes:", "demo", "session.toml"}, {},
      "F1Help"));
  t_->type("se");
  t_->keys({"Tab"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("03-completed", {"session.toml_"}, {}, "F1Help"));
  // Enter says what will run and how long it takes; r runs it
  t_->keys({"Enter"});
  ASSERT_NO_FATAL_FAILURE(
      expect_screen("03-confirm", {"Run campaign session: 10 trials?", "r: run it", "Esc: cancel"},
                    {"running session"}, "F1Help"));
  t_->keys({"r"});
  ASSERT_NO_FATAL_FAILURE(expect_screen(
      "04-running", {"running session", "Running campaign session: "}, {}, "F1Help", 30s));
  // stop it: said, then replaced by how it ended
  t_->keys({"s"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("05-stopped", {"Campaign session stopped: "},
                                        {"running session", "Stopping"}, "F1Help", 60s));
  const std::regex stored(R"(session +[^\n]*?([0-9]+)/10 )");
  std::smatch m;
  const std::string stopped_screen = t_->last_screen();
  ASSERT_TRUE(std::regex_search(stopped_screen, m, stored)) << stopped_screen;
  EXPECT_LT(std::stoi(m[1]), 10) << stopped_screen;
  // resume it to the end; the live pane tells the campaign's count from this run's
  t_->keys({"r"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("06-resumed", {"Campaign session finished: 10 of 10"},
                                        {"running session"}, "F1Help", 120s));
  t_->keys({"2"});
  ASSERT_NO_FATAL_FAILURE(expect_screen(
      "07-live",
      {"Campaign session (finished): 10 of 10 stored; this run: ", "object off its start"}, {},
      "F1Help F12E-STOP TabPane tTrial sStop"));
  // the map, its cursor on 0 mm
  t_->keys({"3"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("08-map",
                                        {"session: map 1 of 1", "cursor x +0 mm, y +0 mm"}, {},
                                        "F1Help F12E-STOP TabPane"));
  // the failures, sorted by offset, one opened, exported
  t_->keys({"4"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("09-query", {"10 of 10 trials of session", "column 1/"}, {},
                                        "F1Help F12E-STOP TabPane /Filter"));
  t_->type("/outcome=failure");
  t_->keys({"Enter"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("10-failures",
                                        {"of 10 trials of session", "filter: outcome=failure"},
                                        {"Filter: "}, "F1Help"));
  const std::vector<std::string> table = lines_of(t_->last_screen());
  for (std::size_t i = 2; i + 3 < table.size() && !table[i].empty(); ++i) {
    if (table[i].rfind("glue_stick", 0) == 0) {
      EXPECT_NE(table[i].find("failure"), std::string::npos) << t_->last_screen();
    }
  }
  t_->keys({"Right", "Right", "Right", "Right", "o"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("11-sorted", {"offset_x_mm↑", "column 5/"}, {}, "F1Help"));
  t_->keys({"Enter"});
  ASSERT_NO_FATAL_FAILURE(
      expect_screen("12-row", {"every column", "failure_reason", "engine"}, {},
                    "F1Help F12E-STOP TabPane ↑↓Scroll ←→Trial EscClose qQuit"));
  t_->keys({"Escape", "c"});
  ASSERT_NO_FATAL_FAILURE(
      expect_screen("13-export", {"session-outcome_failure.csv_"}, {}, "F1Help"));
  t_->keys({"Enter"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("14-exported", {"Exported "}, {}, "F1Help"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "session-outcome_failure.csv"));
  // the emergency stop with nothing running, acknowledged
  t_->keys({"F12"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("15-estop",
                                        {"EMERGENCY STOP (F12)", "Nothing was running."}, {},
                                        "EnterAcknowledge F12Stop again"));
  t_->keys({"Enter"});
  ASSERT_NO_FATAL_FAILURE(expect_screen("16-acknowledged", {"Emergency stop acknowledged."},
                                        {"EMERGENCY STOP (F12)"}, "F1Help"));
  t_->keys({"q"});
  ASSERT_TRUE(t_->wait_for_end()) << t_->screen();
}

INSTANTIATE_TEST_SUITE_P(Sizes, Session,
                         ::testing::Values(std::make_pair(80, 24), std::make_pair(160, 48)),
                         [](const auto& size) {
                           return std::to_string(size.param.first) + "x" +
                                  std::to_string(size.param.second);
                         });

}  // namespace
}  // namespace graspctl::test
