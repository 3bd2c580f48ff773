// The MuJoCo engine through the real graspctl binary: one trial on MuJoCo succeeds at zero offset
// with both strategies and replays to the last digit, and a small campaign on both engines runs
// every trial on each (in two threads), stores the engine and summarises how often they agree.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// the rows of a query as text, one line per row, columns joined by '|'
std::string rows(const std::string& db, const std::string& sql) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
  std::string out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const auto* text = sqlite3_column_text(s, i);
      out += (i > 0 ? "|" : "") +
             std::string(text != nullptr ? reinterpret_cast<const char*>(text) : "NULL");
    }
    out += "\n";
  }
  sqlite3_finalize(s);
  sqlite3_close(raw);
  return out;
}

TEST(MujocoCli, ZeroOffsetTopGraspSucceedsWithBothStrategies) {
  for (const char* strategy : {"adaptive", "non-adaptive"}) {
    const ProcessResult r =
        run_graspctl({"trial", "--json", "--engine", "mujoco", "--object", "glue_stick", "--form",
                      "2", "--strategy", strategy, "--offset", "0,0", "--seed", "3"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["engine"], "mujoco");
    EXPECT_EQ(j["outcome"], "success") << strategy << ": " << j.dump();
    EXPECT_GT(j["metrics"]["lift_height_mm"].get<double>(), 80.0) << j.dump();
    EXPECT_GE(j["metrics"]["grasp_contacts"].get<int>(), 2) << j.dump();
  }
}

TEST(MujocoCli, SameTrialTwiceGivesIdenticalJson) {
  const std::vector<std::string> args = {"trial",  "--json", "--engine",   "mujoco",
                                         "--form", "3",      "--offset",   "10,-5",
                                         "--seed", "7",      "--strategy", "non-adaptive"};
  const ProcessResult a = run_graspctl(args);
  const ProcessResult b = run_graspctl(args);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out.find("\"engine\": \"mujoco\""), std::string::npos) << a.out;
}

// x = 0 and 10 mm, both strategies, both engines: eight trials
std::string two_engine_campaign() {
  CampaignFile file;
  file.name = "twin";
  file.seed = 11;
  file.x_mm = {0.0, 10.0};
  file.step_mm = 10.0;
  return "engines = [\"ode\", \"mujoco\"]\n" + file.toml();
}

TEST(MujocoCli, ACampaignOnBothEnginesStoresThemAndSummarisesTheAgreement) {
  TempDir dir;
  const auto file = dir / "twin.toml";
  std::ofstream(file) << two_engine_campaign();
  const std::string two = (dir / "two.db").string();
  const std::string one = (dir / "one.db").string();
  const ProcessResult run =
      run_graspctl({"campaign", "run", file.string(), "--db", two, "--jobs", "2"});
  ASSERT_EQ(run.status, 0) << run.err;
  ASSERT_EQ(run_graspctl({"campaign", "run", file.string(), "--db", one, "--jobs", "1"}).status, 0);
  // each engine's four trials, stored with it; the same answers in one thread and in two
  const std::string sql =
      "SELECT engine, strategy, offset_x_mm, seed, outcome, failure_reason, lift_height_mm, "
      "grasp_epsilon FROM trial_results ORDER BY engine, strategy, offset_x_mm";
  const std::string stored = rows(two, sql);
  EXPECT_EQ(stored, rows(one, sql));
  EXPECT_EQ(rows(two, "SELECT engine, count(*) FROM trial_results GROUP BY engine ORDER BY 1"),
            "mujoco|4\node|4\n");
  // the pairs across the engines share their seeds
  EXPECT_EQ(rows(two,
                 "SELECT count(*) FROM trial_results a JOIN trial_results b ON a.seed = b.seed "
                 "AND a.strategy = b.strategy AND a.engine = 'ode' AND b.engine = 'mujoco'"),
            "4\n");

  const ProcessResult text = run_graspctl({"summary", "--db", two});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("engines: ode vs mujoco on 4 pairs: agree"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("glue_stick, 2 fingers, top on mujoco"), std::string::npos) << text.out;
  const ProcessResult json = run_graspctl({"summary", "--db", two, "--json"});
  ASSERT_EQ(json.status, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  ASSERT_TRUE(j[0]["engines"].is_object()) << json.out;
  const auto& e = j[0]["engines"];
  EXPECT_EQ(e["pairs"].get<int>(), 4);
  EXPECT_EQ(e["both"].get<int>() + e["ode_only"].get<int>() + e["mujoco_only"].get<int>() +
                e["neither"].get<int>(),
            4);
  const ProcessResult show = run_graspctl({"campaign", "show", "twin", "--db", two});
  ASSERT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("  engines:     ode, mujoco\n"), std::string::npos) << show.out;
  // the disagreement map of the adaptive strategy
  const auto png = dir / "engines.png";
  const ProcessResult map = run_graspctl({"export", "engines", "--db", two, "--campaign", "twin",
                                          "--strategy", "adaptive", "--out", png.string()});
  ASSERT_EQ(map.status, 0) << map.err;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

}  // namespace
}  // namespace graspctl::test
