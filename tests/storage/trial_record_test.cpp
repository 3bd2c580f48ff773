// What the trial database records of a trial that really ran: a simulated trial's tilt when the
// lift began reaches results.grasp_tilt_deg in degrees, as the trial measured it, and a real-hand
// trial (the emulator, where nothing measures the object's pose) stores NULL there.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>
#include <string>
#include <variant>

#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"
#include "trials/backend.hpp"
#include "trials/runner.hpp"

namespace graspctl {
namespace {

using test::TempDir;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// the non-adaptive 2-finger glue stick at 0 and +30 mm: the second catches the stick tipped
test::CampaignFile tilt_plan() {
  test::CampaignFile f;
  f.name = "tilt";
  f.strategies = {"non_adaptive"};
  f.seed = 7;
  f.x_mm = {0.0, 30.0};
  f.step_mm = 30.0;
  return f;
}

// stores a campaign's plan in a new file and returns its id
std::int64_t store_plan(const std::filesystem::path& path, const std::string& toml) {
  const Campaign campaign = Campaign::from_toml(toml, "plan.toml");
  check_campaign(campaign);
  Database db = Database::open(path, Database::Mode::kCreate);
  TrialStore store(db);
  return prepare_campaign(store, campaign, Revision::kResume).info.id;
}

TEST(TrialRecord, ASimulatedTrialsTiltWhenGraspedRoundTrips) {
  TempDir dir;
  const auto path = dir / "sim.db";
  const std::int64_t id = store_plan(path, tilt_plan().toml());
  // the physics' own results, by offset, as the runner got them
  std::mutex m;
  std::map<double, TrialResult> ran;
  const TrialFunction sim = trial_function("sim");
  RunOptions options;
  options.jobs = 1;
  const RunSummary s = run_campaign(
      path, id,
      [&](const TrialSpec& spec) {
        TrialResult r = sim(spec);
        std::lock_guard lock(m);
        ran[spec.offset_x] = r;
        return r;
      },
      options);
  ASSERT_EQ(s.ran, 2);
  ASSERT_EQ(ran.size(), 2u);

  Database db = Database::open(path, Database::Mode::kReadOnly);
  const QueryResult q = run_readonly_sql(
      db,
      "SELECT offset_x_mm, grasp_tilt_deg, final_tilt_deg, outcome, failure_reason FROM "
      "trial_results ORDER BY offset_x_mm");
  ASSERT_EQ(q.rows.size(), 2u);
  std::array<double, 2> stored{};
  for (std::size_t i = 0; i < q.rows.size(); ++i) {
    const auto& row = q.rows[i];
    const double x_mm = std::get<double>(row[0]);
    const TrialResult& r = ran.at(x_mm / 1e3);
    ASSERT_TRUE(std::isfinite(r.metrics.grasp_tilt)) << "the lift began at x = " << x_mm;
    ASSERT_TRUE(std::holds_alternative<double>(row[1])) << "x = " << x_mm;
    const double grasp_deg = std::get<double>(row[1]);
    EXPECT_NEAR(grasp_deg, r.metrics.grasp_tilt * kRadToDeg, 1e-9) << "x = " << x_mm;
    EXPECT_NEAR(std::get<double>(row[2]), r.metrics.final_tilt * kRadToDeg, 1e-9);
    stored[i] = grasp_deg;
    std::printf(
        "non-adaptive 2-finger glue stick at %+.0f mm: %s%s, tilt %.2f deg when grasped, "
        "%.2f deg at the end\n",
        x_mm, std::get<std::string>(row[3]).c_str(),
        std::holds_alternative<std::string>(row[4])
            ? (" (" + std::get<std::string>(row[4]) + ")").c_str()
            : "",
        grasp_deg, std::get<double>(row[2]));
  }
  // the two trials measured different tilts, and each stored its own
  EXPECT_NE(stored[0], stored[1]);

  // and back through the read API
  TrialStore store(db);
  const auto cell = store.trials_of_cell(id, {"glue_stick", 2, "top"}, 30.0, 0.0);
  ASSERT_EQ(cell.size(), 1u);
  ASSERT_TRUE(cell[0].result.has_value());
  EXPECT_DOUBLE_EQ(cell[0].result->grasp_tilt_deg, stored[1]);
}

// an operator who places the object and judges the grasp a success at once
class ImmediateGuide final : public TrialGuide {
 public:
  void place(const TrialSpec& /*spec*/) override {}
  GuideAnswer placed() noexcept override { return GuideAnswer::kGo; }
  void judge(const TrialResult& /*measured*/) override {}
  GuideAnswer verdict(Verdict& out) noexcept override {
    out.outcome = Outcome::kSuccess;
    out.operator_name = "bea";
    return GuideAnswer::kGo;
  }
};

TEST(TrialRecord, ARealHandTrialStoresNullForTheTiltWhenGrasped) {
  TempDir dir;
  const auto path = dir / "hand.db";
  const std::int64_t id = store_plan(path, test::rehearsal_campaign());
  ImmediateGuide guide;
  RealHandSetup setup;
  setup.guide = &guide;
  setup.real_time = false;  // the emulated hand runs as fast as the machine computes it
  const RunSummary s = run_campaign(path, id, trial_function("emulator", setup), RunOptions{});
  ASSERT_EQ(s.ran, 2);
  Database db = Database::open(path, Database::Mode::kReadOnly);
  // stored trials with what the hand measured, and NULL where the object's pose is needed
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trial_results WHERE judged_by = 'bea' AND "
                          "first_contact_finger IS NOT NULL AND grasp_tilt_deg IS NULL AND "
                          "final_tilt_deg IS NULL"),
            2);
  const auto cell = TrialStore(db).trials_of_cell(id, {"glue_stick", 2, "top"}, 10.0, 0.0);
  ASSERT_EQ(cell.size(), 1u);
  ASSERT_TRUE(cell[0].result.has_value());
  EXPECT_TRUE(std::isnan(cell[0].result->grasp_tilt_deg));
}

TEST(TrialRecord, TheRunnerConvertsTheTiltToDegreesAndKeepsNaN) {
  TrialResult r;
  r.outcome = Outcome::kFailure;
  r.failure_reason = "tilted";
  r.metrics.grasp_tilt = std::numbers::pi / 8;
  EXPECT_NEAR(to_stored_result(r, 0.0).grasp_tilt_deg, 22.5, 1e-12);
  r.metrics.grasp_tilt = kNotSeen;  // the lift never began
  EXPECT_TRUE(std::isnan(to_stored_result(r, 0.0).grasp_tilt_deg));
}

}  // namespace
}  // namespace graspctl
