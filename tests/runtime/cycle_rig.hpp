#pragma once
// CycleRig: the cycle in-process against real device code on fakes: IIO sensors on a sysfs
// tree, the Asio link to the fake robot over TCP (echoing each command with a status frame) or,
// constructed with RobotInterface::egm, the EGM link to a FakeEgmRobot over UDP (an EgmRobot
// before each cycle, its poses following the references), the GPIO-like FakeSync driven edge by
// edge, and a FakeJoystick.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "contourd/io/asio_robot_link.hpp"
#include "contourd/io/egm_robot_link.hpp"
#include "contourd/io/iio_tool_sensors.hpp"
#include "contourd/runtime/cycle.hpp"
#include "contourd/runtime/egm_target.hpp"
#include "fake_egm_robot.hpp"
#include "fake_joystick.hpp"
#include "fake_robot_server.hpp"
#include "fake_sync.hpp"
#include "sysfs_tree.hpp"

namespace contourd::runtime {

using namespace std::chrono_literals;

class CycleRig : public ::testing::Test {
 protected:
  explicit CycleRig(config::RobotInterface interface = config::RobotInterface::socket)
      : sync_(util::seconds_to_ns(0.0008)) {
    if (interface == config::RobotInterface::egm) {
      egm_robot_ = std::make_unique<fakes::FakeEgmRobot>();
      egm_robot_->follow(true);
      cfg_.robot.interface = interface;
    }
    configure();
  }

  /// Tests adjust cfg_ and call build() again before the first cycle.
  void configure() {
    tree_.add_device(0, "adc");
    tree_.set_scale(0, "1.0");
    for (unsigned ch = 0; ch < 3; ++ch) tree_.set_raw(0, ch, 1500);
    robot_.echo_commands();
    cfg_.cycle.period_s = 0.02;
    cfg_.cycle.sync_delay_s = 0.001;
    cfg_.cycle.overrun_fault_streak = 100000;  // timing on this machine is not under test
    cfg_.sync.timeout_s = 0.2;
    cfg_.motion.mode = control::Mode::programmed;
    for (control::PidParams* k : {&cfg_.control.dz, &cfg_.control.theta_x, &cfg_.control.theta_y}) {
      k->P = 0.3;
      k->output_limit = 2;
    }
    cfg_.sensors.sysfs_root = tree_.root();
    cfg_.sensors.device = "adc";
    cfg_.sensors.stuck_after_s = 1000;
    cfg_.sensors.dz.index = 0;
    cfg_.sensors.theta_x.index = 1;
    cfg_.sensors.theta_y.index = 2;
    for (io::IioChannelOptions* c :
         {&cfg_.sensors.dz, &cfg_.sensors.theta_x, &cfg_.sensors.theta_y}) {
      c->calibration = {io::IioCalibrationPoint{0, -15}, io::IioCalibrationPoint{3000, 15}};
    }
    cfg_.robot.host = "127.0.0.1";
    cfg_.robot.port = robot_.port();
    cfg_.robot.egm.host = "127.0.0.1";
    cfg_.robot.egm.port = 0;  // the kernel picks one
    cfg_.robot.egm.timeout_s = 0.1;
    build();
  }

  void build() {
    cycle_.reset();
    link_.reset();
    util::Result<std::unique_ptr<io::IioToolSensors>> sensors =
        io::IioToolSensors::open(cfg_.sensors);
    ASSERT_TRUE(sensors.ok()) << sensors.error();
    sensors_ = sensors.take();
    if (egm_robot_) {
      util::Result<std::unique_ptr<io::EgmRobotLink>> link =
          io::EgmRobotLink::open(cfg_.robot.egm, egm_model_);
      ASSERT_TRUE(link.ok()) << link.error();
      std::unique_ptr<io::EgmRobotLink> egm = link.take();
      egm_robot_->set_target_port(egm->local_port());
      link_ = std::move(egm);
    } else {
      util::Result<std::unique_ptr<io::AsioRobotLink>> link = io::AsioRobotLink::open(cfg_.robot);
      ASSERT_TRUE(link.ok()) << link.error();
      link_ = link.take();
    }
    cycle_ = std::make_unique<Cycle>(cfg_, CycleDevices{sync_, *sensors_, joystick_, *link_},
                                     telemetry_, inputs_, false);
  }

  /// One edge, one cycle (with EGM, an EgmRobot first unless the robot is silenced); returns
  /// that cycle's telemetry record.
  TelemetryRecord pulse_cycle() {
    if (egm_robot_ && egm_streaming_) egm_robot_->send_now();
    sync_.pulse();
    cycle_->run_once();
    TelemetryRecord r, last;
    while (telemetry_.pop(r)) last = r;
    return last;
  }

  /// Running, and the fake robot has accepted this link's connection and answered it: the
  /// kernel completes a connect before the server thread accepts it, and on a busy machine the
  /// cycle can reach `running` first (a fault injected then would miss the link).
  void reach_running() {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while ((cycle_->state() != State::running || link_->stats().status_frames == 0) &&
           std::chrono::steady_clock::now() < deadline) {
      pulse_cycle();
      if (cycle_->state() == State::running && link_->stats().status_frames == 0) {
        std::this_thread::sleep_for(1ms);
      }
    }
    ASSERT_EQ(cycle_->state(), State::running);
    ASSERT_GT(link_->stats().status_frames, 0u) << "the fake robot never answered this link";
  }

  /// The detecting cycle's record and the log for a fault that has just latched: the fault named
  /// in the row and in one log line, no MOTION, no speed.
  void expect_fault_recorded(Fault expected, const TelemetryRecord& r) {
    ASSERT_EQ(cycle_->state(), State::fault) << "no fault latched";
    EXPECT_EQ(cycle_->latched_fault(), expected)
        << to_string(cycle_->latched_fault()) << " instead of " << to_string(expected);
    EXPECT_EQ(r.fault, expected) << "telemetry row marked";
    EXPECT_EQ(r.state, State::fault);
    EXPECT_FALSE(r.motion) << "no MOTION in the detecting cycle";
    EXPECT_EQ(r.speed_mm_s, 0.0);
    bool logged = false;
    for (const std::string& line : logs()) {
      logged |= line.find("fault latched") != std::string::npos &&
                line.find(to_string(expected)) != std::string::npos;
    }
    EXPECT_TRUE(logged) << "one log line names the cause";
  }

  std::vector<std::string> logs() {
    std::vector<std::string> out;
    LogEvent e;
    while (telemetry_.pop(e)) out.emplace_back(e.text.data());
    return out;
  }

  fakes::SysfsTree tree_;
  fakes::FakeRobotServer robot_;
  runtime::EgmTarget egm_model_;
  std::unique_ptr<fakes::FakeEgmRobot> egm_robot_;  // with RobotInterface::egm
  bool egm_streaming_ = true;                       // false: the EGM robot falls silent
  fakes::FakeSync sync_;
  fakes::FakeJoystick joystick_;
  config::Config cfg_;
  std::unique_ptr<io::IioToolSensors> sensors_;
  std::unique_ptr<io::RobotLink> link_;
  TelemetryChannel telemetry_{1024};
  CycleInputs inputs_;
  std::unique_ptr<Cycle> cycle_;
};

}  // namespace contourd::runtime
