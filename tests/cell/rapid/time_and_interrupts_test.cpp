// Time, waits and interrupts: the baton (start and step return when the program waits; a wait is
// over only when step() finds it so), wake_time_s, WaitTime, ITimer (cyclic and \Single) with its
// TRAP running during WaitTime, during a host routine's wait and at statement boundaries, traps
// that do not nest, ISleep / IWatch / IDisable / IEnable / IDelete, and stop() from any wait.
#include <gtest/gtest.h>

#include <limits>

#include "rapid/errors.hpp"
#include "rapid_harness.hpp"

namespace contourd::cell::rapid {
namespace {

using testing::errnum;
using testing::module;
using testing::Program;
using testing::run_to_end;

TEST(RapidTime, WaitTimeHandsTheBatonBackUntilItsDeadline) {
  Program p;
  ASSERT_TRUE(p.load(
      module("  VAR num stage := 0;", "    stage := 1;\n    WaitTime 0.5;\n    stage := 2;")));
  p.engine.start(p.host);
  EXPECT_EQ(p.engine.phase(), Phase::waiting);
  EXPECT_EQ(p.num("stage"), 1.0f);
  ASSERT_TRUE(p.engine.wake_time_s().has_value());
  EXPECT_DOUBLE_EQ(*p.engine.wake_time_s(), 0.5);
  p.host.time_s = 0.4;
  EXPECT_FALSE(p.engine.step());
  EXPECT_EQ(p.num("stage"), 1.0f);
  p.host.time_s = 0.5;
  EXPECT_TRUE(p.engine.step());
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_EQ(p.num("stage"), 2.0f);
  EXPECT_FALSE(p.engine.step());
  EXPECT_FALSE(p.engine.wake_time_s().has_value());
}

TEST(RapidInterrupts, CyclicTimerTrapRunsDuringWaitTime) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum tick;
  VAR num ticks := 0;
  VAR num ticks_at_end := 0;
  VAR num last_intno := 0;
  VAR bool intno_is_tick := FALSE;
  TRAP on_tick
    ticks := ticks + 1;
    intno_is_tick := INTNO = tick;
  ENDTRAP)",
                            R"(
    CONNECT tick WITH on_tick;
    ITimer 0.2, tick;
    WaitTime 0.7;
    ticks_at_end := ticks;
    IDelete tick;
    WaitTime 1;)")));
  p.engine.start(p.host);
  ASSERT_TRUE(p.engine.wake_time_s().has_value());
  // The timer is earlier than WaitTime's end (0.2 as a num, ITimer's Time).
  EXPECT_DOUBLE_EQ(*p.engine.wake_time_s(), static_cast<double>(0.2f));
  p.run();
  EXPECT_EQ(p.engine.stop_message(), "Program ended: PROC main returned");
  EXPECT_EQ(p.num("ticks_at_end"), 3.0f);  // at 0.2, 0.4 and 0.6
  EXPECT_EQ(p.num("ticks"), 3.0f);         // none after IDelete
  EXPECT_TRUE(p.boolean("intno_is_tick"));
  EXPECT_NEAR(p.host.time_s, 1.7, 1e-6);
}

TEST(RapidInterrupts, SingleTimerFiresOnceAndTimersCanBeSetAgain) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum once;
  VAR num fired := 0;
  VAR num caught := 0;
  TRAP on_once
    fired := fired + 1;
  ENDTRAP)",
                            R"(
    CONNECT once WITH on_once;
    ITimer \Single, 0.05, once;
    WaitTime 1;
    ITimer \Single, 0.05, once;
    WaitTime 1;
    CONNECT once WITH on_once;
  ERROR
    caught := ERRNO;
    TRYNEXT;)")));
  p.run();
  EXPECT_EQ(p.num("fired"), 2.0f);
  EXPECT_EQ(p.num("caught"), errnum(ErrorCode::ERR_ALRDYCNT));
}

TEST(RapidInterrupts, UnconnectedTimerAndTooShortTimes) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum t;
  VAR num e{2};
  VAR num k := 0;
  TRAP on_t
  ENDTRAP)",
                            R"(
    k := 1;
    ITimer 1, t;
    CONNECT t WITH on_t;
    k := 2;
    ITimer 0.05, t;
  ERROR
    e{k} := ERRNO;
    TRYNEXT;)")));
  p.run();
  EXPECT_EQ(p.get("e").element(1)->as_num(), errnum(ErrorCode::ERR_UNKINO));
  EXPECT_EQ(p.get("e").element(2)->as_num(), errnum(ErrorCode::ERR_ARGVALERR));  // cyclic >= 0.1
}

TEST(RapidInterrupts, SleepLosesFiringsDisableHoldsThem) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum tick;
  VAR num ticks := 0;
  VAR num asleep := -1;
  VAR num awake := -1;
  VAR num disabled := -1;
  VAR num enabled := -1;
  TRAP on_tick
    ticks := ticks + 1;
  ENDTRAP)",
                            R"(
    CONNECT tick WITH on_tick;
    ITimer 0.5, tick;
    ISleep tick;
    WaitTime 1.2;
    asleep := ticks;
    IWatch tick;
    WaitTime 0.4;
    awake := ticks;
    IDisable;
    WaitTime 1.3;
    disabled := ticks;
    IEnable;
    enabled := ticks;
    IDelete tick;)")));
  p.run();
  EXPECT_EQ(p.engine.stop_message(), "Program ended: PROC main returned");
  EXPECT_EQ(p.num("asleep"), 0.0f);  // 0.5 and 1.0 lost
  EXPECT_EQ(p.num("awake"), 1.0f);   // 1.5
  EXPECT_EQ(p.num("disabled"), 1.0f);
  EXPECT_EQ(p.num("enabled"), 2.0f);  // held while disabled, served at the next statement
}

TEST(RapidInterrupts, TrapsDoNotNest) {
  Program p;
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum slow;
  VAR intnum fast;
  VAR string trail := "";
  TRAP on_slow
    trail := trail + "slow(";
    WaitTime 0.5;
    trail := trail + "]";
  ENDTRAP
  TRAP on_fast
    trail := trail + "fast ";
  ENDTRAP)",
                            R"(
    CONNECT slow WITH on_slow;
    CONNECT fast WITH on_fast;
    ITimer \Single, 0.1, slow;
    ITimer \Single, 0.2, fast;
    WaitTime 1;
    IDelete slow;
    IDelete fast;)")));
  p.run();
  // fast was due at 0.2, inside slow's trap: it runs when that trap has ended.
  EXPECT_EQ(p.string("trail"), "slow(]fast ");
}

/// A host instruction that waits until `flag` is set (or its \Time passes), as SocketReceive
/// waits for data; and one that takes time without waiting (as a real controller's statement).
struct WaitingWorld {
  bool flag = false;
  int waits = 0;
  int after_wait = 0;
  int stop_moves = 0;
  void add(Engine& e, testing::FakeHost& host) {
    e.add_instruction({"WaitFlag", {{"Time", "num", ParamSpec::Mode::in, true, false, 0}}, {}},
                      [this](Arguments& a, CallContext& c) {
                        ++waits;
                        const double limit = a.present("Time")
                                                 ? a.get("Time").as_num()
                                                 : std::numeric_limits<double>::infinity();
                        const auto r = c.wait([this] { return flag; }, c.host().now_s() + limit);
                        if (r == CallContext::Outcome::timed_out) {
                          c.raise(ErrorCode::ERR_SOCK_TIMEOUT, "no flag");
                        }
                        ++after_wait;
                      });
    e.add_instruction({"StopMove", {}, {}}, [this](Arguments&, CallContext&) { ++stop_moves; });
    e.add_instruction(
        {"Busy", {{"Time", "num", ParamSpec::Mode::in, false, false, 0}}, {}},
        [&host](Arguments& a, CallContext&) { host.time_s += a.get("Time").as_num(); });
  }
};

TEST(RapidInterrupts, TrapRunsDuringAHostRoutinesWaitAndCallsHostRoutines) {
  Program p;
  WaitingWorld world;
  world.add(p.engine, p.host);
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum tick;
  VAR num ticks := 0;
  VAR num done := 0;
  TRAP on_tick
    ticks := ticks + 1;
    StopMove;
  ENDTRAP)",
                            R"(
    CONNECT tick WITH on_tick;
    ITimer 0.1, tick;
    WaitFlag;
    done := 1;
    IDelete tick;)")));
  p.engine.start(p.host);
  ASSERT_EQ(p.engine.phase(), Phase::waiting);
  EXPECT_EQ(world.waits, 1);
  for (int i = 1; i <= 3; ++i) {
    p.host.time_s = 0.1 * i + 1e-6;
    EXPECT_TRUE(p.engine.step());  // the trap runs, the wait goes on
    EXPECT_EQ(p.engine.phase(), Phase::waiting);
  }
  EXPECT_EQ(p.num("ticks"), 3.0f);
  EXPECT_EQ(world.stop_moves, 3);
  EXPECT_EQ(world.after_wait, 0);
  EXPECT_EQ(p.num("done"), 0.0f);
  world.flag = true;
  EXPECT_TRUE(p.engine.step());
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_EQ(world.waits, 1);  // one call, one wait: the trap did not restart it
  EXPECT_EQ(world.after_wait, 1);
  EXPECT_EQ(p.num("done"), 1.0f);
}

TEST(RapidInterrupts, WaitWithoutDeadlineHasNoWakeTimeAndWaitsForItsCondition) {
  Program p;
  WaitingWorld world;
  world.add(p.engine, p.host);
  ASSERT_TRUE(p.load(module("  VAR num done := 0;", "    WaitFlag;\n    done := 1;")));
  p.engine.start(p.host);
  EXPECT_FALSE(p.engine.wake_time_s().has_value());
  p.host.time_s = 100;
  EXPECT_FALSE(p.engine.step());
  world.flag = true;
  EXPECT_TRUE(p.engine.step());
  EXPECT_EQ(p.num("done"), 1.0f);
}

TEST(RapidInterrupts, TimerDueWhileRunningFiresAtTheNextStatement) {
  Program p;
  WaitingWorld world;
  world.add(p.engine, p.host);
  ASSERT_TRUE(p.load(module(R"(
  VAR intnum tick;
  VAR string trail := "";
  TRAP on_tick
    trail := trail + "trap ";
  ENDTRAP)",
                            R"(
    CONNECT tick WITH on_tick;
    ITimer \Single, 0.5, tick;
    trail := trail + "a ";
    Busy 1;
    trail := trail + "b ";
    IDelete tick;)")));
  p.run();
  EXPECT_EQ(p.string("trail"), "a trap b ");
}

TEST(RapidInterrupts, HostWaitTimesOutIntoTheErrorHandler) {
  Program p;
  WaitingWorld world;
  world.add(p.engine, p.host);
  ASSERT_TRUE(p.load(module("  VAR num caught := 0;",
                            "    WaitFlag \\Time:=0.45;\n  ERROR\n    caught := ERRNO;\n"
                            "    TRYNEXT;")));
  p.engine.start(p.host);
  ASSERT_TRUE(p.engine.wake_time_s().has_value());
  EXPECT_NEAR(*p.engine.wake_time_s(), 0.45, 1e-6);
  p.run();
  EXPECT_EQ(p.num("caught"), errnum(ErrorCode::ERR_SOCK_TIMEOUT));
}

TEST(RapidStop, FromAHostRoutinesWaitRunsUndoAndEndsTheThread) {
  Program p;
  WaitingWorld world;
  world.add(p.engine, p.host);
  ASSERT_TRUE(p.load(module("  VAR num undone := 0;", "    WaitFlag;\n  UNDO\n    undone := 1;")));
  p.engine.start(p.host);
  ASSERT_EQ(p.engine.phase(), Phase::waiting);
  p.engine.stop();
  EXPECT_EQ(p.engine.phase(), Phase::stopped);
  EXPECT_EQ(world.after_wait, 0);  // the wait never returned
  EXPECT_EQ(p.num("undone"), 1.0f);
  p.engine.stop();  // twice is fine
}

TEST(RapidStop, DestructorStopsAWaitingProgramAndRestartWorks) {
  auto p = std::make_unique<Program>();
  WaitingWorld world;
  world.add(p->engine, p->host);
  ASSERT_TRUE(p->load(module("  VAR num runs := 0;", "    runs := runs + 1;\n    WaitFlag;")));
  p->engine.start(p->host);
  p->engine.stop();
  p->engine.start(p->host);  // PP to main: VAR data start again
  EXPECT_EQ(p->num("runs"), 1.0f);
  EXPECT_EQ(p->engine.phase(), Phase::waiting);
  p.reset();  // the engine's destructor ends the waiting program
  SUCCEED();
}

TEST(RapidTime, RunsAreDeterministic) {
  auto run = [] {
    Program p;
    EXPECT_TRUE(p.load(module(R"(
  VAR intnum tick;
  VAR intnum once;
  VAR string trail := "";
  TRAP on_tick
    trail := trail + "t";
  ENDTRAP
  TRAP on_once
    trail := trail + "O";
  ENDTRAP)",
                              R"(
    CONNECT tick WITH on_tick;
    CONNECT once WITH on_once;
    ITimer 0.3, tick;
    ITimer \Single, 0.9, once;
    FOR i FROM 1 TO 5 DO
      WaitTime 0.25;
      trail := trail + ValToStr(i);
    ENDFOR
    IDelete tick;)")));
    p.run();
    return p.string("trail");
  };
  const std::string first = run();
  // 0.25 1, 0.3 t, 0.5 2, 0.6 t, 0.75 3, then O before t: the times are nums, \Single's 0.9 is
  // 0.89999998 and three periods of 0.3 are 0.90000004; 1.0 4, 1.2 t, 1.25 5.
  EXPECT_EQ(first, "1t2t3Ot4t5");
  EXPECT_EQ(run(), first);
}

}  // namespace
}  // namespace contourd::cell::rapid
