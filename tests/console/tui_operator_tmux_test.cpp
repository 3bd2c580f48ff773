// The console as an operator meets it, through a real terminal at 80x24 and 160x48: failures of
// background work on screen, a status line that tells the truth, the prompts, the query pane for
// triage, small screens, exports and the emergency stop.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "tests/console/tui_fixture.hpp"
#include "tests/console/tui_tmux.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

using namespace std::chrono_literals;

struct Size {
  int cols;
  int rows;
};

std::string size_name(const ::testing::TestParamInfo<Size>& info) {
  return std::to_string(info.param.cols) + "x" + std::to_string(info.param.rows);
}

// row i (from 0) of a captured screen; negative counts from the bottom (-1: the key bar)
std::string row(const std::string& screen, int i) {
  std::vector<std::string> lines;
  std::istringstream in(screen);
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  if (i < 0) i += static_cast<int>(lines.size());
  return i >= 0 && i < static_cast<int>(lines.size()) ? lines[static_cast<std::size_t>(i)] : "";
}

// the text drawn in red (SGR 31 or white on red 41) somewhere on the screen with escapes
bool red(const std::string& sgr, const std::string& text) {
  // the colour's code, maybe other attributes after it, then the text
  const std::regex re("\x1b\\[[0-9;]*(31|41)m(\x1b\\[[0-9;]*m)*[^\x1b]*" +
                      std::regex_replace(text, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)"));
  return std::regex_search(sgr, re);
}

// a campaign on a CAN interface that does not exist: stored, then its run fails
const GlueStickCampaign kCanCampaign{
    .name = "canfail", .label = "a hand that is not there", .backend = "can:nohand0"};
// more trials than a test waits for
const GlueStickCampaign kLong{
    .name = "long", .label = "a campaign that outlasts its test", .repetitions = 400};
const GlueStickCampaign kOne{.name = "one", .label = "one trial"};
const GlueStickCampaign kTiny{.name = "tiny",
                              .label = "two trials from the console",
                              .strategies = R"(["adaptive", "non_adaptive"])"};

class Operator : public ::testing::TestWithParam<Size> {
 protected:
  std::filesystem::path db() const { return dir_ / "t.db"; }
  std::filesystem::path log() const { return dir_ / "console.log"; }
  std::string console(const std::filesystem::path& db_path) const {
    return "cd '" + dir_.path().string() + "' && " +
           graspctl_command(
               {"console", "--db", db_path.string(), "--log", log().string(), "--poll-ms", "100"});
  }
  std::unique_ptr<TmuxConsole> start(const std::string& command) {
    return std::make_unique<TmuxConsole>(dir_.path(), GetParam().cols, GetParam().rows, command);
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  TempDir dir_;
};

TEST_P(Operator, BackgroundFailuresShowInRedWhereTheOperatorLooks) {
  write("canfail.toml", campaign_file_text(kCanCampaign));
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("does not exist yet")) << t->screen();
  // an unknown preset: said in red on the status line, not "Started"; no database made for it
  t->keys({"n"});
  ASSERT_TRUE(t->wait_for_text("New campaign")) << t->screen();
  t->type("foo");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("no preset called 'foo'")) << t->screen();
  EXPECT_TRUE(red(t->screen(true), "no preset called 'foo'")) << t->screen(true);
  EXPECT_EQ(t->last_screen().find("Start"), std::string::npos) << t->last_screen();
  EXPECT_FALSE(std::filesystem::exists(db()));
  t->keys({"Escape"});
  // a campaign stored, whose run then fails: the status line and its row both say so
  t->keys({"n"});
  ASSERT_TRUE(t->wait_for_text("New campaign")) << t->screen();
  t->type("canfail.toml");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Run campaign ")) << t->screen();
  t->keys({"r"});
  ASSERT_TRUE(t->wait_for_all({"Campaign canfail failed: ", "!canfail"}, {}, 30s)) << t->screen();
  EXPECT_TRUE(red(t->screen(true), "Campaign canfail failed")) << t->screen(true);
  // the message cleared, the row still says why
  t->keys({"Escape"});
  ASSERT_TRUE(t->wait_for_all({"!canfail", "! canfail failed: "}, {"Campaign canfail failed"}))
      << t->screen();
  EXPECT_TRUE(red(t->screen(true), "! canfail failed")) << t->screen(true);
  // and the log has both
  const std::string log_text = read_file(log());
  EXPECT_NE(log_text.find("error shown: no preset called 'foo'"), std::string::npos) << log_text;
  EXPECT_NE(log_text.find("error shown: Campaign canfail failed: "), std::string::npos) << log_text;
}

TEST_P(Operator, ATextFileAsDatabaseIsNamedOnTheStatusLine) {
  write("notes.txt", "not a database\n");
  write("tiny.toml", campaign_file_text(kTiny));
  auto t = start(console(dir_ / "notes.txt"));
  ASSERT_TRUE(t->wait_for_text("not a graspctl database")) << t->screen();
  t->keys({"n"});
  ASSERT_TRUE(t->wait_for_text("New campaign")) << t->screen();
  t->type("tiny.toml");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Run campaign ")) << t->screen();
  t->keys({"r"});
  ASSERT_TRUE(t->wait_for_text("File tiny.toml failed: ")) << t->screen();
  EXPECT_TRUE(red(t->screen(true), "File tiny.toml failed")) << t->screen(true);
  // a message longer than the line takes the lines above it, all of it on screen
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return (row(s, -3) + " " + row(s, -2))
               .find("not a graspctl database (not an SQLite database file at all)") !=
           std::string::npos;
  })) << t->screen();
  EXPECT_EQ(read_file(dir_ / "notes.txt"), "not a database\n");
}

TEST_P(Operator, AReadOnlyDatabaseIsSaidAtStartAndItsWritingKeysAreDisabled) {
  // a file nobody but root may write; as root, the console runs as nobody to see it so
  const auto ro = dir_ / "archive";
  std::filesystem::create_directory(ro);
  write_fixture_db(ro / "trials.db");
  chmod((ro / "trials.db").c_str(), 0444);
  chmod(ro.c_str(), 0777);           // SQLite reads a database only where it may keep its files
  chmod(dir_.path().c_str(), 0777);  // the log stays writable
  std::string command = console(ro / "trials.db");
  if (geteuid() == 0) {
    const std::string as_nobody = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    command = "cd '" + dir_.path().string() + "' && " + as_nobody +
              graspctl_command({"console", "--db", (ro / "trials.db").string(), "--log",
                                log().string(), "--poll-ms", "100"});
  }
  auto t = start(command);
  ASSERT_TRUE(t->wait_for_all({"fig5-mini", "Read-only database: "})) << t->screen();
  EXPECT_TRUE(red(t->screen(true), "Read-only database")) << t->screen(true);
  if (GetParam().cols >= 160) {
    EXPECT_NE(row(t->last_screen(), 0).find("(read-only)"), std::string::npos) << t->last_screen();
  }
  // r and n are dimmed in the key bar, and say why they do nothing
  const std::regex dim_run("\x1b\\[[0-9;]*2[;0-9]*m[^\x1b]*r");
  EXPECT_TRUE(std::regex_search(row(t->screen(true), -1), dim_run)) << t->screen(true);
  t->keys({"r"});
  ASSERT_TRUE(t->wait_for_text("Cannot run a campaign: the database is read-only")) << t->screen();
  t->keys({"n"});
  ASSERT_TRUE(t->wait_for_text("Cannot create a campaign: the database is read-only"))
      << t->screen();
}

// the number in the first match of re's group 1 on the screen, or -1
int number(const std::string& screen, const std::string& re) {
  std::smatch m;
  if (!std::regex_search(screen, m, std::regex(re))) return -1;
  return std::stoi(m[1]);
}

TEST_P(Operator, TheStatusLineTellsTheStateAsItIsNow) {
  write_fixture_db(db());
  write("long.toml", campaign_file_text(kLong));
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("fig5-mini")) << t->screen();
  // an invalid filter's error goes once a valid filter replaced it
  t->keys({"4"});
  ASSERT_TRUE(t->wait_for_text("50 of 50 trials")) << t->screen();
  t->type("/colour=red");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("no column 'colour'")) << t->screen();
  t->keys({"-N", "20", "BSpace"});
  t->type("outcome=failure");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all({"20 of 50 trials"}, {"no column", "Filter: "})) << t->screen();
  // a campaign that runs: the title bar, its row and the status line give the same count
  t->keys({"1", "n"});
  ASSERT_TRUE(t->wait_for_text("New campaign")) << t->screen();
  t->type("long.toml");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Run campaign ")) << t->screen();
  t->keys({"r"});
  ASSERT_TRUE(t->wait_for_all({"running long ", "\n long "}, {}, 30s)) << t->screen();
  for (int i = 0; i < 5; ++i) {
    const std::string s = t->screen();
    const int bar = number(s, R"(running long ([0-9]+)/400 stored)");
    const int listed = number(s, R"(long .* ([0-9]+)/400 )");
    const int status = number(s, R"(Running campaign long: ([0-9]+) of 400 trials stored)");
    ASSERT_GE(bar, 0) << s;
    EXPECT_EQ(bar, listed) << s;
    EXPECT_EQ(bar, status) << s;
    std::this_thread::sleep_for(100ms);
  }
  // the live header: the campaign's count, then this run's
  t->keys({"2"});
  ASSERT_TRUE(t->wait_for_text("Campaign long: ")) << t->screen();
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return std::regex_search(s, std::regex(R"(Campaign long: [0-9]+ of 400 stored; this run:)"));
  })) << t->screen();
  // the stop is said, then replaced by how the run ended
  t->keys({"s"});
  ASSERT_TRUE(t->wait_for_text("Stopping after the trials in progress")) << t->screen();
  ASSERT_TRUE(t->wait_for_all({"Campaign long stopped: "}, {"Stopping"}, 60s)) << t->screen();
  // a single trial stops at once, and says so
  t->keys({"t"});
  ASSERT_TRUE(t->wait_for_text("Trial (")) << t->screen();
  t->keys({"Enter"});
  // not stored, and said so: the title holds no count of stored trials for it
  ASSERT_TRUE(t->wait_for_all({"Single trial running", "running single trial (not stored)"}))
      << t->screen();
  EXPECT_EQ(t->last_screen().find("0/1 stored"), std::string::npos) << t->last_screen();
  t->keys({"s"});
  ASSERT_TRUE(t->wait_for_all({"Single trial stopped (not stored)."},
                              {"after the trials in progress"}, 30s))
      << t->screen();
  EXPECT_NE(read_file(log()).find("single trial: run ended, not stored"), std::string::npos)
      << read_file(log());
}

TEST_P(Operator, NewOffersPresetsAndFilesCompletesAndOffersARevision) {
  write_fixture_db(db());
  write("one.toml", campaign_file_text(kOne));
  write("side.toml", campaign_file_text({.name = "side-mini", .label = "side grasp"}));
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("fig5-mini")) << t->screen();
  // the presets and the campaign files of the working directory, completed with Tab
  t->keys({"n"});
  ASSERT_TRUE(t->wait_for_all({"Tab completes: ", "demo", "one.toml"})) << t->screen();
  if (GetParam().cols >= 160) {
    EXPECT_NE(t->last_screen().find("paper-fig5"), std::string::npos) << t->last_screen();
    EXPECT_NE(t->last_screen().find("side.toml"), std::string::npos) << t->last_screen();
  }
  t->type("o");
  t->keys({"Tab"});
  ASSERT_TRUE(t->wait_for_text("one.toml_")) << t->screen();
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all({"Run campaign one: 1 trial?", "r: run it", "Esc: cancel"}))
      << t->screen();
  t->keys({"r"});
  ASSERT_TRUE(t->wait_for_text("Campaign one finished: 1 of 1 trials stored.", 60s)) << t->screen();
  // nothing runs unseen: the two-hour preset says its size, and what its estimate lacks (no
  // 3-finger trial is stored); Esc runs nothing
  t->keys({"n", "C-u"});
  t->type("paper-fig5");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all(
      {"Run campaign paper-fig5: 26460 trials?", "no stored trial of a", "3-finger grasp"}))
      << t->screen();
  t->keys({"Escape"});
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return s.find("Run campaign") == std::string::npos;
  })) << t->screen();
  EXPECT_EQ(t->last_screen().find("running paper-fig5"), std::string::npos) << t->last_screen();
  // again, from the prompt's history (before paper-fig5): stored and complete, so a new revision
  // is offered
  t->keys({"n", "Up", "Up"});
  ASSERT_TRUE(t->wait_for_text("one.toml_")) << t->screen();
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all({"Campaign one is stored already: 1 of 1 trials, complete.",
                               "v: store this plan as a new revision"},
                              {"r: resume"}))
      << t->screen();
  t->keys({"v"});
  // the status line said "finished" for revision 1 already: wait for revision 2 in the file
  ProcessResult list;
  for (int i = 0; i < 300; ++i) {
    list = run_graspctl({"campaign", "list", "--db", db().string()});
    if (std::regex_search(list.out, std::regex(R"(one +2 +sim +1/1)"))) break;
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_TRUE(std::regex_search(list.out, std::regex(R"(one +2 +sim +1/1)"))) << list.out;
  ASSERT_TRUE(t->wait_for_text("Campaign one finished: 1 of 1 trials stored.", 60s)) << t->screen();
  // a campaign stopped half way is offered to resume
  t->keys({"n"});
  t->type("side.toml");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all(
      {"Campaign side-mini is stored already: 8 of 20 trials.", "r: resume it", "Esc: cancel"}))
      << t->screen();
  t->keys({"Escape"});
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return s.find("Esc: cancel") == std::string::npos;
  })) << t->screen();
}

TEST_P(Operator, QueryPaneIsMadeForTriage) {
  write_fixture_db(db());
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("fig5-mini")) << t->screen();
  t->keys({"4"});
  ASSERT_TRUE(t->wait_for_text("50 of 50 trials of fig5-mini")) << t->screen();
  // the key columns first, each as wide as its values
  const std::regex key_columns(
      "^object +form +approach +strategy +offset_x_mm +offset_y_mm +outcome");
  EXPECT_TRUE(std::regex_search(row(t->last_screen(), 1), key_columns)) << t->last_screen();
  // End: the last column, with the table filling the screen from its left; Home: the first
  t->keys({"End"});
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return std::regex_search(s, std::regex(R"(column ([0-9]+)/\1(?![0-9]))"));
  })) << t->screen();
  EXPECT_NE(row(t->last_screen(), 1).substr(0, 1), " ") << t->last_screen();
  t->keys({"Home"});
  ASSERT_TRUE(t->wait_for_text("column 1/")) << t->screen();
  // sort by offset_x_mm (the fifth column): ascending, then descending
  t->keys({"Right", "Right", "Right", "Right", "o"});
  ASSERT_TRUE(t->wait_for_text("sort: offset_x_mm ↑")) << t->screen();
  EXPECT_TRUE(std::regex_search(row(t->last_screen(), 2), std::regex(R"(top +\S+ +-10 )")))
      << t->last_screen();
  t->keys({"o"});
  ASSERT_TRUE(t->wait_for_text("sort: offset_x_mm ↓")) << t->screen();
  EXPECT_TRUE(std::regex_search(row(t->last_screen(), 2), std::regex(R"(top +\S+ +10 )")))
      << t->last_screen();
  // one row, every column
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all({"Trial 1 of 50: every column", "failure_reason", "campaign "}))
      << t->screen();
  // the next and the previous trial without leaving the view
  t->keys({"Right"});
  ASSERT_TRUE(t->wait_for_text("Trial 2 of 50: every column")) << t->screen();
  t->keys({"Left"});
  ASSERT_TRUE(t->wait_for_text("Trial 1 of 50: every column")) << t->screen();
  t->keys({"Escape"});
  ASSERT_TRUE(t->wait_for_all({"50 of 50 trials"}, {"every column"})) << t->screen();
  // Ctrl-U empties the prompt, Ctrl-W drops its last word; / starts a new filter
  t->type("/outcome=failurebogus");
  t->keys({"C-u"});
  t->type("outcome=failure strategy=bogus");
  t->keys({"C-w", "Enter"});
  ASSERT_TRUE(t->wait_for_all({"20 of 50 trials", "filter: outcome=failure"}, {"Filter: "}))
      << t->screen();
  t->type("/");
  ASSERT_TRUE(t->wait_for([](const std::string& s) { return row(s, -2) == "Filter: _"; }))
      << t->screen();
  t->keys({"Escape"});
  // the campaigns pane takes the same filters, and Esc clears its filter too
  t->keys({"1"});
  t->type("/backend=sim");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("2 of 2 campaigns")) << t->screen();
  t->type("/campaign=side-mini");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_all({"1 of 2 campaigns", "side-mini"}, {"fig5-mini"})) << t->screen();
  t->keys({"Escape"});
  ASSERT_TRUE(t->wait_for_all({"2 of 2 campaigns", "fig5-mini"})) << t->screen();
  // t checks each word as it is typed, and offers the last trial again; a word that begins a
  // valid name is not wrong yet
  t->keys({"2", "t", "C-u"});
  t->type("g");
  ASSERT_TRUE(t->wait_for_text("g_")) << t->screen();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(t->screen().find("not in the catalogue"), std::string::npos) << t->last_screen();
  t->keys({"C-u"});
  t->type("spoon");
  ASSERT_TRUE(t->wait_for_text("object 'spoon': not in the catalogue")) << t->screen();
  t->keys({"C-w"});
  t->type("glue_stick 4");
  ASSERT_TRUE(t->wait_for_text("form '4': expected 2, 3 or 5")) << t->screen();
  t->keys({"BSpace"});
  t->type("2 top adaptive 0,0 3");
  ASSERT_TRUE(t->wait_for_all({"glue_stick 2 top adaptive 0,0 3_"}, {"expected", "catalogue"}))
      << t->screen();
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Single trial finished (not stored).", 60s)) << t->screen();
  t->keys({"t"});
  ASSERT_TRUE(t->wait_for_text("glue_stick 2 top adaptive 0,0 3_")) << t->screen();
}

TEST_P(Operator, LayoutsFitTheScreen) {
  write_fixture_db(db());
  auto t = start(console(db()));
  // the results before the label: whole at 80 columns too
  ASSERT_TRUE(t->wait_for_all({"adaptive 21/25  non_adaptive 9/25", "adaptive 0/8"}))
      << t->screen();
  EXPECT_NE(row(t->last_screen(), -1).find("F12E-STOP"), std::string::npos) << t->last_screen();
  EXPECT_NE(row(t->last_screen(), -1).find("qQuit"), std::string::npos) << t->last_screen();
  // the map as large as the screen allows, its cursor in brackets on the zero-offset cell
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("cursor x +0 mm, y +0 mm")) << t->screen();
  const int scale = GetParam().cols >= 160 ? 4 : 3;
  std::string blocks;
  for (int i = 0; i < 2 * scale; ++i)
    blocks += "█";
  std::string cursor = "[";
  for (int i = 0; i < 2 * scale - 2; ++i)
    cursor += "█";
  cursor += "]";
  EXPECT_NE(t->last_screen().find(blocks + cursor + blocks), std::string::npos) << t->last_screen();
  // adaptive-only cells by their letter, in red, the PNG's colour for them
  EXPECT_NE(t->last_screen().find("AAAAAA"), std::string::npos) << t->last_screen();
  EXPECT_TRUE(std::regex_search(t->screen(true), std::regex("\x1b\\[[0-9;]*31m[^\x1b]*A")))
      << t->screen(true);
  // a small terminal: F12 and q stay in the key bar; the help scrolls
  t->resize(60, 15);
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    const std::string keys = row(s, 14);
    return keys.find("F12E-STOP") != std::string::npos && keys.find("qQuit") != std::string::npos;
  })) << t->screen();
  t->keys({"F1"});
  ASSERT_TRUE(t->wait_for_text("Up/Down")) << t->screen();
  EXPECT_EQ(t->last_screen().find("Log file:"), std::string::npos) << t->last_screen();
  t->keys({"-N", "40", "Down"});
  ASSERT_TRUE(t->wait_for_text("Log file:")) << t->screen();
  t->keys({"x"});
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return s.find("Log file:") == std::string::npos;
  })) << t->screen();
  // too small: keys wait, so nothing changes unseen
  t->resize(50, 10);
  ASSERT_TRUE(t->wait_for_text("terminal too small: 50x10")) << t->screen();
  t->keys({"4"});
  t->resize(GetParam().cols, GetParam().rows);
  ASSERT_TRUE(t->wait_for_text("cursor x +0 mm, y +0 mm")) << t->screen();
}

// a campaign that runs from -10 to +10 mm: the map's first cells are at -10 mm
const GlueStickCampaign kRow{
    .name = "row", .label = "five offsets", .repetitions = 3, .x_min_mm = -10, .x_max_mm = 10};

// a database in a folder the console may not write: the log goes to the temporary folder, and
// the start-up message says where
TEST(OperatorLog, ALogThatCannotGoBesideTheDatabaseSaysWhereItWent) {
  TempDir dir;
  const auto ro = dir / "archive";
  const auto tmp = dir / "tmp";
  std::filesystem::create_directory(ro);
  std::filesystem::create_directory(tmp);
  write_fixture_db(ro / "trials.db");
  chmod((ro / "trials.db").c_str(), 0444);
  chmod(ro.c_str(), 0555);
  chmod(tmp.c_str(), 0777);
  chmod(dir.path().c_str(), 0755);
  const std::string as =
      geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  TmuxConsole t(
      dir.path(), 200, 30,
      "cd '" + dir.path().string() + "' && TMPDIR='" + tmp.string() + "' " + as +
          graspctl_command({"console", "--db", (ro / "trials.db").string(), "--poll-ms", "100"}));
  // (the message wraps: its parts are looked for one by one)
  ASSERT_TRUE(t.wait_for_all(
      {"fig5-mini", "The log is", "tmp/graspctl-console.log (the database's", "is not writable)."}))
      << t.screen();
  EXPECT_TRUE(std::filesystem::exists(tmp / "graspctl-console.log"));
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
}

TEST(OperatorMap, TheCursorStartsAtZeroOffsetOnAPartlyRunCampaign) {
  TempDir dir;
  std::ofstream(dir / "row.toml") << campaign_file_text(kRow);
  TmuxConsole t(
      dir.path(), 80, 24,
      "cd '" + dir.path().string() + "' && " +
          graspctl_command({"console", "--db", (dir / "t.db").string(), "--poll-ms", "100"}));
  ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
  t.keys({"n"});
  t.type("row.toml");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Run campaign ")) << t.screen();
  t.keys({"r"});
  ASSERT_TRUE(t.wait_for_text("running row", 30s)) << t.screen();
  // the map opened while the first trials come in is the plan's: its axes run from -10 to +10 mm
  // before the last cells have run, and the cursor ends on 0 mm once it has trials
  t.keys({"3"});
  ASSERT_TRUE(t.wait_for([](const std::string& s) {
    return s.find("running row") != std::string::npos &&
           s.find("row: map 1 of 1") != std::string::npos;
  })) << t.screen();
  EXPECT_TRUE(std::regex_search(t.last_screen(), std::regex(R"(\n +-10 +\+10\s)")))
      << t.last_screen();
  ASSERT_TRUE(t.wait_for_text("Campaign row finished", 120s)) << t.screen();
  ASSERT_TRUE(t.wait_for_text("cursor x +0 mm, y +0 mm: adaptive ")) << t.screen();
}

TEST_P(Operator, ExportsAskBeforeReplacingAndRefuseStrayNames) {
  write_fixture_db(db());
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("fig5-mini")) << t->screen();
  t->keys({"4"});
  ASSERT_TRUE(t->wait_for_text("50 of 50 trials")) << t->screen();
  t->type("/outcome=failure");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("20 of 50 trials")) << t->screen();
  // named after the campaign and the filter
  const auto csv = dir_ / "fig5-mini-outcome_failure.csv";
  t->keys({"c"});
  ASSERT_TRUE(t->wait_for_text("fig5-mini-outcome_failure.csv_")) << t->screen();
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Exported 20 trials")) << t->screen();
  const std::string first = read_file(csv);
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 21) << first;
  // again: asked first; n keeps the file
  t->keys({"c", "Enter"});
  ASSERT_TRUE(t->wait_for_all({"exists already.", "Replace it?", "y: replace it", "n: keep it"}))
      << t->screen();
  t->keys({"n"});
  ASSERT_TRUE(t->wait_for_text("nothing written")) << t->screen();
  // a new filter, y replaces it
  t->type("/outcome=failure strategy=adaptive");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("4 of 50 trials")) << t->screen();
  t->keys({"c", "C-u"});
  t->type(csv.string());
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Replace it?")) << t->screen();
  t->keys({"y"});
  ASSERT_TRUE(t->wait_for_text("Exported 4 trials")) << t->screen();
  EXPECT_NE(read_file(csv), first);
  // stray keys typed after the name: refused, nothing written
  t->keys({"c"});
  t->type("&tev 4d&~");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("name must end in .csv")) << t->screen();
  t->keys({"Escape"});
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_.path()))
    files += e.path().string().find(".csv") != std::string::npos ? 1 : 0;
  EXPECT_EQ(files, 1);
}

TEST_P(Operator, TheEmergencyBannerHasItsOwnKeysAndLeavesTheMapInView) {
  write("long.toml", campaign_file_text(kLong));
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("does not exist yet")) << t->screen();
  t->keys({"n"});
  t->type("long.toml");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Run campaign ")) << t->screen();
  t->keys({"r"});
  ASSERT_TRUE(t->wait_for_text("running long", 30s)) << t->screen();
  t->keys({"3"});
  ASSERT_TRUE(t->wait_for_text("cursor x +0 mm", 30s)) << t->screen();
  t->keys({"F12"});
  ASSERT_TRUE(t->wait_for_text("EMERGENCY STOP (F12)")) << t->screen();
  // the map stays above the banner; the key bar says what works now
  ASSERT_TRUE(t->wait_for([](const std::string& s) {
    return s.find("map 1 of 1") != std::string::npos &&
           s.find("cursor x +0 mm") != std::string::npos &&
           row(s, -1) == "EnterAcknowledge F12Stop again";
  })) << t->screen();
  // once the campaign has stopped, the banner says so
  ASSERT_TRUE(t->wait_for_all({"Campaign long has stopped: "}, {"stops after the trials"}, 60s))
      << t->screen();
  t->keys({"1", "Enter"});
  ASSERT_TRUE(t->wait_for_all({"Emergency stop acknowledged.", "pPNG"}, {"EMERGENCY STOP"}))
      << t->screen();
}

TEST_P(Operator, TheSmallerPoints) {
  write("one.toml", campaign_file_text(kOne));
  auto t = start(console(db()));
  ASSERT_TRUE(t->wait_for_text("does not exist yet")) << t->screen();
  // a database not made yet is a hint, not an error: not in the error's red
  EXPECT_FALSE(red(t->screen(true), "does not exist yet")) << t->screen(true);
  // with nothing running and no campaign, s (stop), r (run) and Enter (map) are dimmed
  for (const char* key : {"s", "r", "E"}) {
    EXPECT_TRUE(std::regex_search(row(t->screen(true), -1),
                                  std::regex(std::string("\x1b\\[[0-9;]*2[;0-9]*m[^\x1b]*") + key)))
        << key << ": " << t->screen(true);
  }
  // the empty live pane says how to start a trial here, with the key that starts a new one
  t->keys({"2"});
  ASSERT_TRUE(t->wait_for_all({"No trial is running.", "(n a new one, r a stored one)"}))
      << t->screen();
  EXPECT_NE(t->last_screen().find("or set up a single trial with t."), std::string::npos)
      << t->last_screen();
  // the help's keys in one column
  t->keys({"F1"});
  ASSERT_TRUE(t->wait_for_text("graspctl console: keys")) << t->screen();
  const auto label_at = [](const std::string& s, const std::string& key) {
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);) {
      const auto k = l.find("  " + key + "  ");
      if (k != std::string::npos) return l.find_first_not_of(' ', k + 2 + key.size());
    }
    return std::string::npos;
  };
  const std::string help = t->last_screen();
  EXPECT_NE(label_at(help, "F1, ?"), std::string::npos) << help;
  EXPECT_EQ(label_at(help, "F1, ?"), label_at(help, "Tab, Shift-Tab")) << help;
  EXPECT_EQ(label_at(help, "q, F10"), label_at(help, "t")) << help;
  t->keys({"x"});
  // a campaign of one trial: counts in the singular, the campaign's apart from this run's
  t->keys({"1", "n"});
  t->type("one.toml");
  t->keys({"Enter"});
  ASSERT_TRUE(t->wait_for_text("Run campaign one: 1 trial?")) << t->screen();
  t->keys({"r", "2"});
  ASSERT_TRUE(t->wait_for_text("Campaign one (finished): ", 60s)) << t->screen();
  const std::string live = t->last_screen();
  EXPECT_TRUE(std::regex_search(
      live,
      std::regex(
          R"(Campaign one \(finished\): 1 of 1 stored; this run: 1 stored \(1 (success|failure|error), )")))
      << live;
  EXPECT_EQ(live.find("1 successes"), std::string::npos) << live;
  // what the displacement measures, and the torque bars' scale
  EXPECT_NE(live.find("object off its start"), std::string::npos) << live;
  EXPECT_NE(live.find("outcome: "), std::string::npos) << live;
  if (GetParam().cols >= 160) {
    EXPECT_TRUE(std::regex_search(live, std::regex(R"(bars full at (10|25|50|100)% of the limit)")))
        << live;
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, Operator, ::testing::Values(Size{80, 24}, Size{160, 48}),
                         size_name);

TEST(ConsoleCli, DatabaseInAMissingFolderIsNamed) {
  TempDir dir;
  const ProcessResult r =
      run_graspctl({"console", "--db", (dir / "no-such-folder" / "t.db").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the folder"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no-such-folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("log"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace graspctl::test
