// The command line of graspctl-mpi, which every rank reads: values, mistakes, help.
#include <gtest/gtest.h>

#include <array>
#include <initializer_list>
#include <sstream>
#include <string>

#include "cluster/mpi_campaign.hpp"

namespace graspctl::cluster {
namespace {

struct Parsed {
  std::optional<MpiRunOptions> options;
  int status = -1;
  std::string out, err;
};

Parsed parse(std::initializer_list<const char*> args) {
  std::array<const char*, 16> argv{"graspctl-mpi"};
  std::size_t n = 1;
  for (const char* a : args)
    argv.at(n++) = a;
  Parsed p;
  std::ostringstream out, err;
  p.options = parse_command_line(static_cast<int>(n), argv.data(), out, err, p.status);
  p.out = out.str();
  p.err = err.str();
  return p;
}

TEST(MpiCommandLine, TakesTheCampaignAndTheThreads) {
  const Parsed p = parse({"plan.toml", "--db", "x.db", "--jobs", "4", "--rank0-jobs", "0"});
  ASSERT_TRUE(p.options) << p.err;
  EXPECT_EQ(p.options->file, "plan.toml");
  EXPECT_EQ(p.options->db, "x.db");
  EXPECT_EQ(p.options->jobs, 4);
  EXPECT_EQ(p.options->rank0_jobs, 0);
  const Parsed d = parse({"--preset", "demo"});
  ASSERT_TRUE(d.options) << d.err;
  EXPECT_EQ(d.options->jobs, 0);
  EXPECT_EQ(d.options->rank0_jobs, -1);  // as every rank
}

TEST(MpiCommandLine, MistakesAreUsageErrorsNamingTheOption) {
  const std::array<Parsed, 4> wrong{
      parse({"plan.toml", "--jobs", "-3"}), parse({"plan.toml", "--jobs", "two"}),
      parse({"plan.toml", "--rank0-jobs", "1x"}), parse({"plan.toml", "--bogus"})};
  for (const Parsed& p : wrong) {
    EXPECT_FALSE(p.options);
    EXPECT_EQ(p.status, 2);
    EXPECT_NE(p.err.find("graspctl-mpi: "), std::string::npos) << p.err;
  }
  EXPECT_NE(parse({"plan.toml", "--jobs", "-3"}).err.find("--jobs: expected a number of threads"),
            std::string::npos);
  const Parsed neither = parse({});
  EXPECT_EQ(neither.status, 2);
  EXPECT_NE(neither.err.find("either a campaign file or --preset"), std::string::npos);
  EXPECT_EQ(parse({"plan.toml", "--preset", "demo"}).status, 2);
}

TEST(MpiCommandLine, HelpGoesToStandardOutput) {
  const Parsed p = parse({"--help"});
  EXPECT_FALSE(p.options);
  EXPECT_EQ(p.status, 0);
  EXPECT_NE(p.out.find("--rank0-jobs"), std::string::npos);
}

}  // namespace
}  // namespace graspctl::cluster
