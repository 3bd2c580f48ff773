// The campaign runner with deterministic trial functions: every trial stored exactly once, on one
// or two workers; a stop flag ends the run after the trials in progress and a second run resumes;
// a failing trial function stops the run; a changed plan needs a new revision.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "controller/errors.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"
#include "trials/runner.hpp"

namespace graspctl {
namespace {

using test::TempDir;

test::CampaignFile unit_plan() {
  test::CampaignFile f;
  f.name = "unit";
  f.forms = {2, 3};
  f.repetitions = 2;
  f.seed = 9;
  f.x_mm = {-20.0, 20.0};
  f.y_mm = {0.0, 10.0};
  f.tables = "[controller]\ngrasp_stiffness = 250.0\n";
  return f;
}

// a deterministic stand-in for the physics: the adaptive grasp tolerates 15 mm, the other 5 mm
TrialResult rule(const TrialSpec& spec) {
  TrialResult r;
  r.spec = spec;
  const double tolerated = spec.strategy == Strategy::kAdaptive ? 0.015 : 0.005;
  const bool ok = std::hypot(spec.offset_x, spec.offset_y) <= tolerated + 1e-12;
  r.outcome = ok ? Outcome::kSuccess : Outcome::kFailure;
  r.failure_reason = ok ? "" : "tipped";
  r.metrics.approach_displacement = std::abs(spec.offset_x) / 2;  // [m]
  r.metrics.approach_tilt = 0.1;                                  // [rad]
  r.metrics.lift_height = ok ? 0.1 : 0.0;
  r.metrics.first_contact_finger = 0;
  r.metrics.contact_time[0] = 0.25;
  return r;
}

struct Fixture {
  TempDir dir;
  std::filesystem::path path = dir / "runner.db";
  Campaign campaign = Campaign::from_toml(unit_plan().toml(), "unit.toml");
  CampaignInfo info;
  Fixture() {
    Database db = Database::open(path, Database::Mode::kCreate);
    TrialStore store(db);
    info = prepare_campaign(store, campaign, Revision::kResume).info;
  }
  std::int64_t scalar(const std::string& sql) {
    Database db = Database::open(path, Database::Mode::kReadOnly);
    return db.scalar_int(sql).value_or(-1);
  }
};

TEST(Runner, StoresEveryTrialOnceWithConvertedUnits) {
  for (int jobs : {1, 2}) {
    Fixture f;
    std::mutex m;
    std::vector<TrialSpec> seen;
    int calls = 0;
    int last_done = 0;
    RunOptions options;
    options.jobs = jobs;
    options.on_progress = [&](const RunProgress& p) {
      EXPECT_GT(p.done, last_done);
      last_done = p.done;
      ++calls;
    };
    const RunSummary s = run_campaign(
        f.path, f.info.id,
        [&](const TrialSpec& spec) {
          std::lock_guard lock(m);
          seen.push_back(spec);
          return rule(spec);
        },
        options);
    const int planned = static_cast<int>(f.campaign.trial_count());
    EXPECT_EQ(s.planned, planned);
    EXPECT_EQ(s.ran, planned);
    EXPECT_EQ(s.remaining, 0);
    EXPECT_FALSE(s.stopped);
    EXPECT_EQ(calls, planned);
    EXPECT_EQ(f.scalar("SELECT count(*) FROM results"), planned);
    EXPECT_EQ(f.scalar("SELECT count(DISTINCT trial_id) FROM results"), planned);
    // units: offsets reach the trial in metres, metrics reach the database in mm and degrees
    for (const TrialSpec& spec : seen) {
      EXPECT_LE(std::abs(spec.offset_x), 0.02 + 1e-12);
      ASSERT_EQ(spec.params.size(), 1u);
      EXPECT_EQ(spec.params[0].first, "grasp_stiffness");
      EXPECT_DOUBLE_EQ(spec.params[0].second, 250.0);
    }
    EXPECT_EQ(f.scalar("SELECT count(*) FROM trial_results WHERE offset_x_mm = 20 AND "
                       "abs(approach_displacement_mm - 10) < 1e-9 AND abs(approach_tilt_deg - "
                       "5.729577951308232) < 1e-9"),
              2 * 2 * 2 * 2);
    // the outcomes are the rule's: adaptive within 15 mm, non-adaptive within 5 mm
    EXPECT_EQ(f.scalar("SELECT count(*) FROM trial_results WHERE outcome = 'success' AND "
                       "strategy = 'adaptive'"),
              3 * 2 * 2 + 3 * 2 * 2);  // within 15 mm: x in -10, 0, 10 on both rows
    EXPECT_EQ(f.scalar("SELECT count(*) FROM trial_results WHERE outcome = 'success' AND "
                       "strategy = 'non_adaptive'"),
              1 * 2 * 2);
    EXPECT_EQ(f.scalar("SELECT count(*) FROM trial_results WHERE failure_reason = 'tipped'"),
              planned - 24 - 4);
  }
}

TEST(Runner, StopFlagEndsTheRunAndASecondRunResumes) {
  Fixture f;
  std::atomic<bool> stop{false};
  std::atomic<int> started{0};
  RunOptions options;
  options.jobs = 2;
  options.stop = &stop;
  const RunSummary first = run_campaign(
      f.path, f.info.id,
      [&](const TrialSpec& spec) {
        if (++started == 7) stop = true;
        return rule(spec);
      },
      options);
  EXPECT_TRUE(first.stopped);
  // the trials in progress when the flag went up still finish and are stored
  EXPECT_GE(first.ran, 7);
  EXPECT_LE(first.ran, 8);
  EXPECT_EQ(f.scalar("SELECT count(*) FROM results"), first.ran);

  std::set<std::int64_t> seeds_second;
  std::mutex m;
  const RunSummary second = run_campaign(
      f.path, f.info.id,
      [&](const TrialSpec& spec) {
        std::lock_guard lock(m);
        seeds_second.insert(static_cast<std::int64_t>(spec.seed));
        return rule(spec);
      },
      RunOptions{.jobs = 2, .stop = nullptr, .on_progress = {}, .on_notice = {}});
  EXPECT_EQ(second.ran + first.ran, static_cast<int>(f.campaign.trial_count()));
  EXPECT_EQ(second.remaining, 0);
  EXPECT_EQ(f.scalar("SELECT count(*) FROM results"), f.campaign.trial_count());
  // a third run has nothing to do
  int calls = 0;
  const RunSummary third = run_campaign(f.path, f.info.id,
                                        [&](const TrialSpec& spec) {
                                          ++calls;
                                          return rule(spec);
                                        },
                                        {});
  EXPECT_EQ(third.ran, 0);
  EXPECT_EQ(calls, 0);
}

TEST(Runner, AFailingTrialFunctionStopsTheRun) {
  Fixture f;
  std::atomic<int> n{0};
  EXPECT_THROW(run_campaign(
                   f.path, f.info.id,
                   [&](const TrialSpec& spec) {
                     if (++n == 4) throw ConfigError("no object called 'glue_stick'");
                     return rule(spec);
                   },
                   RunOptions{.jobs = 1, .stop = nullptr, .on_progress = {}, .on_notice = {}}),
               ConfigError);
  EXPECT_EQ(f.scalar("SELECT count(*) FROM results"), 3);
  EXPECT_THROW(run_campaign(f.dir / "missing.db", f.info.id, rule, {}), StorageError);
  EXPECT_FALSE(std::filesystem::exists(f.dir / "missing.db"));
}

TEST(Runner, ChangedPlanNeedsANewRevision) {
  Fixture f;
  Database db = Database::open(f.path, Database::Mode::kReadWrite);
  TrialStore store(db);
  const PreparedCampaign again = prepare_campaign(store, f.campaign, Revision::kResume);
  EXPECT_FALSE(again.created);
  EXPECT_EQ(again.info.id, f.info.id);

  test::CampaignFile changed = unit_plan();
  changed.repetitions = 3;
  const Campaign other = Campaign::from_toml(changed.toml(), "unit.toml");
  try {
    prepare_campaign(store, other, Revision::kResume);
    ADD_FAILURE() << "a changed plan was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--new-revision"), std::string::npos) << e.what();
  }
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM campaigns"), 1);
  const PreparedCampaign rev2 = prepare_campaign(store, other, Revision::kNewIfChanged);
  EXPECT_TRUE(rev2.created);
  EXPECT_EQ(rev2.info.revision, 2);
  EXPECT_EQ(store.planned_trials(rev2.info.id, true).size(), other.trial_count());
  // the name now means revision 2, whose plan is the changed one
  EXPECT_FALSE(prepare_campaign(store, other, Revision::kResume).created);
  EXPECT_THROW(prepare_campaign(store, f.campaign, Revision::kResume), ConfigError);
  // the same plan again as a new revision: refused on --new-revision (it would only rerun
  // everything), stored when a rerun is asked for
  try {
    prepare_campaign(store, other, Revision::kNewIfChanged);
    ADD_FAILURE() << "an unchanged plan was stored again";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("revision 2 is stored with this same plan"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(prepare_campaign(store, other, Revision::kNew).info.revision, 3);
}

// a sweep's values reach each trial on top of the campaign's [controller] overrides, and a
// changed sweep is a changed plan
TEST(Runner, EachTrialGetsItsSweptValuesOnTopOfTheControllerOverrides) {
  TempDir dir;
  const auto path = dir / "sweep.db";
  test::CampaignFile file = unit_plan();
  file.tables += "[sweep]\nphysics.table_friction = [0.3, 0.8]\ncontroller.squeeze = [0.02]\n";
  const Campaign campaign = Campaign::from_toml(file.toml(), "sweep.toml");
  CampaignInfo info;
  {
    Database db = Database::open(path, Database::Mode::kCreate);
    TrialStore store(db);
    info = prepare_campaign(store, campaign, Revision::kResume).info;
    test::CampaignFile changed = file;
    changed.tables.replace(changed.tables.find("[0.3, 0.8]"), 10, "[0.3, 0.9]");
    EXPECT_THROW(prepare_campaign(store, Campaign::from_toml(changed.toml(), "sweep.toml"),
                                  Revision::kResume),
                 ConfigError);
  }
  std::mutex m;
  std::map<double, int> by_friction;
  const RunSummary s = run_campaign(
      path, info.id,
      [&](const TrialSpec& spec) {
        std::lock_guard lock(m);
        EXPECT_EQ(spec.params.size(), 3u);
        if (spec.params.size() == 3u) {
          EXPECT_EQ(spec.params[0], (std::pair<std::string, double>{"grasp_stiffness", 250.0}));
          EXPECT_EQ(spec.params[1], (std::pair<std::string, double>{"controller.squeeze", 0.02}));
          EXPECT_EQ(spec.params[2].first, "physics.table_friction");
          ++by_friction[spec.params[2].second];
        }
        return rule(spec);
      },
      RunOptions{.jobs = 2, .stop = nullptr, .on_progress = {}, .on_notice = {}});
  EXPECT_EQ(s.ran, static_cast<int>(campaign.trial_count()));
  EXPECT_EQ(by_friction, (std::map<double, int>{{0.3, s.ran / 2}, {0.8, s.ran / 2}}));
  Database db = Database::open(path, Database::Mode::kReadOnly);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trial_results WHERE params = "
                          "'{\"controller.squeeze\":0.02,\"physics.table_friction\":0.8}'"),
            s.ran / 2);
}

}  // namespace
}  // namespace graspctl
