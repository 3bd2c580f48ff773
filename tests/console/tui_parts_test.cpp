// The console's parts without a terminal: filters, list scrolling, bars, map cells, and the whole
// console drawn on an in-memory canvas.
#include <gtest/gtest.h>

#include <clocale>
#include <optional>
#include <random>
#include <thread>

#include "console/tui/app.hpp"
#include "console/tui/canvas.hpp"
#include "console/tui/filter.hpp"
#include "console/tui/line_editor.hpp"
#include "console/tui/list_view.hpp"
#include "console/tui/log.hpp"
#include "console/tui/panes.hpp"
#include "console/tui/run_estimate.hpp"
#include "controller/errors.hpp"
#include "storage/database.hpp"
#include "tests/support/process.hpp"

namespace graspctl::tui {
namespace {

class Utf8 : public ::testing::Environment {
 public:
  void SetUp() override { ASSERT_NE(std::setlocale(LC_ALL, "C.UTF-8"), nullptr); }
};
const auto* const kUtf8 = ::testing::AddGlobalTestEnvironment(new Utf8);

const std::vector<std::string> kColumns{"campaign", "object", "form", "offset_x_mm", "outcome"};

TEST(Filter, ConditionsOnColumnsAllMustHold) {
  const Filter f = Filter::parse("object=glue_stick form=2 outcome!=success", kColumns);
  ASSERT_EQ(f.conditions().size(), 3U);
  EXPECT_TRUE(f.matches({"a", "glue_stick", "2", "10", "failure"}));
  EXPECT_FALSE(f.matches({"a", "glue_stick", "2", "10", "success"}));
  EXPECT_FALSE(f.matches({"a", "glue_stick", "3", "10", "failure"}));
  EXPECT_FALSE(f.matches({"a", "spray_bottle", "2", "10", "failure"}));
}

TEST(Filter, NumbersCompareAsNumbers) {
  EXPECT_TRUE(Filter::parse("offset_x_mm=10", kColumns).matches({"", "", "", "10.0", ""}));
  EXPECT_TRUE(Filter::parse("offset_x_mm>=-5", kColumns).matches({"", "", "", "-5", ""}));
  EXPECT_FALSE(Filter::parse("offset_x_mm<-5", kColumns).matches({"", "", "", "-5", ""}));
  EXPECT_TRUE(Filter::parse("offset_x_mm<=+20", kColumns).matches({"", "", "", "15", ""}));
  // an empty (NULL) cell never satisfies an order comparison
  EXPECT_FALSE(Filter::parse("offset_x_mm>0", kColumns).matches({"", "", "", "", ""}));
}

TEST(Filter, ContainsAndBareWords) {
  EXPECT_TRUE(Filter::parse("object~GLUE", kColumns).matches({"", "glue_stick", "", "", ""}));
  EXPECT_FALSE(Filter::parse("object~bottle", kColumns).matches({"", "glue_stick", "", "", ""}));
  // a bare word is a whole value of some column, ignoring case, numbers as numbers
  EXPECT_TRUE(Filter::parse("SLID_OUT", kColumns).matches({"x", "y", "2", "0", "slid_out"}));
  EXPECT_FALSE(Filter::parse("slid", kColumns).matches({"x", "y", "2", "0", "slid_out"}));
  EXPECT_FALSE(Filter::parse("tipped", kColumns).matches({"x", "y", "2", "0", "slid_out"}));
  EXPECT_TRUE(Filter::parse("2.0", kColumns).matches({"x", "y", "2", "0", "slid_out"}));
  EXPECT_TRUE(Filter::parse("adaptive", kColumns).matches({"adaptive", "", "", "", ""}));
  EXPECT_FALSE(Filter::parse("adaptive", kColumns).matches({"non_adaptive", "", "", "", ""}));
  EXPECT_TRUE(Filter::parse("   ", kColumns).empty());
}

// the estimate before a run: each trial at the mean pace of its form and engine, shared by the
// workers; a form or engine with no stored trial gives no estimate and says which
TEST(RunEstimate, EachTrialAtThePaceOfItsFormAndEngine) {
  std::vector<PlannedTrial> trials(30);
  for (std::size_t i = 0; i < trials.size(); ++i)
    trials[i].form = i < 20 ? 2 : 5;
  const std::vector<TrialPace> paces{
      {2, "ode", 0.25, 100}, {5, "ode", 0.8, 40}, {5, "mujoco", 2.0, 3}};
  const RunEstimate e = estimate_run(trials, paces, 2);
  ASSERT_TRUE(e.seconds.has_value());
  EXPECT_DOUBLE_EQ(*e.seconds, (20 * 0.25 + 10 * 0.8) / 2);
  EXPECT_NE(e.basis.find("from 140 stored trials"), std::string::npos) << e.basis;
  trials[0].engine = "mujoco";
  trials[1].form = 3;
  const RunEstimate none = estimate_run(trials, paces, 2);
  EXPECT_FALSE(none.seconds.has_value());
  EXPECT_NE(none.basis.find("no stored trial of a 2-finger grasp on mujoco"), std::string::npos)
      << none.basis;
  trials[0].engine = "ode";
  EXPECT_NE(estimate_run(trials, paces, 2).basis.find("no stored trial of a 3-finger grasp on ode"),
            std::string::npos);
  EXPECT_EQ(format_duration(40.4), "40 s");
  EXPECT_EQ(format_duration(250), "4 min 10 s");
  EXPECT_EQ(format_duration(6660), "1 h 51 min");
}

TEST(Filter, MalformedConditionsAreRefusedByName) {
  try {
    Filter::parse("form=2 colour=red", kColumns);
    FAIL() << "an unknown column was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'colour'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Filter::parse("=2", kColumns), ConfigError);
  EXPECT_THROW(Filter::parse("form>two", kColumns), ConfigError);
}

TEST(ListCursor, StaysInRangeAndVisibleForRandomKeys) {
  std::mt19937 rng(20261213);
  const std::vector<Key> keys{Key::of(Key::Kind::kUp),     Key::of(Key::Kind::kDown),
                              Key::of(Key::Kind::kPageUp), Key::of(Key::Kind::kPageDown),
                              Key::of(Key::Kind::kHome),   Key::of(Key::Kind::kEnd)};
  for (int trial = 0; trial < 2000; ++trial) {
    ListCursor c;
    c.set_count(std::uniform_int_distribution<int>(0, 200)(rng));
    c.set_page(std::uniform_int_distribution<int>(1, 40)(rng));
    for (int i = 0; i < 50; ++i) {
      if (i % 17 == 0) c.set_count(std::uniform_int_distribution<int>(0, 200)(rng));
      if (i % 23 == 0) c.set_page(std::uniform_int_distribution<int>(1, 40)(rng));
      ASSERT_TRUE(c.handle(keys[rng() % keys.size()]));
      if (c.empty()) {
        ASSERT_EQ(c.selected(), 0);
        continue;
      }
      ASSERT_GE(c.selected(), 0);
      ASSERT_LT(c.selected(), c.count());
      ASSERT_GE(c.selected(), c.top());
      ASSERT_LT(c.selected(), c.top() + c.page());
      // the window is as full as the list allows
      ASSERT_LE(c.top(), std::max(0, c.count() - c.page()));
    }
  }
}

TEST(ListCursor, KeysMoveAsOperatorsExpect) {
  ListCursor c;
  c.set_count(100);
  c.set_page(10);
  c.handle(Key::of(Key::Kind::kPageDown));
  EXPECT_EQ(c.selected(), 10);
  c.handle(Key::of(Key::Kind::kEnd));
  EXPECT_EQ(c.selected(), 99);
  EXPECT_EQ(c.top(), 90);
  c.handle(Key::of(Key::Kind::kUp));
  EXPECT_EQ(c.selected(), 98);
  c.handle(Key::of(Key::Kind::kHome));
  EXPECT_EQ(c.selected(), 0);
  EXPECT_EQ(c.top(), 0);
  EXPECT_FALSE(c.handle(Key::character(U'x')));
}

TEST(Bar, FillsTheWidthInEighths) {
  EXPECT_EQ(bar(0.0, 4), "    ");
  EXPECT_EQ(bar(1.0, 4), "████");
  EXPECT_EQ(bar(2.0, 4), "████");
  EXPECT_EQ(bar(-1.0, 4), "    ");
  EXPECT_EQ(bar(0.5, 4), "██  ");
  EXPECT_EQ(bar(1.0 / 16.0, 2), "▏ ");
  EXPECT_EQ(bar(std::nan(""), 3), "   ");
  for (int w = 1; w < 30; ++w)
    EXPECT_EQ(display_width(bar(0.37, w)), w);
}

TEST(MapCells, ClassesFollowTheHalfSuccessRule) {
  EXPECT_EQ(classify(MapCell{0, 0, 0, 0, 0, 0}), CellClass::kNotRun);
  EXPECT_EQ(classify(MapCell{0, 0, 10, 10, 5, 10}), CellClass::kBoth);
  EXPECT_EQ(classify(MapCell{0, 0, 9, 10, 4, 10}), CellClass::kAdaptiveOnly);
  EXPECT_EQ(classify(MapCell{0, 0, 4, 10, 9, 10}), CellClass::kNonAdaptiveOnly);
  EXPECT_EQ(classify(MapCell{0, 0, 4, 10, 0, 10}), CellClass::kNeither);
  EXPECT_EQ(classify(MapCell{0, 0, 1, 1, 0, 0}), CellClass::kAdaptiveOnly);
  // the class by shape, the rate by density (both) or case (one strategy only)
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 10, 10, 9, 10}), "█");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 8, 10, 7, 10}), "▓");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 5, 10, 6, 10}), "▒");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 8, 10, 0, 10}), "A");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 5, 10, 0, 10}), "a");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 0, 10, 9, 10}), "N");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 0, 10, 0, 10}), "·");
  EXPECT_EQ(cell_glyph(MapCell{0, 0, 0, 0, 0, 0}), " ");
}

TEST(TextCanvas, ClipsAtTheEdgesByDisplayColumns) {
  TextCanvas c(2, 6);
  EXPECT_EQ(c.put(0, 3, "abcdef", kPlain), 6);
  EXPECT_EQ(c.line(0), "   abc");
  c.put(1, -2, "xy█z", kBold);
  EXPECT_EQ(c.line(1), "█z");
  EXPECT_EQ(c.style_at(1, 0), kBold);
  EXPECT_EQ(c.put(5, 0, "gone", kPlain), 0);
  EXPECT_EQ(fit("héllo", 3), "hé…");  // a cut says so
  EXPECT_EQ(fit("héllo", 5), "héllo");
  EXPECT_EQ(fit("ab", 4), "ab  ");
}

// a database in memory, for the console drawn on a TextCanvas
class FakeSource final : public DataSource {
 public:
  std::vector<CampaignInfo> campaigns() override {
    return {CampaignInfo{"alpha", "first", "sim", 3, 10, {{"adaptive", 2, 3}}, {}},
            CampaignInfo{"beta", "second", "can:can0", 0, 4, {}, {}}};
  }
  std::vector<SuccessMap> maps(const std::string&) override {
    return {SuccessMap{"glue_stick", 2, "top", 5.0, {MapCell{0, 0, 1, 1, 1, 1}}}};
  }
  Table trials(const std::string& campaign) override {
    return Table{{"campaign", "outcome"}, {{campaign, "success"}, {campaign, "failure"}}};
  }
};

// curses owns the screen: a connection that cannot close reports to the console's log, and
// only while the console runs
TEST(Log, ClosesThatFailGoToTheLogWhileTheConsoleRuns) {
  test::TempDir dir;
  const auto read_log = [&] { return test::read_file(dir / "console.log"); };
  const auto leak_a_statement = [&] {
    std::optional<Database> db = Database::open(dir / "t.db", Database::Mode::kCreate);
    Statement left = db->prepare("SELECT 42");
    EXPECT_TRUE(left.step());
    db.reset();  // closes with a statement still open: reported
  };
  int reported_elsewhere = 0;
  static int* counter = nullptr;
  counter = &reported_elsewhere;
  const CloseReport before = set_close_report([](const char*) { ++*counter; });
  {
    Log log(dir / "console.log");
    const CloseReportsToLog to_log(log);
    leak_a_statement();
  }
  const std::string text = read_log();
  EXPECT_NE(text.find("storage: "), std::string::npos) << text;
  EXPECT_NE(text.find("statement still open: SELECT 42"), std::string::npos) << text;
  EXPECT_EQ(reported_elsewhere, 0);
  // afterwards the previous receiver has them again
  leak_a_statement();
  EXPECT_EQ(reported_elsewhere, 2);
  EXPECT_EQ(read_log(), text);
  set_close_report(before);
}

TEST(LineEditor, EditsLikeAShellRecallsAndCompletes) {
  LineEditor e;
  e.start("outcome=failure", {"old one", "older"}, {"demo", "demo-long", "paper-fig5"});
  e.handle(Key::of(Key::Kind::kCtrlW));
  EXPECT_EQ(e.text(), "");
  for (char32_t c : std::u32string(U"a b  c"))
    e.handle(Key::character(c));
  e.handle(Key::of(Key::Kind::kCtrlW));
  EXPECT_EQ(e.text(), "a b  ");
  e.handle(Key::of(Key::Kind::kCtrlU));
  EXPECT_EQ(e.text(), "");
  // Up: the latest entry first; Down back to what was being typed
  e.handle(Key::character(U'd'));
  e.handle(Key::of(Key::Kind::kUp));
  EXPECT_EQ(e.text(), "older");
  e.handle(Key::of(Key::Kind::kUp));
  EXPECT_EQ(e.text(), "old one");
  e.handle(Key::of(Key::Kind::kUp));
  EXPECT_EQ(e.text(), "old one");
  e.handle(Key::of(Key::Kind::kDown));
  e.handle(Key::of(Key::Kind::kDown));
  EXPECT_EQ(e.text(), "d");
  // Tab: as far as every match agrees
  e.handle(Key::of(Key::Kind::kTab));
  EXPECT_EQ(e.text(), "demo");
  EXPECT_EQ(e.matches(), (std::vector<std::string>{"demo", "demo-long"}));
  e.handle(Key::character(U'-'));
  e.handle(Key::of(Key::Kind::kTab));
  EXPECT_EQ(e.text(), "demo-long");
  // a multi-byte character goes with one Backspace
  e.handle(Key::character(U'é'));
  e.handle(Key::of(Key::Kind::kBackspace));
  EXPECT_EQ(e.text(), "demo-long");
  EXPECT_FALSE(e.handle(Key::of(Key::Kind::kEnter)));
}

TEST(TextCanvas, WrapsWordsIntoLinesOfAWidth) {
  EXPECT_EQ(wrap_text("a bb  ccc dddd", 6), (std::vector<std::string>{"a bb", "ccc", "dddd"}));
  EXPECT_EQ(wrap_text("abcdefgh", 4), (std::vector<std::string>{"abc…"}));
  EXPECT_TRUE(wrap_text("   ", 4).empty());
}

TEST(PromptHistory, KeepsEachEntryOnceLatestLast) {
  PromptHistory h;
  h.add("filter", "a");
  h.add("filter", "b");
  h.add("filter", "a");
  h.add("filter", "");
  h.add("trial", "x");
  EXPECT_EQ(h.of("filter"), (std::vector<std::string>{"b", "a"}));
  EXPECT_TRUE(h.of("none").empty());
}

TEST(QueryTable, KeyColumnsFirstEllipsisAndSort) {
  const std::vector<std::string> cols{"campaign", "trial_id", "outcome", "object", "note", "form"};
  EXPECT_EQ(triage_order(cols), (std::vector<std::size_t>{3, 5, 2, 0, 1, 4}));
  EXPECT_EQ(fit("approach_displacement_mm", 8), "approac…");
  EXPECT_EQ(fit("abc", 5), "abc  ");
  EXPECT_EQ(fit("abc", 3), "abc");
  EXPECT_EQ(fit("abcd", 1), "a");  // no room for more than the cut
  const std::vector<std::vector<std::string>> table{{"10"}, {""}, {"-5"}, {"abc"}, {"2.5"}};
  std::vector<const std::vector<std::string>*> rows;
  for (const auto& r : table)
    rows.push_back(&r);
  const auto first_cells = [&] {
    std::vector<std::string> out;
    for (const auto* r : rows)
      out.push_back((*r)[0]);
    return out;
  };
  sort_rows(rows, 0, false);
  EXPECT_EQ(first_cells(), (std::vector<std::string>{"-5", "2.5", "10", "abc", ""}));
  sort_rows(rows, 0, true);
  EXPECT_EQ(first_cells(), (std::vector<std::string>{"10", "2.5", "-5", "abc", ""}));
}

TEST(App, DrawsPanesAndHandlesTheGlobalKeys) {
  test::TempDir dir;
  Log log(dir / "console.log");
  AppConfig config;
  config.db_label = "fake.db";
  config.data = [] { return std::make_unique<FakeSource>(); };
  config.poll = std::chrono::milliseconds(20);
  App app(std::move(config), log);
  TextCanvas c(24, 90);
  // the first read comes from the worker thread; wait for it with a deadline
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!app.db().campaigns.get()->loaded && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  app.draw(c);
  EXPECT_NE(c.text().find("alpha"), std::string::npos) << c.text();
  EXPECT_NE(c.text().find("can:can0"), std::string::npos) << c.text();
  EXPECT_NE(c.line(23).find("F1Help"), std::string::npos) << c.text();
  app.handle(Key::of(Key::Kind::kTab));
  EXPECT_EQ(app.current(), App::kLive);
  app.handle(Key::of(Key::Kind::kBackTab));
  app.handle(Key::of(Key::Kind::kBackTab));
  EXPECT_EQ(app.current(), App::kQuery);
  app.handle(Key::of(Key::Kind::kF1));
  app.draw(c);
  EXPECT_NE(c.text().find("graspctl console: keys"), std::string::npos) << c.text();
  app.handle(Key::character(U'x'));
  // without a runner, r says so instead of starting anything
  app.handle(Key::character(U'1'));
  app.handle(Key::character(U'r'));
  app.draw(c);
  EXPECT_NE(c.text().find("without a campaign runner"), std::string::npos) << c.text();
  EXPECT_FALSE(app.runner().running());
  // too small a screen says so
  TextCanvas tiny(5, 30);
  app.draw(tiny);
  EXPECT_NE(tiny.text().find("too small"), std::string::npos) << tiny.text();
  // and takes no key while it is: nothing acts unseen
  app.handle(Key::character(U'3'));
  app.handle(Key::character(U'q'));
  EXPECT_FALSE(app.done());
  EXPECT_EQ(app.current(), App::kCampaigns);
  app.draw(c);
  app.handle(Key::character(U'q'));
  EXPECT_TRUE(app.done());
}

}  // namespace
}  // namespace graspctl::tui

namespace graspctl::tui {
namespace {

TEST(App, MessagesThatAreNoErrorsExpireErrorsStay) {
  test::TempDir dir;
  Log log(dir / "console.log");
  AppConfig config;
  config.db_label = "fake.db";
  config.data = [] { return std::make_unique<FakeSource>(); };
  config.message_life = std::chrono::milliseconds(1);
  App app(std::move(config), log);
  TextCanvas c(24, 90);
  app.message("a passing remark");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  app.draw(c);
  EXPECT_EQ(c.text().find("a passing remark"), std::string::npos) << c.text();
  app.message("something went wrong", true);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  app.draw(c);
  EXPECT_NE(c.line(22).find("something went wrong"), std::string::npos) << c.text();
  // Esc clears it
  app.handle(Key::of(Key::Kind::kEscape));
  app.draw(c);
  EXPECT_EQ(c.text().find("something went wrong"), std::string::npos) << c.text();
}

}  // namespace
}  // namespace graspctl::tui
