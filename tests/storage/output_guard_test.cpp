// The guard that keeps a command's outputs off its inputs and off a database's files.
#include "storage/output_guard.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "controller/errors.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

using Kind = CommandFile::Kind;

TEST(OutputGuard, SameFileSeesThroughSpellingsAndLinks) {
  TempDir dir;
  std::ofstream(dir / "a.db") << "x";
  std::ofstream(dir / "b.db") << "x";
  std::filesystem::create_directory(dir / "sub");
  std::filesystem::create_symlink(dir / "a.db", dir / "sym.db");
  std::filesystem::create_hard_link(dir / "a.db", dir / "hard.db");
  EXPECT_TRUE(same_file(dir / "a.db", dir / "sub" / ".." / "a.db"));
  EXPECT_TRUE(same_file(dir / "a.db", dir / "sym.db"));
  EXPECT_TRUE(same_file(dir / "hard.db", dir / "a.db"));
  EXPECT_FALSE(same_file(dir / "a.db", dir / "b.db"));
  // neither exists: by the path, after the folders' links are resolved
  EXPECT_TRUE(same_file(dir / "new.csv", dir / "sub" / ".." / "new.csv"));
  EXPECT_FALSE(same_file(dir / "new.csv", dir / "new.json"));
}

TEST(OutputGuard, RefusesAnOutputOverAnInputADatabaseOrItsCompanions) {
  TempDir dir;
  const auto db = dir / "t.db";
  std::ofstream(db) << "x";
  const auto refused = [&](const std::filesystem::path& out) {
    try {
      check_command_files({{Kind::kDatabase, "the database", db}, {Kind::kOutput, "--out", out}});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused(db).find("--out " + db.string() + ": that is the database"), std::string::npos);
  for (const char* suffix : {"-wal", "-shm", "-journal"}) {
    const std::string why = refused(db.string() + suffix);
    EXPECT_NE(why.find(std::string("the ") + suffix + " file that SQLite keeps beside"),
              std::string::npos)
        << why;
  }
  EXPECT_EQ(refused(dir / "t.csv"), "");
  EXPECT_EQ(refused(dir / "t.db-walrus"), "");
  // not given, or in memory: nothing to protect
  EXPECT_NO_THROW(
      check_command_files({{Kind::kDatabase, "the database", ""}, {Kind::kOutput, "--out", db}}));
  EXPECT_NO_THROW(check_command_files(
      {{Kind::kDatabase, "the database", ":memory:"}, {Kind::kOutput, "--out", ":memory:-wal"}}));
  // an input, and two outputs on one file
  EXPECT_THROW(check_command_files({{Kind::kInput, "--hand", dir / "h.toml"},
                                    {Kind::kOutput, "--trace", dir / "h.toml"}}),
               ConfigError);
  EXPECT_THROW(check_command_files({{Kind::kOutput, "--plot", dir / "p.png"},
                                    {Kind::kOutput, "--snapshot", dir / "p.png"}}),
               ConfigError);
  EXPECT_NO_THROW(check_command_files(
      {{Kind::kInput, "--hand", dir / "h.toml"}, {Kind::kInput, "--objects", dir / "h.toml"}}));
}

}  // namespace
}  // namespace graspctl::test
