// graspctl hand and graspctl hand-emulator from the command line, as a user runs them: where the
// interface cannot be opened (no CAN in the kernel, no such interface) a clear error and exit
// status 2, never a crash; bad values refused with exit status 2.
#include <gtest/gtest.h>

#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

TEST(HandCli, StatusWithoutTheInterfaceIsAClearError) {
  for (const char* verb : {"status", "enable", "disable", "estop"}) {
    const ProcessResult r = run_graspctl({"hand", verb, "--iface", "can0"});
    EXPECT_EQ(r.status, 2) << verb << ": " << r.err;
    EXPECT_NE(r.err.find("cannot open CAN interface can0"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(HandCli, MisuseIsRefused) {
  ProcessResult r = run_graspctl({"hand", "status"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--iface"), std::string::npos) << r.err;
  r = run_graspctl({"hand", "status", "--iface", "can0", "--timeout-ms", "0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--timeout-ms"), std::string::npos) << r.err;
  r = run_graspctl({"hand", "status", "--iface", "a-name-much-too-long-for-linux"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a network interface name"), std::string::npos) << r.err;
  r = run_graspctl({"hand-emulator", "--iface", "vcan0", "--classic", "--rate", "1000"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("beyond classic CAN"), std::string::npos) << r.err;
  r = run_graspctl({"hand-emulator", "--iface", "vcan0", "--object", "unicorn"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unicorn"), std::string::npos) << r.err;
  r = run_graspctl({"hand-emulator", "--iface", "can0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot open CAN interface can0"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace graspctl::test
