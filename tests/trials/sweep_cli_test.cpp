// A parameter sweep through the real graspctl binary on a real database file: a tiny sweep of
// the table's friction runs, its summary has one group per value, its exports carry the swept
// values and take one of them; a bad sweep exits with status 2 and leaves the database
// byte-identical; graspctl parameters lists the registry.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/trial_parameters.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// eight short trials: x = 0 and 10 mm, one repetition, both strategies, two table frictions (the
// [sweep] table at line 12, its entry at line 13)
std::string sweep_campaign() {
  std::string text = eight_trial_campaign("sweep", "a tiny sweep");
  text.replace(text.find("repetitions = 2"), 15, "repetitions = 1");
  return text + "[sweep]\nphysics.table_friction = [0.2, 0.8]\n";
}
const std::string kSweep = sweep_campaign();

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(SweepCli, ASweepRunsAndIsSummarisedAndExportedPerValue) {
  TempDir dir;
  const auto file = dir / "sweep.toml";
  std::ofstream(file) << kSweep;
  const std::string db = (dir / "sweep.db").string();
  const ProcessResult run =
      run_graspctl({"campaign", "run", file.string(), "--db", db, "--jobs", "2"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("all 8 trials done"), std::string::npos) << run.out;

  // one group per value, each with its pairs and the exact McNemar test
  const ProcessResult summary = run_graspctl({"summary", "--db", db, "--json"});
  ASSERT_EQ(summary.status, 0) << summary.err;
  const auto j = nlohmann::json::parse(summary.out).at(0);
  ASSERT_EQ(j["sweep"].size(), 2u) << j.dump(2);
  EXPECT_EQ(j["sweep"][0]["label"], "physics.table_friction=0.2");
  EXPECT_EQ(j["sweep"][1]["params"]["physics.table_friction"], 0.8);
  for (const auto& v : j["sweep"]) {
    EXPECT_EQ(v["paired"]["pairs"], 2);
    EXPECT_TRUE(v["paired"].contains("mcnemar_p"));
    EXPECT_EQ(v["adaptive"]["planned"], 2);
  }
  ASSERT_EQ(j["settings"].size(), 2u);
  EXPECT_EQ(j["settings"][1]["params"]["physics.table_friction"], 0.8);
  const ProcessResult text = run_graspctl({"summary", "--db", db, "--campaign", "sweep"});
  EXPECT_NE(text.out.find("    physics.table_friction=0.8: adaptive "), std::string::npos)
      << text.out;

  // the exports carry the swept values, and --param takes one of them
  const auto csv = dir / "all.csv";
  ASSERT_EQ(
      run_graspctl({"export", "csv", "--db", db, "--campaign", "sweep", "--out", csv.string()})
          .status,
      0);
  const std::string all = read_file(csv);
  EXPECT_NE(all.find(",repetition,seed,params,outcome,"), std::string::npos) << all;
  EXPECT_EQ(lines(all), 9u);
  EXPECT_EQ(static_cast<int>(std::count(all.begin(), all.end(), '{')), 8);
  const auto one = dir / "one.csv";
  const ProcessResult ex =
      run_graspctl({"export", "csv", "--db", db, "--campaign", "sweep", "--param",
                    "physics.table_friction=0.8", "--out", one.string()});
  ASSERT_EQ(ex.status, 0) << ex.err;
  const std::string high = read_file(one);
  EXPECT_EQ(lines(high), 5u) << high;
  EXPECT_EQ(lines(high) - 1, static_cast<std::size_t>(std::count(high.begin(), high.end(), '{')));
  EXPECT_NE(high.find(R"("{""physics.table_friction"":0.8}")"), std::string::npos) << high;
  EXPECT_EQ(high.find("0.2}"), std::string::npos) << high;
  // the params filter matches numbers as numbers, whatever their spelling
  for (const char* spelling :
       {R"(params={"physics.table_friction":0.8})", R"(params={"physics.table_friction":8e-1})",
        R"(params={ "physics.table_friction" : 0.80 })"}) {
    const ProcessResult q = run_graspctl({"query", "--db", db, "--csv", spelling});
    ASSERT_EQ(q.status, 0) << spelling << ": " << q.err;
    EXPECT_EQ(lines(q.out), 5u) << spelling << ": " << q.out;
  }
  const auto json = dir / "one.json";
  ASSERT_EQ(run_graspctl({"export", "json", "--db", db, "--campaign", "sweep", "--param",
                          "physics.table_friction=0.2", "--out", json.string()})
                .status,
            0);
  const auto rows = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["params"], R"({"physics.table_friction":0.2})");

  // a map per value: the sweep needs --param, an absent value is refused naming it
  const auto png = dir / "map.png";
  const ProcessResult ambiguous =
      run_graspctl({"export", "map", "--db", db, "--campaign", "sweep", "--out", png.string()});
  EXPECT_EQ(ambiguous.status, 2);
  EXPECT_NE(ambiguous.err.find("--param NAME=VALUE"), std::string::npos) << ambiguous.err;
  const ProcessResult map =
      run_graspctl({"export", "map", "--db", db, "--campaign", "sweep", "--param",
                    "physics.table_friction=0.8", "--size", "400x400", "--out", png.string()});
  EXPECT_EQ(map.status, 0) << map.err;
  EXPECT_NE(map.out.find("physics.table_friction=0.8"), std::string::npos) << map.out;
  EXPECT_TRUE(std::filesystem::exists(png));
  // each export's file, named for its format
  const auto none = [&dir](const std::string& format) {
    return dir / ("none." + (format == "map" ? std::string("png") : format));
  };
  struct Refused {
    std::vector<std::string> args;
    std::string expect;
  };
  for (const Refused& r : std::vector<Refused>{
           {{"export", "csv", "--param", "physics.table_friction=0.5"},
            "no trial of campaign 'sweep' has physics.table_friction = 0.5 (its values: 0.2, 0.8)"},
           {{"export", "json", "--param", "object.friction=0.5"},
            "campaign 'sweep' does not sweep object.friction (it sweeps physics.table_friction)"},
           {{"export", "map", "--param", "physics.table_friction=0.5"}, "0.5"},
           {{"export", "csv", "--param", "physics.table_friction"}, "expected name=value"},
       }) {
    std::vector<std::string> args = r.args;
    args.insert(args.end(), {"--db", db, "--campaign", "sweep", "--out", none(r.args[1]).string()});
    const ProcessResult p = run_graspctl(args);
    EXPECT_EQ(p.status, 2) << p.err;
    EXPECT_NE(p.err.find(r.expect), std::string::npos) << r.expect << " in " << p.err;
  }
  for (const char* format : {"csv", "json", "map"})
    EXPECT_FALSE(std::filesystem::exists(none(format)));
  const ProcessResult query = run_graspctl({"query", "--db", db, "--campaign", "sweep"});
  EXPECT_NE(query.out.find(R"({"physics.table_friction":0.2})"), std::string::npos) << query.out;
  const ProcessResult show = run_graspctl({"campaign", "show", "sweep", "--db", db});
  EXPECT_NE(show.out.find("sweep:       physics.table_friction = 0.2, 0.8"), std::string::npos)
      << show.out;

  // a bad sweep is refused before the database is touched; a changed one needs a new revision
  const std::string before = read_file(db);
  std::string bad = kSweep;
  bad.replace(bad.find("[0.2, 0.8]"), 10, "[0.2, 8]");
  std::ofstream(dir / "bad.toml") << bad;
  const ProcessResult refused =
      run_graspctl({"campaign", "run", (dir / "bad.toml").string(), "--db", db});
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("bad.toml:13:32: sweep: parameter physics.table_friction: 8 is "
                             "outside its range [0.05, 1.5]"),
            std::string::npos)
      << refused.err;
  EXPECT_TRUE(refused.out.empty()) << refused.out;
  EXPECT_EQ(read_file(db), before);
  for (const char* suffix : {"-wal", "-shm", "-journal"})
    EXPECT_FALSE(std::filesystem::exists(db + suffix)) << suffix;
  std::string changed = kSweep;
  changed.replace(changed.find("[0.2, 0.8]"), 10, "[0.2, 0.9]");
  std::ofstream(dir / "changed.toml") << changed;
  const ProcessResult revision =
      run_graspctl({"campaign", "run", (dir / "changed.toml").string(), "--db", db});
  EXPECT_EQ(revision.status, 2);
  EXPECT_NE(revision.err.find("--new-revision"), std::string::npos) << revision.err;
}

TEST(SweepCli, AHandCampaignSweepingTheWorldIsRefusedBeforeAnythingIsStored) {
  TempDir dir;
  std::string text = rehearsal_campaign() + "[sweep]\nobject.mass = [0.05, 0.1]\n";
  std::ofstream(dir / "hand.toml") << text;
  const auto db = dir / "hand.db";
  const ProcessResult r =
      run_graspctl({"campaign", "run", (dir / "hand.toml").string(), "--db", db.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hand.toml:14:8: sweep.object.mass: backend 'emulator' is a hand"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST(SweepCli, ParametersListsTheRegistry) {
  const ProcessResult text = run_graspctl({"parameters"});
  ASSERT_EQ(text.status, 0) << text.err;
  const ProcessResult json = run_graspctl({"parameters", "--json"});
  ASSERT_EQ(json.status, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), trial_parameters().size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const TrialParameter& p = trial_parameters()[i];
    EXPECT_EQ(j[i]["name"], p.name);
    EXPECT_EQ(j[i]["range"], p.range.text());
    EXPECT_EQ(j[i]["on_hand"], p.on_hand());
    EXPECT_NE(text.out.find(p.name + " "), std::string::npos) << p.name;
  }
  EXPECT_EQ(j[0]["name"], "controller.grasp_stiffness");
  EXPECT_TRUE(j.back()["default"].is_null());  // object.mass: the catalogue's
}

}  // namespace
}  // namespace graspctl::test
