// Grasp quality and the disturbance test through the real graspctl binary on a real database
// file: a campaign with a [disturbance] table stores every trial's epsilon and every success's
// bump result; the summary (text, JSON, CSV), the query, the export and campaign show carry them,
// and export quality draws the plot; a hand's campaign with the table is refused.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// four short trials: x = 0 and 40 mm, both strategies (the non-adaptive one fails at 40 mm),
// each success bumped after the hold
std::string bumped_campaign(const std::string& backend = "") {
  CampaignFile file;
  file.name = "bumped";
  file.backend = backend;
  file.seed = 5;
  file.x_mm = {0.0, 40.0};
  file.step_mm = 40.0;
  file.tables = "[disturbance]\nkind = \"bump\"\n";
  return file.toml();
}

long long count(const std::string& db, const std::string& sql) {
  sqlite3* raw = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(raw, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
  const long long n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  sqlite3_close(raw);
  return n;
}

TEST(QualityCli, ACampaignStoresTheQualityAndTheBumpAndItsSummaryShowsThem) {
  TempDir dir;
  const auto file = dir / "bumped.toml";
  std::ofstream(file) << bumped_campaign();
  const std::string db = (dir / "q.db").string();
  const ProcessResult run = run_graspctl({"campaign", "run", file.string(), "--db", db});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("adaptive 2/2, non_adaptive 1/2"), std::string::npos) << run.out;

  // every trial measured its grasp; every success, and only a success, was bumped
  EXPECT_EQ(count(db,
                  "SELECT count(*) FROM trial_results WHERE grasp_epsilon >= 0 AND "
                  "grasp_contacts >= 0 AND grasp_volume >= 0"),
            4);
  EXPECT_EQ(count(db, "SELECT count(*) FROM trial_results WHERE disturbance = 'bump'"), 4);
  EXPECT_EQ(count(db,
                  "SELECT count(*) FROM trial_results WHERE outcome = 'success' AND "
                  "disturbance_passed IS NOT NULL"),
            3);
  EXPECT_EQ(count(db,
                  "SELECT count(*) FROM trial_results WHERE outcome = 'failure' AND "
                  "disturbance_passed IS NULL"),
            1);
  EXPECT_EQ(count(db, "SELECT count(*) FROM trial_results WHERE pull_plus_x_n IS NOT NULL"), 0);

  const ProcessResult text = run_graspctl({"summary", "--db", db});
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("quality glue_stick, 2 fingers, top (epsilon of the grasps held, "
                          "median (quartiles)): adaptive 0.0"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("n 2), non-adaptive 0.0"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("of 1 pairs, exact sign test p = "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("disturbance glue_stick, 2 fingers, top bump: passed adaptive "),
            std::string::npos)
      << text.out;

  const ProcessResult json = run_graspctl({"summary", "--db", db, "--json"});
  const auto q = nlohmann::json::parse(json.out).at(0)["settings"].at(0)["quality"];
  EXPECT_EQ(q["adaptive"]["epsilon"]["n"], 2) << q.dump(2);
  EXPECT_EQ(q["non_adaptive"]["epsilon"]["n"], 1) << q.dump(2);
  EXPECT_GT(q["adaptive"]["epsilon"]["median"].get<double>(), 0.0);
  EXPECT_EQ(q["adaptive"]["disturbance"]["kind"], "bump");
  EXPECT_EQ(q["adaptive"]["disturbance"]["tested"], 2);
  EXPECT_EQ(q["paired"]["pairs"], 1);
  EXPECT_EQ(q["paired"]["disturbance_pairs"], 1);

  const ProcessResult csv = run_graspctl({"summary", "--db", db, "--csv"});
  EXPECT_NE(csv.out.find(",epsilon_median,epsilon_q1,epsilon_q3,epsilon_n,disturbance,"
                         "disturbance_passed,disturbance_tested,engine,"),
            std::string::npos)
      << csv.out;
  EXPECT_NE(csv.out.find(",2,bump,"), std::string::npos) << csv.out;

  const ProcessResult query = run_graspctl({"query", "--db", db, "outcome=success"});
  EXPECT_NE(query.out.find("grasp_epsilon"), std::string::npos) << query.out;
  EXPECT_NE(query.out.find("disturbance_passed"), std::string::npos) << query.out;
  const auto exported = dir / "rows.csv";
  ASSERT_EQ(run_graspctl(
                {"export", "csv", "--db", db, "--campaign", "bumped", "--out", exported.string()})
                .status,
            0);
  EXPECT_NE(read_file(exported).find(",grasp_epsilon,grasp_volume,grasp_contacts,disturbance,"),
            std::string::npos);

  const ProcessResult show = run_graspctl({"campaign", "show", "bumped", "--db", db});
  EXPECT_NE(show.out.find("disturbance: bump after the hold, 3 weights over 0.02 s"),
            std::string::npos)
      << show.out;

  const auto png = dir / "quality.png";
  const ProcessResult plot = run_graspctl(
      {"export", "quality", "--db", db, "--campaign", "bumped", "--out", png.string()});
  ASSERT_EQ(plot.status, 0) << plot.err;
  EXPECT_NE(plot.out.find("grasps held: adaptive 2, non-adaptive 1"), std::string::npos)
      << plot.out;
  EXPECT_EQ(read_file(png).substr(1, 3), "PNG");
  const ProcessResult absent = run_graspctl({"export", "quality", "--db", db, "--campaign",
                                             "bumped", "--form", "5", "--out", png.string()});
  EXPECT_EQ(absent.status, 2);
  EXPECT_NE(absent.err.find("--form 5: campaign 'bumped' has no such form"), std::string::npos)
      << absent.err;
}

TEST(QualityCli, AHandsCampaignWithADisturbanceIsRefusedBeforeAnythingIsStored) {
  TempDir dir;
  const auto file = dir / "hand.toml";
  std::ofstream(file) << bumped_campaign("emulator");
  const std::string db = (dir / "hand.db").string();
  const ProcessResult run = run_graspctl({"campaign", "run", file.string(), "--db", db});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("disturbance: backend 'emulator' is a hand: the disturbance test is the "
                         "simulation's"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

}  // namespace
}  // namespace graspctl::test
