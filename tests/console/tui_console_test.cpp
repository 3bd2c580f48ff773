// The console through a real terminal: graspctl console runs in a detached tmux session of a fixed
// size, keys go in, the screen is read back.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "tests/console/tui_fixture.hpp"
#include "tests/console/tui_tmux.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

int count(const std::string& s, const std::string& part) {
  int n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + part.size()))
    ++n;
  return n;
}

// the console's process id, from the first line it writes to its log
pid_t console_pid(const std::filesystem::path& log) {
  const std::regex re("console started, pid ([0-9]+)");
  std::smatch m;
  const std::string text = read_file(log);
  if (!std::regex_search(text, m, re)) return -1;
  return static_cast<pid_t>(std::stol(m[1]));
}

class ConsoleTest : public ::testing::Test {
 protected:
  void SetUp() override { write_fixture_db(db()); }
  std::filesystem::path db() const { return dir_ / "trials.db"; }
  std::filesystem::path log() const { return dir_ / "console.log"; }
  std::string console(const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> args{"console",      "--db",      db().string(), "--log",
                                  log().string(), "--poll-ms", "100"};
    args.insert(args.end(), extra.begin(), extra.end());
    return graspctl_command(args);
  }
  // a shell around the console that records the terminal modes before and after it, and how it
  // ended; MODES-NOTED shows once the modes after it are in their file
  std::string wrapped() const {
    const std::string before = (dir_ / "stty-before").string();
    const std::string after = (dir_ / "stty-after").string();
    // the shell only notes a Ctrl-C (the console in the foreground gets it too) and goes on
    return "trap : INT; stty -a > '" + before + "'; echo SHELL-BEFORE-CONSOLE; " + console() +
           "; echo EXIT=$?; stty -a > '" + after + "'; echo MODES-NOTED; sleep 600";
  }
  void expect_terminal_restored(TmuxConsole& t) {
    EXPECT_EQ(t.pane_format("alternate_on"), "0") << "still on the alternate screen";
    EXPECT_EQ(t.pane_format("cursor_flag"), "1") << "cursor left invisible";
    const std::string before = read_file(dir_ / "stty-before");
    ASSERT_FALSE(before.empty());
    EXPECT_EQ(read_file(dir_ / "stty-after"), before) << "terminal modes changed";
    const std::string s = t.screen();
    EXPECT_NE(s.find("SHELL-BEFORE-CONSOLE"), std::string::npos) << s;
    EXPECT_EQ(s.find("graspctl console"), std::string::npos) << "console left on screen:\n" << s;
  }
  // the console of wrapped() ended with the shell's line exit_line ("EXIT=0"), the shell noted
  // the modes after it, and the terminal is as it was
  void expect_ended_and_restored(TmuxConsole& t, const std::string& exit_line) {
    ASSERT_TRUE(t.wait_for_all({exit_line, "MODES-NOTED"})) << t.screen();
    expect_terminal_restored(t);
  }
  // from the campaign list to the query table of all of fig5-mini's trials
  void open_query_table(TmuxConsole& t) {
    ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
    t.keys({"4"});
    ASSERT_TRUE(t.wait_for_text("50 of 50 trials of fig5-mini")) << t.screen();
  }
  // types a new filter into the query table and waits for its count line, with none of absent
  // left on the screen
  void filter_query(TmuxConsole& t, const std::string& filter, const std::string& count_line,
                    const std::vector<std::string>& absent = {}) {
    t.type("/" + filter);
    t.keys({"Enter"});
    ASSERT_TRUE(t.wait_for_all({count_line}, absent)) << t.screen();
  }
  // sends the console the signal, to the process id it logged
  void signal_console(int signal) {
    const pid_t pid = console_pid(log());
    ASSERT_GT(pid, 0) << read_file(log());
    ASSERT_EQ(kill(pid, signal), 0);
  }
  TempDir dir_;
};

TEST_F(ConsoleTest, CampaignListAppearsWithProgressAndResults) {
  TmuxConsole t(dir_.path(), 110, 30, console());
  // all on one screen: 25 cells, adaptive fails in the 4 corners, non-adaptive succeeds in the 9
  // central cells; the key bar drawn too
  ASSERT_TRUE(t.wait_for_all({"side-mini", "fig5-mini", "glue stick from the top", "50/50", "8/20",
                              "adaptive 21/25  non_adaptive 9/25", "adaptive 0/8", "qQuit"}))
      << t.screen();
  const std::string s = t.last_screen();
  // the key bar on the last line
  std::istringstream lines(s);
  std::string line;
  std::string last;
  int n = 0;
  while (std::getline(lines, line)) {
    if (++n == 30) last = line;
  }
  EXPECT_NE(last.find("F1Help"), std::string::npos) << s;
  EXPECT_NE(last.find("qQuit"), std::string::npos) << s;
}

TEST_F(ConsoleTest, TabShiftTabAndHelp) {
  TmuxConsole t(dir_.path(), 100, 30, console());
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  t.keys({"Tab"});
  ASSERT_TRUE(t.wait_for_text("No trial is running")) << t.screen();
  t.keys({"Tab", "Tab"});
  ASSERT_TRUE(t.wait_for_text("of 50 trials of fig5-mini")) << t.screen();
  t.keys({"BTab", "BTab", "BTab"});
  ASSERT_TRUE(t.wait_for_text("Results so far")) << t.screen();
  t.keys({"F1"});
  ASSERT_TRUE(t.wait_for_all({"graspctl console: keys", "run or resume the campaign"}))
      << t.screen();
  t.keys({"x"});  // any key closes the help
  ASSERT_TRUE(t.wait_for([](const std::string& s) {
    return s.find("graspctl console: keys") == std::string::npos;
  })) << t.screen();
  t.keys({"?"});
  ASSERT_TRUE(t.wait_for_text("graspctl console: keys")) << t.screen();
}

// the keys htop and k9s users reach for: j and k move in the lists, F4 filters, F10 quits
TEST_F(ConsoleTest, HtopKeysMoveFilterAndQuit) {
  TmuxConsole t(dir_.path(), 100, 30, console());
  ASSERT_TRUE(t.wait_for_text("side-mini")) << t.screen();
  t.keys({"j", "Enter"});  // the second campaign's map
  ASSERT_TRUE(t.wait_for_text("side-mini: map 1 of 1")) << t.screen();
  t.keys({"1", "k", "Enter"});  // back to the first
  ASSERT_TRUE(t.wait_for_text("fig5-mini: map 1 of 1")) << t.screen();
  t.keys({"1", "F4"});
  ASSERT_TRUE(t.wait_for_text("Filter: _")) << t.screen();
  t.keys({"Escape", "F10"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
}

TEST_F(ConsoleTest, CampaignFilterNarrowsTheList) {
  TmuxConsole t(dir_.path(), 100, 30, console());
  ASSERT_TRUE(t.wait_for_text("side-mini")) << t.screen();
  t.type("/side-mini");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"1 of 2 campaigns", "side-mini"}, {"fig5-mini"})) << t.screen();
  // a part of a value is found with ~; a bare part finds nothing
  t.type("/campaign~SIDE");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"1 of 2 campaigns", "side-mini"}, {"fig5-mini"})) << t.screen();
  t.type("/side");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("No campaign matches the filter 'side'")) << t.screen();
}

TEST_F(ConsoleTest, MapShowsColouredCellsAndOpensTheTrialsOfACell) {
  TmuxConsole t(dir_.path(), 100, 30, console());
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  t.keys({"Enter"});  // the first campaign, fig5-mini, under the cursor
  // both succeed in 9 cells, only adaptive in 12, neither in 4; at 100x30 each cell is 8 columns
  // by 4 rows, and the cursor sits on the centre cell in brackets; counted on a screen with the
  // whole map drawn (its cursor line is the last), so that a half-drawn frame is not counted
  const std::string cursor_line = "cursor x +0 mm, y +0 mm: adaptive 1/1, non-adaptive 1/1";
  ASSERT_TRUE(t.wait_for_all({"map 1 of 1: glue_stick, form 2, top, step 5 mm", cursor_line}))
      << t.screen();
  const std::string plain = t.last_screen();
  EXPECT_EQ(count(plain, "████████"), (9 - 1) * 4) << plain;
  EXPECT_EQ(count(plain, "[██████]"), 4) << plain;
  EXPECT_EQ(count(plain, "AAAAAAAA"), 12 * 4) << plain;
  EXPECT_EQ(count(plain, "········"), 4 * 4) << plain;
  const std::string sgr = t.screen(true);
  // green (32) in front of the blocks, red (31) in front of the A cells: the PNG's colours
  const std::regex green("\x1b\\[[0-9;]*32m[^\x1b]*██");
  const std::regex red("\x1b\\[[0-9;]*31m[^\x1b]*AA");
  EXPECT_TRUE(std::regex_search(sgr, green)) << sgr;
  EXPECT_TRUE(std::regex_search(sgr, red)) << sgr;
  // to x = +10 mm, y = 0: only the adaptive strategy succeeds there
  t.keys({"Right", "Right"});
  ASSERT_TRUE(t.wait_for_text("cursor x +10 mm, y +0 mm: adaptive 1/1, non-adaptive 0/1"))
      << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_all({"2 of 50 trials of fig5-mini", "offset_x_mm=10"})) << t.screen();
}

TEST_F(ConsoleTest, QueryFilterNarrowsTheResults) {
  TmuxConsole t(dir_.path(), 100, 30, console());
  ASSERT_NO_FATAL_FAILURE(open_query_table(t));
  // adaptive fails in 4 cells, non-adaptive in 16
  ASSERT_NO_FATAL_FAILURE(
      filter_query(t, "outcome=failure", "20 of 50 trials of fig5-mini", {"success"}));
  // / starts a new filter; Up recalls the last one, to add to it
  t.type("/");
  t.keys({"Up"});
  t.type(" strategy=non_adaptive");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("16 of 50 trials of fig5-mini")) << t.screen();
  // a column that does not exist is refused, and the filter stays as it was
  t.type("/");
  t.type(" colour=red");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("no column 'colour'")) << t.screen();
  // the count showed behind the prompt too: the prompt gone is what says the Escape was read
  t.keys({"Escape"});
  ASSERT_TRUE(t.wait_for_all({"16 of 50 trials of fig5-mini"}, {"Filter: "})) << t.screen();
  t.keys({"Escape"});  // clears the filter
  ASSERT_TRUE(t.wait_for_text("50 of 50 trials of fig5-mini")) << t.screen();
  // a bare word is a whole value: "adaptive" finds the adaptive trials, not the non_adaptive ones
  ASSERT_NO_FATAL_FAILURE(filter_query(t, "adaptive", "25 of 50 trials of fig5-mini"));
  EXPECT_EQ(t.last_screen().find("non_adaptive"), std::string::npos) << t.last_screen();
}

TEST_F(ConsoleTest, QueryTableExportsAsCsv) {
  TmuxConsole t(dir_.path(), 100, 30, console());
  ASSERT_NO_FATAL_FAILURE(open_query_table(t));
  ASSERT_NO_FATAL_FAILURE(filter_query(t, "strategy=adaptive outcome=failure", "4 of 50 trials"));
  t.type("c");
  // the question gives way to a long path; the name says the campaign and the filter
  ASSERT_TRUE(t.wait_for_text("/fig5-mini-strategy_adaptive-outcome_failure.csv_")) << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Exported 4 trials")) << t.screen();
  const std::string csv = read_file(dir_ / "fig5-mini-strategy_adaptive-outcome_failure.csv");
  EXPECT_EQ(count(csv, "\n"), 5) << csv;
  EXPECT_EQ(csv.rfind("campaign,", 0), 0U) << csv;
  EXPECT_EQ(count(csv, ",failure,"), 4) << csv;
  EXPECT_FALSE(
      std::filesystem::exists(dir_ / "fig5-mini-strategy_adaptive-outcome_failure.csv.tmp"));
}

TEST_F(ConsoleTest, ResizeToASmallerSizeRedrawsWithoutGarbage) {
  TmuxConsole big(dir_.path(), 110, 32, console());
  ASSERT_TRUE(big.wait_for_text("fig5-mini")) << big.screen();
  big.keys({"Enter"});
  ASSERT_TRUE(big.wait_for_text("map 1 of 1")) << big.screen();
  big.resize(72, 20);
  // the same console started at the small size shows exactly what the resized one must
  TempDir other;
  TmuxConsole small(other.path(), 72, 20, console());
  ASSERT_TRUE(small.wait_for_text("fig5-mini")) << small.screen();
  small.keys({"Enter"});
  ASSERT_TRUE(small.wait_for_text("map 1 of 1")) << small.screen();
  // the fresh screen once it has settled: two reads alike with the map's cursor line drawn
  std::string expected;
  ASSERT_TRUE(small.wait_for([&](const std::string& s) {
    const bool settled = s == expected && s.find("cursor x +0 mm") != std::string::npos;
    expected = s;
    return settled;
  })) << small.screen();
  EXPECT_TRUE(big.wait_for([&](const std::string& s) { return s == expected; }))
      << "resized:\n"
      << big.screen() << "\nfresh:\n"
      << expected;
  // too small to draw: says so, and comes back when the terminal grows
  big.resize(40, 8);
  ASSERT_TRUE(big.wait_for_text("terminal too small: 40x8")) << big.screen();
  big.resize(72, 20);
  EXPECT_TRUE(big.wait_for([&](const std::string& s) { return s == expected; })) << big.screen();
}

TEST_F(ConsoleTest, QuitLeavesTheTerminalAsItFoundIt) {
  TmuxConsole t(dir_.path(), 100, 30, wrapped());
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  EXPECT_EQ(t.pane_format("alternate_on"), "1");
  t.keys({"q"});
  ASSERT_NO_FATAL_FAILURE(expect_ended_and_restored(t, "EXIT=0"));
  const std::string log_text = read_file(log());
  EXPECT_NE(log_text.find("console started"), std::string::npos) << log_text;
  EXPECT_NE(log_text.find("console ended"), std::string::npos) << log_text;
}

TEST_F(ConsoleTest, CtrlCEndsTheConsoleCleanly) {
  TmuxConsole t(dir_.path(), 100, 30, wrapped());
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  t.keys({"C-c"});
  // exit 130 as shells report an interrupt, and a line that says so once the screen is back
  ASSERT_NO_FATAL_FAILURE(expect_ended_and_restored(t, "EXIT=130"));
  EXPECT_NE(t.last_screen().find("graspctl: the console ended by signal 2 (Interrupt); nothing "
                                 "was running"),
            std::string::npos)
      << t.last_screen();
  EXPECT_NE(read_file(log()).find("signal 2 received"), std::string::npos) << read_file(log());
}

TEST_F(ConsoleTest, SigtermEndsTheConsoleCleanly) {
  TmuxConsole t(dir_.path(), 100, 30, wrapped());
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  ASSERT_NO_FATAL_FAILURE(signal_console(SIGTERM));
  ASSERT_NO_FATAL_FAILURE(expect_ended_and_restored(t, "EXIT=143"));
  EXPECT_NE(t.last_screen().find("ended by signal 15 (Terminated)"), std::string::npos)
      << t.last_screen();
}

TEST_F(ConsoleTest, CrashRestoresTheTerminalAndStillDiesOfTheSignal) {
  TmuxConsole t(dir_.path(), 100, 30, wrapped());
  ASSERT_TRUE(t.wait_for_text("fig5-mini")) << t.screen();
  ASSERT_NO_FATAL_FAILURE(signal_console(SIGSEGV));
  // sh reports death by signal 11 as 128 + 11
  ASSERT_NO_FATAL_FAILURE(expect_ended_and_restored(t, "EXIT=139"));
}

TEST(ConsoleCli, WithoutATerminalItRefusesWithExitStatus2) {
  TempDir dir;
  const ProcessResult r = run_graspctl({"console", "--db", (dir / "x.db").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("needs a terminal"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.db"));
}

TEST(ConsoleCli, BadPollPeriodIsAUsageError) {
  const ProcessResult r = run_graspctl({"console", "--poll-ms", "1"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--poll-ms"), std::string::npos) << r.err;
}

TEST(ConsoleCli, MissingDatabaseIsShownNotCreated) {
  TempDir dir;
  const std::string cmd = graspctl_command({"console", "--db", (dir / "none.db").string()});
  TmuxConsole t(dir.path(), 100, 30, cmd);
  ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
  EXPECT_FALSE(std::filesystem::exists(dir / "none.db"));
  // the default log file goes beside the database
  EXPECT_TRUE(std::filesystem::exists(dir / "graspctl-console.log"));
}

}  // namespace
}  // namespace graspctl::test

namespace graspctl::test {
namespace {

// two short simulated trials at zero offset, one per strategy
const GlueStickCampaign kTinyCampaign{.name = "tiny",
                                      .label = "two trials from the console",
                                      .strategies = R"(["adaptive", "non_adaptive"])"};

// 400 simulated trials of the tiny campaign's first, at zero offset: more than the machine runs
// while a test presses a few keys, so that the campaign is still running at each of them however
// fast the machine is
const GlueStickCampaign kLongCampaign{
    .name = "long", .label = "a campaign that outlasts its test", .repetitions = 400};

// the console on a database that does not exist yet, the tiny and the long campaign's files
// beside it
class ConsoleRun : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(campaign_file()) << campaign_file_text(kTinyCampaign);
    std::ofstream(long_campaign_file()) << campaign_file_text(kLongCampaign);
  }
  std::filesystem::path campaign_file() const { return dir_ / "tiny.toml"; }
  std::filesystem::path long_campaign_file() const { return dir_ / "long.toml"; }
  std::filesystem::path db() const { return dir_ / "t.db"; }
  std::string console() const {
    return graspctl_command({"console", "--db", db().string(), "--poll-ms", "100"});
  }
  TempDir dir_;
};

TEST_F(ConsoleRun, CampaignStartedFromTheConsoleProgressesAndFillsTheMap) {
  TmuxConsole t(dir_.path(), 110, 32, console());
  ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
  t.keys({"n"});
  ASSERT_TRUE(t.wait_for_text("New campaign from a preset name or a campaign file")) << t.screen();
  t.type(campaign_file().string());
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Run campaign tiny: 2 trials?")) << t.screen();
  t.keys({"r"});
  // the plan is stored and the list shows it, then the trials run and the live pane shows one
  ASSERT_TRUE(t.wait_for_text("two trials from the console")) << t.screen();
  t.keys({"2"});
  ASSERT_TRUE(
      t.wait_for_all({"Trial: glue_stick form 2 top", "grasp 1"}, {}, std::chrono::seconds(60)))
      << t.screen();
  // the run has ended (the title no longer says it runs), so that q quits without asking
  ASSERT_TRUE(t.wait_for_all({"Campaign tiny (finished): 2 of 2 stored"}, {"running tiny"},
                             std::chrono::seconds(120)))
      << t.screen();
  t.keys({"1"});
  ASSERT_TRUE(t.wait_for_text("2/2")) << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(
      t.wait_for_all({"map 1 of 1: glue_stick, form 2, top", "cursor x +0 mm, y +0 mm: adaptive "}))
      << t.screen();
  // the one cell is drawn in a cell colour (green, red, blue or the dim neither)
  const std::regex cell(
      "\x1b\\[[0-9;]*3[1247]m(\x1b\\[[0-9;]*m)*[^\x1b]*(██|▓▓|▒▒|AA|aa|NN|nn|··)");
  const std::string sgr = t.screen(true);
  EXPECT_TRUE(std::regex_search(sgr, cell)) << sgr;
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_end()) << t.screen();
}

// Ctrl-C while a campaign runs: it stops after the trials in progress, and once the screen is
// back the shell sees exit 130 and a line that says what was stored
TEST_F(ConsoleRun, CtrlCDuringARunSaysWhatWasStoredAndExits130) {
  TmuxConsole t(dir_.path(), 200, 32, "trap : INT; " + console() + "; echo EXIT=$?; sleep 600");
  ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
  t.keys({"n"});
  t.type(long_campaign_file().string());
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Run campaign long: ")) << t.screen();
  t.keys({"r"});
  ASSERT_TRUE(t.wait_for_text("running long")) << t.screen();
  t.keys({"C-c"});
  ASSERT_TRUE(t.wait_for_all({"EXIT=130", "ended by signal 2 (Interrupt); campaign long: ",
                              "trials stored; run it again to resume"},
                             {}, std::chrono::seconds(120)))
      << t.screen();
}

// a campaign that another process runs on the same database: the console says who runs it
TEST_F(ConsoleRun, AnotherProcesssRunIsNamed) {
  const std::string runner =
      "timeout 60 " +
      graspctl_command({"campaign", "run", long_campaign_file().string(), "--db", db().string()}) +
      " >/dev/null 2>&1 &";
  TmuxConsole t(dir_.path(), 200, 32, runner + " sleep 2; " + console() + "; sleep 600");
  t.keys({"1"});
  ASSERT_TRUE(t.wait_for_text("long is run by graspctl pid ", std::chrono::seconds(30)))
      << t.screen();
  const std::string screen = t.last_screen();
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(screen, m, std::regex(R"(long is run by graspctl pid ([0-9]+) on host )")))
      << screen;
  kill(static_cast<pid_t>(std::stol(m[1].str())), SIGTERM);
}

TEST_F(ConsoleRun, QuitWhileACampaignRunsAsksFirst) {
  TmuxConsole t(dir_.path(), 110, 32, console());
  ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
  t.keys({"n"});
  ASSERT_TRUE(t.wait_for_text("New campaign from a preset name or a campaign file")) << t.screen();
  // the two trials of the tiny campaign could end between two keys, and q would quit at once
  t.type(long_campaign_file().string());
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Run campaign long: ")) << t.screen();
  t.keys({"r"});
  ASSERT_TRUE(t.wait_for_text("running long")) << t.screen();
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_text("Quit and stop it after the trials in progress? (y/n)"))
      << t.screen();
  t.keys({"n"});
  ASSERT_TRUE(t.wait_for([](const std::string& s) { return s.find("(y/n)") == std::string::npos; }))
      << t.screen();
  EXPECT_EQ(t.pane_format("pane_dead"), "0");
  t.keys({"q"});
  ASSERT_TRUE(t.wait_for_text("(y/n)")) << t.screen();
  t.keys({"y"});
  // it ends once the trials in progress are stored, long before the campaign could have
  ASSERT_TRUE(t.wait_for_end(std::chrono::seconds(120))) << t.screen();
  const ProcessResult list = run_graspctl({"campaign", "list", "--db", db().string()});
  ASSERT_EQ(list.status, 0) << list.err;
  const std::regex done(R"(long +1 +sim +([0-9]+)/400 )");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(list.out, m, done)) << list.out;
  EXPECT_LT(std::stoi(m[1]), 400) << list.out;
}

TEST_F(ConsoleRun, SingleTrialIsSetUpAndWatchedLive) {
  TmuxConsole t(dir_.path(), 110, 32, console());
  ASSERT_TRUE(t.wait_for_text("does not exist yet")) << t.screen();
  t.keys({"2", "t"});
  ASSERT_TRUE(t.wait_for_text("Trial (OBJECT FORM APPROACH")) << t.screen();
  t.keys({"-N", "60", "BSpace"});
  t.type("glue_stick 2 top sideways 0,0 3");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("strategy 'sideways'")) << t.screen();
  t.keys({"-N", "60", "BSpace"});
  t.type("glue_stick 2 top non_adaptive 5,0 3");
  t.keys({"Enter"});
  ASSERT_TRUE(t.wait_for_text("Trial: glue_stick form 2 top non_adaptive (+5, +0) mm seed 3",
                              std::chrono::seconds(30)))
      << t.screen();
  // the live view shows the outcome a moment before the count says the trial is done
  ASSERT_TRUE(
      t.wait_for_all({"outcome: ", "Single trial: 1 of 1 done"}, {}, std::chrono::seconds(60)))
      << t.screen();
  // a single trial is watched, not stored: no database was made for it
  EXPECT_FALSE(std::filesystem::exists(db()));
}

}  // namespace
}  // namespace graspctl::test
