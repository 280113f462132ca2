// The cycle in-process, driven edge by edge through the GPIO-like FakeSync: the order of work,
// fault latching with STOP, and reset.
#include "contourd/runtime/cycle.hpp"

#include <gtest/gtest.h>

#include "cycle_rig.hpp"

namespace contourd::runtime {
namespace {

TEST_F(CycleRig, OneCommandPerSyncEdgeWithMotionOnceRunning) {
  reach_running();
  const std::size_t before = robot_.command_count();
  for (int i = 0; i < 10; ++i) {
    const TelemetryRecord r = pulse_cycle();
    EXPECT_TRUE(r.motion);
    EXPECT_EQ(r.fault, Fault::none);
    EXPECT_GE(r.late_us, 0);
  }
  ASSERT_TRUE(robot_.wait_for_commands(before + 10, 2s));
  const auto cmds = robot_.commands();
  EXPECT_EQ(cmds.back().frame.flags, protocol::flag_motion);
  EXPECT_NEAR(cmds.back().frame.move_time_s, 0.02, 1e-7);
}

TEST_F(CycleRig, BurstOfEdgesLatchesAFaultAndSendsStop) {
  reach_running();
  sync_.burst(3, util::seconds_to_ns(0.0001));
  cycle_->run_once();
  EXPECT_EQ(cycle_->state(), State::fault);
  EXPECT_EQ(cycle_->latched_fault(), Fault::sync_burst);
  ASSERT_TRUE(robot_.wait_for_commands(robot_.command_count(), 1s));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(robot_.commands().back().frame.flags, protocol::flag_stop);
  bool logged = false;
  for (const auto& l : logs())
    logged |=
        l.find("fault latched") != std::string::npos && l.find("sync_burst") != std::string::npos;
  EXPECT_TRUE(logged);
  // Latched: clean edges do not clear it, and nothing moves.
  for (int i = 0; i < 5; ++i) {
    const TelemetryRecord r = pulse_cycle();
    EXPECT_EQ(r.fault, Fault::sync_burst);
    EXPECT_FALSE(r.motion);
  }
  // A deliberate reset does (stick in neutral, cause gone), then neutral starts motion again.
  inputs_.reset_request.store(true);
  EXPECT_EQ(pulse_cycle().state, State::ready);
  EXPECT_EQ(pulse_cycle().state, State::running);
}

TEST_F(CycleRig, ProgressTellsASupervisorEveryCycleItsStateAndItsLatchedFault) {
  const CycleProgress& p = cycle_->progress();
  EXPECT_EQ(p.heartbeat.load(), 0u) << "not started";
  reach_running();
  const std::uint64_t cycles = p.cycles.load();
  const std::uint64_t synced = p.synced_cycles.load();
  const std::uint64_t beats = p.heartbeat.load();
  EXPECT_GT(cycles, 0u);
  EXPECT_EQ(p.state.load(), State::running);
  EXPECT_EQ(p.fault.load(), Fault::none);
  for (int i = 0; i < 5; ++i) pulse_cycle();
  EXPECT_EQ(p.cycles.load(), cycles + 5);
  EXPECT_EQ(p.synced_cycles.load(), synced + 5);
  EXPECT_GE(p.heartbeat.load(), beats + 5);
  sync_.burst(3, util::seconds_to_ns(0.0001));
  cycle_->run_once();
  EXPECT_EQ(p.state.load(), State::fault);
  EXPECT_EQ(p.fault.load(), Fault::sync_burst);
  EXPECT_EQ(p.cycles.load(), cycles + 6);
}

TEST_F(CycleRig, DeflectedStickAtStartDoesNotJumpStart) {
  io::JoystickState s;
  s.connected = true;
  s.generation = 1;
  s.jx = 0.8;
  joystick_.set(s);
  for (int i = 0; i < 10; ++i) EXPECT_NE(pulse_cycle().state, State::running);
  s.jx = 0.0;
  joystick_.set(s);
  pulse_cycle();
  EXPECT_EQ(cycle_->state(), State::running);
}

TEST_F(CycleRig, NewGainsApplyAtTheCycleBoundary) {
  reach_running();
  tree_.set_raw(0, 0, 1600);  // dz = +1 mm
  EXPECT_NEAR(pulse_cycle().ddz_mm, 0.3, 1e-5);
  ReloadableSettings next{cfg_.control, cfg_.motion};
  next.gains.dz.P = 0.9;
  inputs_.settings.write(next);
  const TelemetryRecord r = pulse_cycle();
  EXPECT_NEAR(r.ddz_mm, 0.9, 1e-5);
  EXPECT_EQ(r.state, State::running) << "the same mode: motion goes on";
}

TEST_F(CycleRig, AReloadedModeTakesEffectThroughReadyWithTheStickInNeutral) {
  cfg_.motion.mode = control::Mode::shared;
  build();
  reach_running();
  io::JoystickState held;  // the operator pushes the stick and holds the enabling button
  held.connected = true;
  held.generation = 1;
  held.jx = 0.8;
  held.enable = true;
  joystick_.set(held);
  ASSERT_TRUE(pulse_cycle().motion);

  ReloadableSettings next{cfg_.control, cfg_.motion};
  next.motion.mode = control::Mode::programmed;
  inputs_.settings.write(next);
  TelemetryRecord r = pulse_cycle();
  EXPECT_EQ(r.state, State::ready);
  EXPECT_FALSE(r.motion) << "no motion on the cycle the mode changes";
  EXPECT_EQ(r.mode, control::Mode::programmed);
  EXPECT_EQ(cycle_->mode(), control::Mode::programmed);
  for (int i = 0; i < 5; ++i) {  // still deflected: the robot holds
    r = pulse_cycle();
    EXPECT_EQ(r.state, State::ready) << i;
    EXPECT_FALSE(r.motion) << i;
  }
  io::JoystickState neutral = held;
  neutral.jx = 0.0;
  neutral.enable = false;  // in programmed mode the button is a stop: released = go
  joystick_.set(neutral);
  EXPECT_EQ(pulse_cycle().state, State::running);
  r = pulse_cycle();
  EXPECT_TRUE(r.motion);
  EXPECT_GT(r.speed_mm_s, 0.0) << "the programmed direction and speed now drive the tool";
  bool logged = false;
  for (const auto& l : logs()) logged |= l.find("mode now programmed") != std::string::npos;
  EXPECT_TRUE(logged);
}

}  // namespace
}  // namespace contourd::runtime

namespace contourd::runtime {
namespace {

TEST_F(CycleRig, TestSignalIsASquareWaveSetPointStartingHigh) {
  cfg_.test_signal.axis = config::TestAxis::dz;
  cfg_.test_signal.amplitude = 2.0;
  cfg_.test_signal.frequency_hz = 5.0;  // 100 ms high, 100 ms low
  build();
  reach_running();
  const TelemetryRecord first = pulse_cycle();
  EXPECT_DOUBLE_EQ(first.setpoint_dz_mm, 2.0);
  EXPECT_NEAR(first.ddz_mm, 0.3 * (0.0 - 2.0), 1e-5);  // P * (reading - set point)
  EXPECT_DOUBLE_EQ(first.setpoint_theta_x_deg, 0.0);
  bool saw_low = false, back_high = false;
  for (int i = 0; i < 60; ++i) {
    std::this_thread::sleep_for(5ms);
    const TelemetryRecord r = pulse_cycle();
    EXPECT_TRUE(r.setpoint_dz_mm == 2.0 || r.setpoint_dz_mm == -2.0) << r.setpoint_dz_mm;
    if (r.setpoint_dz_mm == -2.0) saw_low = true;
    if (saw_low && r.setpoint_dz_mm == 2.0) back_high = true;
  }
  EXPECT_TRUE(saw_low);
  EXPECT_TRUE(back_high);
}

}  // namespace
}  // namespace contourd::runtime
