#pragma once
// The kernel CAN bus the qemu tests run on: its name, and the skip where it does not exist (the
// test programs run inside qemu, where tests/qemu/ brings vcan0 up; anywhere else they skip).

#include <gtest/gtest.h>
#include <net/if.h>

namespace graspctl::test {
inline constexpr const char* kVcanIface = "vcan0";
}  // namespace graspctl::test

#define REQUIRE_VCAN()                                                        \
  do {                                                                        \
    if (::if_nametoindex(::graspctl::test::kVcanIface) == 0)                  \
      GTEST_SKIP() << ::graspctl::test::kVcanIface << " does not exist here"; \
  } while (0)
