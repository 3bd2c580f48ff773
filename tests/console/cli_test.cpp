// The graspctl binary's command line: help, version, and how bad usage is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

TEST(Cli, HelpListsTheCommands) {
  const ProcessResult r = run_graspctl({"--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("graspctl"), std::string::npos);
  EXPECT_NE(r.out.find("hand-model"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, VersionNamesTheCommit) {
  const ProcessResult r = run_graspctl({"--version"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::regex_search(
      r.out,
      std::regex(R"(^graspctl \d+\.\d+\.\d+ \(commit ([0-9a-f]{12}(-dirty)?|unknown)\)\n$)")))
      << r.out;
  // built from a git checkout, the commit is known and is a prefix of the real one
  const ProcessResult git = run_process({"git", "-C", GRASPCTL_SOURCE_DIR, "rev-parse", "HEAD"});
  if (git.status == 0) {
    const std::string head = git.out.substr(0, 12);
    EXPECT_NE(r.out.find(head), std::string::npos) << r.out << " vs HEAD " << git.out;
  }
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  const ProcessResult r = run_graspctl({"fly-to-the-moon"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("fly-to-the-moon"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;
}

// a command group given an unknown word, or none, names the word and lists what it takes
TEST(Cli, CommandGroupsNameAnUnknownSubcommandAndListTheirOwn) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"experiment", "nosuch"},
       "graspctl experiment: 'nosuch' is not a subcommand; expected one of: springs, collision"},
      {{"export", "xml"}, "graspctl export: 'xml' is not a subcommand; expected one of: csv, json"},
      {{"campaign", "frob"}, "graspctl campaign: 'frob' is not a subcommand; expected one of: run"},
      {{"experiment"}, "graspctl experiment: a subcommand is required; expected one of: springs"},
      {{"hand"}, "graspctl hand: a subcommand is required; expected one of: status"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = run_graspctl(c.args);
    EXPECT_EQ(r.status, 2) << c.args.front();
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Run 'graspctl " + c.args.front() + " --help'"), std::string::npos)
        << r.err;
  }
}

TEST(Cli, UnknownFlagIsAUsageError) {
  const ProcessResult r = run_graspctl({"--frobnicate"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;
}

TEST(Cli, HandModelShowsTheShippedHand) {
  const ProcessResult r = run_graspctl({"hand-model"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5 fingers, 15 actuated joints, 20 joints"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("form 3: thumb, index, middle"), std::string::npos) << r.out;
}

TEST(Cli, BrokenHandModelFileIsRefusedWithExitStatus2) {
  TempDir dir;
  const auto file = dir / "hand.toml";
  { std::ofstream(file) << "name = \"x\"\nopen_gap = \"wide\"\n"; }
  const ProcessResult r = run_graspctl({"hand-model", "--file", file.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hand.toml:2: open_gap: expected a number"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace graspctl::test
