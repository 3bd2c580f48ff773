// VirtualBus: delivery and filters, and its lifetime: the bus or its endpoints may go first, also
// while other threads send and wait (the sanitizer build checks that nothing is used after it
// was freed).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "controller/hand_model.hpp"
#include "drivers/can_hand_backend.hpp"
#include "drivers/socketcan.hpp"
#include "drivers/virtual_bus.hpp"
#include "protocol/data_files.hpp"

namespace graspctl::can {
namespace {

Frame data_frame(std::uint32_t id, std::uint8_t first = 0) {
  Frame f;
  f.id = id;
  f.len = 8;
  f.data[0] = first;
  return f;
}

TEST(VirtualBus, FramesReachEveryOtherEndpointThatAcceptsThem) {
  ManualClock clock;
  VirtualBus bus(clock, 2);
  auto a = bus.connect();
  auto b = bus.connect({{0x200, 0x700}});
  auto c = bus.connect();
  ASSERT_EQ(a->send(data_frame(0x201, 1)), IoStatus::kOk);
  ASSERT_EQ(a->send(data_frame(0x555, 2)), IoStatus::kOk);
  Frame f;
  EXPECT_EQ(a->receive(f, 0.0), IoStatus::kTimeout);  // not to itself
  ASSERT_EQ(b->receive(f, 0.0), IoStatus::kOk);
  EXPECT_EQ(f.data[0], 1);
  EXPECT_EQ(b->receive(f, 0.0), IoStatus::kTimeout);  // 0x555 filtered out
  EXPECT_EQ(c->pending(), 2u);
  // a full queue drops and counts
  a->send(data_frame(0x100, 3));
  EXPECT_EQ(c->dropped(), 1u);
  // a wait on the manual clock moves it instead of blocking
  const double t0 = clock.now();
  EXPECT_EQ(b->receive(f, 0.25), IoStatus::kTimeout);
  EXPECT_NEAR(clock.now() - t0, 0.25, 1e-9);
}

TEST(VirtualBus, EndpointsMayOutliveTheBus) {
  ManualClock clock;
  std::unique_ptr<VirtualEndpoint> a;
  std::unique_ptr<VirtualEndpoint> b;
  {
    VirtualBus bus(clock);
    a = bus.connect();
    b = bus.connect();
    ASSERT_EQ(a->send(data_frame(0x10, 7)), IoStatus::kOk);
  }
  // like a socket on an interface that went away: what was queued, then errors
  Frame f;
  ASSERT_EQ(b->receive(f, 0.0), IoStatus::kOk);
  EXPECT_EQ(f.data[0], 7);
  const double t0 = clock.now();
  EXPECT_EQ(b->receive(f, 1.0), IoStatus::kError);
  EXPECT_EQ(clock.now(), t0);  // no wait on a bus that is gone
  EXPECT_EQ(a->send(data_frame(0x10)), IoStatus::kError);
  EXPECT_EQ(b->pending(), 0u);
  EXPECT_EQ(b->dropped(), 0u);
  a.reset();  // and then either endpoint goes
}

TEST(VirtualBus, TheBusMayOutliveItsEndpoints) {
  ManualClock clock;
  VirtualBus bus(clock);
  auto a = bus.connect();
  {
    auto gone = bus.connect();
    gone->send(data_frame(0x20));
  }
  bus.inject(data_frame(0x30, 5));
  Frame f;
  ASSERT_EQ(a->receive(f, 0.0), IoStatus::kOk);
  EXPECT_EQ(f.id, 0x20u);
  ASSERT_EQ(a->receive(f, 0.0), IoStatus::kOk);
  EXPECT_EQ(f.data[0], 5);
}

TEST(VirtualBus, AWaitingReceiveWakesWhenTheBusGoes) {
  SteadyClock clock;
  auto bus = std::make_unique<VirtualBus>(clock);
  auto end = bus->connect();
  std::atomic<int> status{-1};
  std::thread waiter([&] {
    Frame f;
    status = static_cast<int>(end->receive(f, 60.0));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto t0 = std::chrono::steady_clock::now();
  bus.reset();
  waiter.join();
  EXPECT_EQ(status.load(), static_cast<int>(IoStatus::kError));
  // it woke because the bus went, not because its minute was up
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
}

TEST(VirtualBus, EndpointsAndTheBusGoInAnyOrderWhileOthersSend) {
  for (int order = 0; order < 3; ++order) {
    SteadyClock clock;
    auto bus = std::make_unique<VirtualBus>(clock, 64);
    std::vector<std::unique_ptr<VirtualEndpoint>> ends;
    ends.reserve(4);
    for (int k = 0; k < 4; ++k)
      ends.push_back(bus->connect());
    std::atomic<bool> stop{false};
    std::vector<std::thread> senders;
    senders.reserve(2);
    for (int k = 0; k < 2; ++k) {
      senders.emplace_back([&, k] {
        Frame f;
        while (!stop.load()) {
          ends[static_cast<std::size_t>(k)]->send(
              data_frame(0x100 + static_cast<std::uint32_t>(k)));
          ends[static_cast<std::size_t>(k)]->receive(f, 0.001);
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    // the endpoints nobody uses first, then the bus; or the bus first; or one of each
    if (order == 0) {
      ends[2].reset();
      ends[3].reset();
      bus.reset();
    } else if (order == 1) {
      bus.reset();
      ends[3].reset();
    } else {
      ends[3].reset();
      bus.reset();
      ends[2].reset();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!bus) {
      EXPECT_EQ(ends[0]->send(data_frame(0x1)), IoStatus::kError);
    }
    stop = true;
    for (std::thread& t : senders)
      t.join();
  }
}

TEST(VirtualBus, ADriverWhoseBusGoesReportsABusErrorAndStopsSafely) {
  ManualClock clock;
  auto bus = std::make_unique<VirtualBus>(clock);
  auto host_end = bus->connect();
  auto hand_end = bus->connect();
  auto backend = std::make_unique<CanHandBackend>(default_hand_model(), *host_end, clock,
                                                  default_config(BusMode::kFd));
  bus.reset();
  hand_end.reset();
  EXPECT_EQ(backend->wait_next_cycle(), BackendStatus::kStopped);  // never started
  EXPECT_THROW(backend->start(), CanError);
  EXPECT_EQ(backend->drain(), 0);
  EXPECT_EQ(backend->fault().code, FaultCode::kBusError);
  EXPECT_NE(std::string(backend->fault().message.data()).find("interface failed"),
            std::string::npos)
      << backend->fault().message.data();
  EXPECT_GT(backend->counters().send_failures, 0u);
  backend.reset();  // its goodbye (zero torque, disable) fails quietly
}

}  // namespace
}  // namespace graspctl::can
