// The console's real-hand mode and map export through a real terminal: graspctl console in a
// detached tmux session runs a campaign on the "emulator" backend (the real-hand path: the CAN
// driver, the hand's protocol, the guide and the verdict, against the hand emulator on an
// in-process virtual bus), and writes the map pane's PNG.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "storage/database.hpp"
#include "tests/console/tui_fixture.hpp"
#include "tests/console/tui_tmux.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

using namespace std::chrono_literals;

// a campaign on the hand emulator: n trials of the 2-finger glue stick from the top, the first
// at +20 mm along x
std::string emulator_campaign(int trials) {
  return campaign_file_text({.name = "bench",
                             .label = "rehearsal on the hand emulator",
                             .backend = "emulator",
                             .seed = 11,
                             .x_min_mm = 20,
                             .x_max_mm = 20.0 + 10.0 * (trials - 1),
                             .step_mm = 10});
}

struct StoredRow {
  std::string outcome, reason, note, judged_by;
};

// the campaign's results in the order they were stored
std::vector<StoredRow> stored(const std::filesystem::path& db_path) {
  std::vector<StoredRow> rows;
  if (!std::filesystem::exists(db_path)) return rows;
  Database db = Database::open(db_path, Database::Mode::kReadOnly);
  Statement s = db.prepare(
      "SELECT outcome, failure_reason, note, judged_by FROM trial_results ORDER BY finished_at, "
      "trial_id");
  while (s.step()) {
    rows.push_back(
        StoredRow{s.column_text(0), s.column_text(1), s.column_text(2), s.column_text(3)});
  }
  return rows;
}

class RealHandConsole : public ::testing::Test {
 protected:
  std::filesystem::path db() const { return dir_ / "bench.db"; }
  // the console with a campaign file ready to be created with n
  std::string console(int trials, const std::vector<std::string>& extra = {}) {
    std::ofstream(dir_ / "bench.toml") << emulator_campaign(trials);
    std::vector<std::string> args{
        "console",   "--db", db().string(), "--log", (dir_ / "console.log").string(),
        "--poll-ms", "100"};
    args.insert(args.end(), extra.begin(), extra.end());
    return graspctl_command(args);
  }
  void create_campaign(TmuxConsole& t) {
    ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
    t.keys({"n"});
    ASSERT_TRUE(t.wait_for_text("New campaign from a preset")) << t.screen();
    t.type((dir_ / "bench.toml").string());
    t.keys({"Enter"});
    ASSERT_TRUE(t.wait_for_text("Run campaign ")) << t.screen();
    t.keys({"r"});
  }
  // waits until the console's run has ended: the title says neither "running" nor "stopping"
  // (a q before that asks first, an r is refused)
  static bool wait_run_ended(TmuxConsole& t) {
    return t.wait_for_all({"graspctl console"}, {"running bench", "stopping bench"});
  }
  bool wait_rows(std::size_t n) {
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (stored(db()).size() >= n) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }
  TempDir dir_;
};

TEST_F(RealHandConsole, GuideShowsTheOffsetRunsOnEnterAndStoresTheVerdict) {
  // the operator is asked once, $USER offered
  TmuxConsole t(dir_.path(), 110, 34, "USER=ana.lab " + console(1));
  create_campaign(t);
  ASSERT_TRUE(t.wait_for_text("Operator name (asked once per session): ana.lab_", 30s))
      << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("operator ana.lab")) << t.screen();
  // the guide: the trial, the offset in mm and the drawing
  ASSERT_TRUE(t.wait_for_all(
      {"PLACE THE OBJECT: glue_stick, form 2, approach top", "x +20 mm, y +0 mm", "●"}))
      << t.screen();
  // nothing runs before the operator confirms
  EXPECT_TRUE(stored(db()).empty());
  t.keys({"Enter"});
  // the fingers close on the emulated hand, watched live; then the form asks for the verdict
  ASSERT_TRUE(t.wait_for_all({"Judge the trial", "glue_stick form 2 top adaptive (+20, +0) mm",
                              "Measured: first contact", "Operator  ana.lab"},
                             {}, 30s))
      << t.screen();
  // behind the form, the live view follows the hand's own cycles
  ASSERT_TRUE(t.wait_for_all({"Phase holding: waiting for the verdict",
                              "Trial: glue_stick form 2 top adaptive (+20, +0) mm"}))
      << t.screen();
  t.keys({"f", "Down", "Right", "Right", "Down"});
  t.type("slid when shaken");
  ASSERT_TRUE(t.wait_for_text("Reason    dropped")) << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(wait_rows(1)) << t.screen();
  const std::vector<StoredRow> rows = stored(db());
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].outcome, "failure");
  EXPECT_EQ(rows[0].reason, "dropped");
  EXPECT_EQ(rows[0].note, "slid when shaken");
  EXPECT_EQ(rows[0].judged_by, "ana.lab");
  // the campaigns pane counts it from the database, and the run has ended
  t.keys({"1"});
  ASSERT_TRUE(t.wait_for_all({"bench", "   1/1", "adaptive 0/1"}, {"running bench"})) << t.screen();
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
}

TEST_F(RealHandConsole, EmergencyStopEndsTheTrialAsAnErrorFromTwoScreens) {
  TmuxConsole t(dir_.path(), 110, 34, console(3, {"--operator", "ben"}));
  create_campaign(t);
  // the first trial waits for its object; the operator looks at the map pane and stops the hand
  ASSERT_TRUE(t.wait_for_text("PLACE THE OBJECT", 30s)) << t.screen();
  t.keys({"3"});
  ASSERT_TRUE(t.wait_for_text("(no finished trials yet)")) << t.screen();
  t.keys({"F12"});
  ASSERT_TRUE(t.wait_for_text("EMERGENCY STOP (F12)")) << t.screen();
  // the banner is red (white on red: 41)
  const std::regex red_banner("\x1b\\[[0-9;]*41m[^\x1b]*EMERGENCY STOP");
  EXPECT_TRUE(std::regex_search(t.screen(true), red_banner)) << t.screen(true);
  ASSERT_TRUE(wait_rows(1)) << t.screen();
  EXPECT_EQ(stored(db())[0].outcome, "error");
  EXPECT_EQ(stored(db())[0].reason, "emergency_stop");
  // the campaign stopped: its run ends, having stored no other trial
  ASSERT_TRUE(wait_run_ended(t)) << t.screen();
  EXPECT_EQ(stored(db()).size(), 1U);
  // the banner stays until Enter: the 1 typed before it is swallowed, so the map pane stays
  ASSERT_TRUE(t.wait_for_text("EnterAcknowledge F12Stop again")) << t.screen();
  t.keys({"1", "Enter"});
  ASSERT_TRUE(t.wait_for_all({"graspctl console"}, {"EMERGENCY STOP (F12)"})) << t.screen();
  EXPECT_NE(t.last_screen().find("pPNG"), std::string::npos) << t.last_screen();
  EXPECT_EQ(t.last_screen().find("Results so far"), std::string::npos) << t.last_screen();
  // resumed, the next trial is placed and closes; while the verdict form is open, F12 again
  t.keys({"1", "r"});
  ASSERT_TRUE(t.wait_for_all({"PLACE THE OBJECT", "x +30 mm, y +0 mm"}, {}, 30s)) << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Judge the trial", 30s)) << t.screen();
  t.keys({"s", "Down", "Down"});
  t.type("half typed");
  t.keys({"F12"});
  ASSERT_TRUE(t.wait_for_text("EMERGENCY STOP (F12)")) << t.screen();
  ASSERT_TRUE(wait_rows(2)) << t.screen();
  const std::vector<StoredRow> rows = stored(db());
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[1].outcome, "error");
  EXPECT_EQ(rows[1].reason, "emergency_stop");
  EXPECT_EQ(rows[1].note, "");  // the half-typed verdict was never given
  // the form went with the trial
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"graspctl console"}, {"EMERGENCY STOP (F12)", "Judge the trial"}))
      << t.screen();
  ASSERT_TRUE(wait_run_ended(t)) << t.screen();
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
  const std::string log = read_file(dir_ / "console.log");
  EXPECT_NE(log.find("EMERGENCY STOP (F12)"), std::string::npos) << log;
  EXPECT_NE(log.find("emergency stop acknowledged"), std::string::npos) << log;
}

// the width and height of a PNG from its IHDR chunk, after checking the signature
bool png_size(const std::string& bytes, std::uint32_t& width, std::uint32_t& height) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature) != 0) return false;
  if (bytes.compare(12, 4, "IHDR") != 0) return false;
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i)
      v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  width = be32(16);
  height = be32(20);
  return true;
}

TEST(ConsoleMapExport, PngKeyWritesTheMapOfGraspctlExportMap) {
  TempDir dir;
  write_fixture_db(dir / "trials.db");
  const std::string cmd =
      graspctl_command({"console", "--db", (dir / "trials.db").string(), "--poll-ms", "100"});
  TmuxConsole t(dir.path(), 100, 30, cmd);
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"map 1 of 1: glue_stick, form 2, top", "pPNG"})) << t.screen();
  t.keys({"p"});
  // the default: beside the database, named after the campaign and the setting
  const auto png = dir / "fig5-mini-glue_stick-2f-top.png";
  ASSERT_TRUE(t.wait_for_all({"Write the map glue_stick/2/top as PNG to", png.filename().string()}))
      << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"Wrote ", "(1024x1024)"}, {}, 30s)) << t.screen();
  const std::string bytes = read_file(png);
  std::uint32_t w = 0;
  std::uint32_t h = 0;
  ASSERT_TRUE(png_size(bytes, w, h)) << "not a PNG: " << bytes.size() << " bytes";
  EXPECT_EQ(w, 1024U);
  EXPECT_EQ(h, 1024U);
  EXPECT_FALSE(std::filesystem::exists(png.string() + ".tmp"));
  // the very picture of the command line's export
  const ProcessResult r =
      run_graspctl({"export", "map", "--db", (dir / "trials.db").string(), "--campaign",
                    "fig5-mini", "--out", (dir / "cli.png").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(read_file(dir / "cli.png") == bytes) << "the console's PNG differs from export map's";
  // e: the grasp quality of the same setting, the picture of export quality
  t.keys({"e"});
  const auto quality = dir / "fig5-mini-glue_stick-2f-top-quality.png";
  ASSERT_TRUE(t.wait_for_all({"Write the grasp quality of glue_…", quality.filename().string()}))
      << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"Wrote ", "quality.png (1200x800)"}, {}, 30s)) << t.screen();
  const ProcessResult q =
      run_graspctl({"export", "quality", "--db", (dir / "trials.db").string(), "--campaign",
                    "fig5-mini", "--out", (dir / "cli-quality.png").string()});
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_TRUE(read_file(dir / "cli-quality.png") == read_file(quality))
      << "the console's quality PNG differs from export quality's";
  // a file that cannot be written is an error on the status line, and the console goes on
  t.keys({"p"});
  ASSERT_TRUE(t.wait_for_text("as PNG to")) << t.screen();
  t.keys({"-N", "120", "BSpace"});
  t.type((dir / "no-such-dir" / "m.png").string());
  t.keys({"Enter"});
  // the path shows in the prompt as it is typed: the error's own words say the job has ended
  ASSERT_TRUE(t.wait_for_all({"cannot be written"}, {"Writing ", "Wrote "}, 30s)) << t.screen();
  EXPECT_FALSE(std::filesystem::exists(dir / "no-such-dir"));
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
}

}  // namespace
}  // namespace graspctl::test
