// Storage faults, through the binary on real files: the database read-only, its folder read-only,
// the disk full (a file-size limit), a truncated file, a page of garbage, a newer schema. Each
// gets a clear message naming the file, exit status 2, no file left behind or changed (but the
// results the run stored before a full disk), and every result stored before the fault kept.
// File permissions do not hold for root, so those runs are made as the user nobody.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "tests/reliability/child.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

class StorageFault : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    source = new TempDir;
    std::ofstream(*source / "fault.toml") << short_campaign("fault", 2, 2);
    const Timed t = run_with_deadline({"campaign", "run", (*source / "fault.toml").string(), "--db",
                                       (*source / "fault.db").string(), "--jobs", "2"});
    ASSERT_EQ(t.status, 0) << t.err;
    // a plan that the file has not run yet, for the writes that meet the fault
    std::ofstream(*source / "more.toml") << short_campaign("more", 4, 3);
    // the permission tests run graspctl as the user nobody, who must reach its data files: a
    // tree in a folder only its owner may enter (mktemp -d makes one) cannot be tested so
    const Timed probe = run_with_deadline({"hand-model"}, 60.0, as_unprivileged());
    unprivileged_problem = new std::string(probe.status == 0 ? "" : probe.err);
  }
  // why the tests as nobody cannot run here (empty: they can)
  static std::string* unprivileged_problem;
  // (GTEST_SKIP returns from this function only: the test returns when IsSkipped())
  void skip_unless_unprivileged_can_run() const {
    if (!unprivileged_problem->empty())
      GTEST_SKIP() << "the user nobody cannot run graspctl from this tree: "
                   << *unprivileged_problem;
  }
  static void TearDownTestSuite() {
    delete source;
    source = nullptr;
    delete unprivileged_problem;
    unprivileged_problem = nullptr;
  }
  void SetUp() override {
    // a folder that the user nobody may enter and write
    std::filesystem::permissions(dir_.path(), std::filesystem::perms::all);
    std::filesystem::copy_file(*source / "fault.db", db_);
    std::filesystem::copy_file(*source / "more.toml", plan_);
    std::filesystem::permissions(plan_, std::filesystem::perms::all);
    std::filesystem::permissions(db_, std::filesystem::perms::all);
    rows_ = result_rows(db_);
  }
  // a reader (as nobody) reads every stored result and leaves no file beside the database
  void expect_read_as_it_is() const {
    const auto before = folder_files(dir_.path());
    const Timed t = run_with_deadline(query(), 60.0, as_unprivileged());
    EXPECT_EQ(t.status, 0) << t.err;
    EXPECT_EQ(std::count(t.out.begin(), t.out.end(), '\n'), 9) << t.out;
    EXPECT_TRUE(folder_files(dir_.path()) == before);
    EXPECT_EQ(result_rows(db_), rows_);
  }
  // runs graspctl (as nobody with unprivileged) and expects exit 2, a message with every one of
  // needles, and the folder as it was
  void expect_refused(const std::vector<std::string>& args, const std::vector<std::string>& needles,
                      bool unprivileged = false) {
    const auto before = folder_files(dir_.path());
    const Timed t = run_with_deadline(
        args, 60.0, unprivileged ? as_unprivileged() : std::vector<std::string>{});
    EXPECT_EQ(t.status, 2) << fmt::format("{}\n{}", fmt::join(args, " "), t.err);
    for (const std::string& n : needles)
      EXPECT_NE(t.err.find(n), std::string::npos) << "expected '" << n << "' in: " << t.err;
    EXPECT_EQ(t.err.find("internal error"), std::string::npos) << t.err;
    const auto after = folder_files(dir_.path());
    EXPECT_EQ(after.size(), before.size()) << "a file was left behind: " << t.err;
    EXPECT_TRUE(after == before) << fmt::format("a file changed: {}", fmt::join(args, " "));
    std::cout << "[ message  ] " << t.err;
  }
  std::vector<std::string> run_more() const {
    return {"campaign", "run", plan_.string(), "--db", db_.string(), "--jobs", "2"};
  }
  std::vector<std::string> query() const { return {"query", "--db", db_.string(), "--csv"}; }

  static TempDir* source;
  TempDir dir_;
  std::filesystem::path db_ = dir_ / "fault.db";
  std::filesystem::path plan_ = dir_ / "more.toml";
  std::vector<std::string> rows_;
};

TempDir* StorageFault::source = nullptr;
std::string* StorageFault::unprivileged_problem = nullptr;

TEST_F(StorageFault, AReadOnlyDatabase) {
  skip_unless_unprivileged_can_run();
  if (IsSkipped()) return;
  std::filesystem::permissions(db_, std::filesystem::perms::owner_read |
                                        std::filesystem::perms::group_read |
                                        std::filesystem::perms::others_read);
  expect_refused(run_more(), {db_.string(), "read-only"}, true);
  // a reader reads it, and leaves nothing beside it either
  expect_read_as_it_is();
}

TEST_F(StorageFault, AReadOnlyFolder) {
  skip_unless_unprivileged_can_run();
  if (IsSkipped()) return;
  std::filesystem::permissions(
      dir_.path(), std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                       std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                       std::filesystem::perms::others_exec);
  expect_refused(run_more(), {db_.string(), "not writable"}, true);
  // a reader reads it as it is, and makes no file there
  expect_read_as_it_is();
}

TEST_F(StorageFault, AFullDiskStopsTheRunKeepingWhatItStored) {
  // a file-size limit a little above the file: some trials are stored, then a write fails
  const auto size = std::filesystem::file_size(db_);
  const std::string limit_kb = std::to_string(size / 1024 + 48);
  const Timed t = run_with_deadline(
      run_more(), 120.0, {"prlimit", "--fsize=" + std::to_string((size / 1024 + 48) * 1024), "--"});
  EXPECT_EQ(t.status, 2) << t.err;
  EXPECT_NE(t.err.find(db_.string()), std::string::npos) << t.err;
  EXPECT_TRUE(t.err.find("the disk is full, or a file-size limit was reached") !=
                  std::string::npos ||
              t.err.find("the disk may be full or failing, or a file-size limit reached") !=
                  std::string::npos)
      << t.err;
  EXPECT_NE(t.err.find("what was stored before is kept"), std::string::npos) << t.err;
  EXPECT_EQ(integrity(db_), "ok");
  // the first campaign's results are untouched; the second's, stored before the fault, are kept
  const std::vector<std::string> rows = result_rows(db_);
  ASSERT_GE(rows.size(), rows_.size());
  EXPECT_TRUE(std::equal(rows_.begin(), rows_.end(), rows.begin()));
  const long long kept = count_of(db_, "SELECT count(*) FROM results");
  const Timed resume = run_with_deadline(run_more(), 120.0);
  ASSERT_EQ(resume.status, 0) << resume.err;
  EXPECT_EQ(count_of(db_, "SELECT count(*) FROM results"), 8 + 24);
  // the figures go to the test report (--gtest_output=xml), not to the console
  RecordProperty("limit_kib", limit_kb);
  RecordProperty("results_stored_before_the_fault", static_cast<int>(kept - 8));
}

TEST_F(StorageFault, ATruncatedFile) {
  std::filesystem::resize_file(db_, std::filesystem::file_size(db_) / 2);
  expect_refused(query(), {db_.string(), "truncated"});
  expect_refused(run_more(), {db_.string(), "truncated"});
  expect_refused({"campaign", "list", "--db", db_.string()}, {db_.string(), "truncated"});
}

TEST_F(StorageFault, APageOfGarbage) {
  std::string bytes = read_file(db_);
  ASSERT_GT(bytes.size(), std::size_t{3} * 4096);
  std::mt19937 rng(3);
  for (std::size_t i = 4096; i < std::size_t{2} * 4096; ++i)
    bytes[i] = static_cast<char>(rng());
  std::ofstream(db_, std::ios::binary | std::ios::trunc) << bytes;
  expect_refused(query(), {db_.string(), "damaged"});
  expect_refused(run_more(), {db_.string(), "damaged"});
  expect_refused({"summary", "--db", db_.string()}, {db_.string(), "damaged"});
}

TEST_F(StorageFault, ANewerSchema) {
  sql_exec(db_, "PRAGMA user_version = 99");
  expect_refused(query(), {db_.string(), "schema version 99 is newer", "use a newer graspctl"});
  expect_refused(run_more(), {db_.string(), "schema version 99 is newer"});
  EXPECT_EQ(count_of(db_, "PRAGMA user_version"), 99);
}

}  // namespace
}  // namespace graspctl::test
