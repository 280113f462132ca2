// The cycle allocates nothing after start-up: 1,000 cycles against real devices' code paths
// (IIO sensors on a file fake, the Asio link to a fake robot over TCP or the EGM link to a fake
// EGM robot over UDP, a GPIO-like sync) with
// every heap call counted (allocation_counter.hpp: malloc, calloc, realloc, the aligned forms,
// free, and operator new through them). Only the cycle's thread is counted: the fake robot and
// the telemetry writer run on threads of their own and may allocate as they like.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <cstdlib>
#include <functional>
#include <memory>

#include "contourd/runtime/telemetry_writer.hpp"
#include "cycle_rig.hpp"

using contourd::fakes::heap::allocations;
using contourd::fakes::heap::counting;
using contourd::fakes::heap::frees;

namespace contourd::runtime {
namespace {

class CycleAllocation : public CycleRig {
 protected:
  explicit CycleAllocation(config::RobotInterface i = config::RobotInterface::socket)
      : CycleRig(i) {}

  /// 1,000 counted cycles (`before_each`, not counted, ahead of each edge); the sensors move,
  /// so every cycle does real work.
  void expect_thousand_cycles_allocate_nothing(const std::function<void()>& before_each) {
    allocations = frees = 0;
    for (int i = 0; i < 1000; ++i) {
      tree_.set_raw(0, 0, 1500 + (i % 50));
      before_each();
      sync_.pulse();
      counting = true;
      cycle_->run_once();
      counting = false;
    }
    EXPECT_EQ(allocations, 0u);
    EXPECT_EQ(frees, 0u);
    EXPECT_EQ(cycle_->state(), State::running) << to_string(cycle_->latched_fault());
    EXPECT_GE(cycle_->stats().commands_sent, 1000u);
  }
};

class CycleAllocationEgm : public CycleAllocation {
 protected:
  CycleAllocationEgm() : CycleAllocation(config::RobotInterface::egm) {}
};

/// Keeps the compiler from proving a pointer unused and removing the heap call.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

TEST(AllocationCounter, SeesEveryWayToTheHeap) {
  // Each call alone, counted on this thread.
  const auto counted = [](auto&& call) {
    allocations = frees = 0;
    counting = true;
    call();
    counting = false;
    return std::pair{allocations, frees};
  };
  void* p = nullptr;
  EXPECT_GE(counted([&] { escape(p = std::malloc(24)); }).first, 1u) << "malloc";
  EXPECT_GE(counted([&] { escape(p = std::realloc(p, 4096)); }).first, 1u) << "realloc";
  EXPECT_GE(counted([&] { std::free(p); }).second, 1u) << "free";
  EXPECT_GE(counted([&] { escape(p = std::calloc(4, 8)); }).first, 1u) << "calloc";
  std::free(p);
  EXPECT_GE(counted([&] { escape(p = std::aligned_alloc(64, 128)); }).first, 1u) << "aligned_alloc";
  std::free(p);
  EXPECT_GE(counted([&] { EXPECT_EQ(posix_memalign(&p, 64, 128), 0); }).first, 1u)
      << "posix_memalign";
  std::free(p);
  int* q = nullptr;
  const auto made = counted([&] {
    q = new int(7);
    escape(q);
  });
  EXPECT_GE(made.first, 1u) << "operator new";
  EXPECT_GE(counted([&] { delete q; }).second, 1u) << "operator delete";
  // A container that grows: the way a std::vector in a cycle would show up.
  const auto grown = counted([] {
    auto v = std::make_unique<std::string>(100, 'x');
    escape(v.get());
  });
  EXPECT_GE(grown.first, 2u);
  EXPECT_GE(grown.second, 2u);
  // Not counting: nothing is.
  allocations = 0;
  escape(p = std::malloc(8));
  std::free(p);
  EXPECT_EQ(allocations, 0u);
}

TEST_F(CycleAllocation, ThousandCyclesAllocateNothing) {
  // The whole law runs: integral and derivative terms too.
  for (control::PidParams* k : {&cfg_.control.dz, &cfg_.control.theta_x, &cfg_.control.theta_y}) {
    k->I = 0.1;
    k->D = 0.01;
    k->integral_limit = 1;
  }
  build();
  // Start-up: connect, reach running, let every lazily initialised path run once. Edges come
  // from this thread before each cycle, so no overrun can latch a fault and all 1,000 cycles
  // take the running path.
  reach_running();
  // From here on the writer thread is the telemetry channel's one consumer (as in the daemon);
  // this thread no longer pops.
  const util::Result<std::unique_ptr<TelemetryWriter>> writer =
      TelemetryWriter::open(telemetry_, "");
  ASSERT_TRUE(writer.ok()) << writer.error();
  for (int i = 0; i < 20; ++i) {
    sync_.pulse();
    cycle_->run_once();
  }

  expect_thousand_cycles_allocate_nothing([] {});
}

TEST_F(CycleAllocationEgm, ThousandCyclesWithTheEgmLinkAllocateNothing) {
  // The EgmRobot before each edge comes from the fake (its thread is not counted); the cycle
  // decodes it, moves the planned pose and encodes the EgmSensor.
  reach_running();
  const util::Result<std::unique_ptr<TelemetryWriter>> writer =
      TelemetryWriter::open(telemetry_, "");
  ASSERT_TRUE(writer.ok()) << writer.error();
  for (int i = 0; i < 20; ++i) {
    egm_robot_->send_now();
    sync_.pulse();
    cycle_->run_once();
  }
  expect_thousand_cycles_allocate_nothing([&] { egm_robot_->send_now(); });
  EXPECT_TRUE(egm_robot_->wait_for_replies(1000, 5s));
}

}  // namespace
}  // namespace contourd::runtime
