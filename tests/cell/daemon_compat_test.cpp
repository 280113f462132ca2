// The cell and the daemon agree without talking to each other: config/cell-contourd.yaml (the
// daemon's config for the virtual cell) and config/cell-contourd-paper.yaml (the same with
// prediction off) load with the daemon's own loader and match the tool's sensors and the paper
// preset's timing, and the daemon's own IIO reader, pointed at the cell's sysfs tree, reads back
// the joint positions the cell encoded.
#include <gtest/gtest.h>

#include <memory>
#include <variant>

#include <cmath>
#include <span>
#include <stdexcept>

#include "cell_fixture.hpp"
#include "contourd/cell/sim/adc.hpp"
#include "contourd/cell/sim/motion_model.hpp"
#include "contourd/cell/sim/sysfs_writer.hpp"
#include "contourd/config/loader.hpp"
#include "contourd/io/iio_tool_sensors.hpp"
#include "rapid_controller.hpp"

namespace contourd::cell {
namespace {

config::Config load_config(const char* file) {
  const config::LoadResult daemon = config::load_file(test::source_path(file));
  if (!daemon.ok()) ADD_FAILURE() << file << ": " << daemon.message();
  return daemon.ok() ? *daemon.config : config::Config{};
}

config::Config cell_daemon_config() { return load_config("config/cell-contourd.yaml"); }

/// A configuration's text after its header comment (up to the first blank line).
std::string body_of(const char* file) {
  const std::string text = test::read_text(test::source_path(file));
  const std::string body = text.substr(text.find("\n\n") + 2);
  return body.substr(0, body.find_last_not_of('\n') + 1);
}

TEST(DaemonCompat, TheCellConfigIsThePapersWithThePredictiveModeOn) {
  const config::Config c = cell_daemon_config();
  const config::Config paper = load_config("config/cell-contourd-paper.yaml");
  EXPECT_TRUE(c.prediction.enabled);
  EXPECT_EQ(c.prediction.lag_source, control::LagSource::robot);
  EXPECT_FALSE(paper.prediction.enabled);
  // Line for line the paper's, with the prediction block added to the control section.
  std::string text = body_of("config/cell-contourd.yaml");
  const std::size_t from = text.find("  # The predictive mode");
  const std::size_t to = text.find("\n  dz:\n");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.erase(from, to + 1 - from);
  EXPECT_EQ(text, body_of("config/cell-contourd-paper.yaml"));
}

TEST(DaemonCompat, DaemonConfigForTheCellMatchesTheToolAndTheTiming) {
  const config::Config c = cell_daemon_config();
  const ToolModel tool = test::shipped_tool();
  const CellPreset paper = test::shipped_preset("paper");

  EXPECT_EQ(c.sync.source, config::SyncSource::robot);
  EXPECT_EQ(c.robot.host, "127.0.0.1");
  EXPECT_EQ(c.sensors.device, adc_device_name);
  EXPECT_DOUBLE_EQ(c.cycle.period_s, paper.robot.cycle_s);
  EXPECT_DOUBLE_EQ(c.cycle.sync_delay_s, paper.lockstep.sensor_read_s);
  // The daemon's two-point line gives back the joint position the cell encoded.
  struct Axis {
    const io::IioChannelOptions& daemon;
    const AdcChannelParams& cell;
  };
  for (const Axis& a :
       {Axis{c.sensors.dz, tool.sensors.dz}, Axis{c.sensors.theta_x, tool.sensors.theta_x},
        Axis{c.sensors.theta_y, tool.sensors.theta_y}}) {
    EXPECT_EQ(a.daemon.index, a.cell.index);
    const auto& p = a.daemon.calibration;
    for (const double value : {-5.0, 0.0, 3.0}) {
      const double mV = a.cell.mid_mV + a.cell.mV_per_unit * value;
      const double back =
          p[0].value + (mV - p[0].mV) * (p[1].value - p[0].value) / (p[1].mV - p[0].mV);
      EXPECT_NEAR(back, value, 1e-9) << "channel " << a.cell.index;
    }
  }
  // Any reading within the tool's travel is inside the daemon's fault limits.
  EXPECT_GT(c.sensors.dz_range_mm, tool.tool.stroke_mm);
  EXPECT_GT(c.sensors.theta_range_deg, tool.tool.angle_range_deg);
}

/// The shipped RAPID module's CONSTs, read by loading it as the cell does.
class ShippedModule : private ProgramOutput {
 public:
  ShippedModule() : motion_(test::shipped_preset("paper").robot, 0.001, Pose{}, 1) {
    ControllerSetup setup;
    setup.module_path = test::source_path("rapid/ContourServer.mod");
    setup.log = nullptr;
    auto loaded = RapidController::load(setup, motion_, *this, [] { return 0.0; });
    if (!loaded.ok()) throw std::runtime_error(loaded.error());
    controller_ = loaded.take();
  }
  double constant(const std::string& name) const {
    const rapid::Value* v = controller_->engine().data(name);
    if (v == nullptr) throw std::runtime_error("no CONST " + name + " in the module");
    return v->as_num();
  }

 private:
  void transmit(std::span<const std::byte>) override {}
  void close_client() override {}
  MotionModel motion_;
  std::unique_ptr<RapidController> controller_;
};

// Every step the daemon may send is one the robot accepts: its clamps stay inside the module's
// limits at the configuration's own cycle, for each shipped cell configuration.
TEST(DaemonCompat, TheDaemonsClampsStayInsideTheModulesLimits) {
  const ShippedModule module;
  for (const char* file :
       {"config/cell-contourd.yaml", "config/cell-contourd-paper.yaml",
        "config/cell-contourd-fast.yaml", "config/cell-contourd-fast-predictive.yaml"}) {
    const config::LoadResult r = config::load_file(test::source_path(file));
    ASSERT_TRUE(r.ok()) << r.message();
    const config::Config& c = *r.config;
    const double t = c.cycle.period_s;
    EXPECT_GE(t, module.constant("MOVE_TIME_MIN_S")) << file;
    EXPECT_LE(t, module.constant("MOVE_TIME_MAX_S")) << file;
    EXPECT_LE(c.safety.max_step_mm, module.constant("MAX_STEP_MM")) << file;
    EXPECT_LE(c.safety.max_step_mm, module.constant("MAX_SPEED_MM_S") * t * (1 + 1e-6)) << file;
    EXPECT_LE(c.safety.max_rotation_step_deg, module.constant("MAX_ROTATION_STEP_DEG")) << file;
    // Both axes at their clamp at once.
    EXPECT_LE(std::sqrt(2.0) * c.safety.max_rotation_step_deg,
              module.constant("MAX_ROTATION_SPEED_DEG_S") * t)
        << file;
    EXPECT_LE(c.sensors.dz_range_mm, module.constant("DZ_RANGE_MM")) << file;
  }
}

TEST(DaemonCompat, StepTestConfigsAreACellConfigWithATestSignal) {
  struct Step {
    const char* file;
    config::TestAxis axis;
    double amplitude;
    const char* base;  ///< the configuration it adds the test signal to
  };
  const char* paper = "config/cell-contourd-paper.yaml";
  for (const Step& s :
       {Step{"config/cell-step-dz.yaml", config::TestAxis::dz, 4.0, paper},
        Step{"config/cell-step-theta-x.yaml", config::TestAxis::theta_x, 6.0, paper},
        Step{"config/cell-step-theta-y.yaml", config::TestAxis::theta_y, 6.0, paper},
        Step{"config/cell-step-dz-predictive.yaml", config::TestAxis::dz, 4.0,
             "config/cell-contourd.yaml"},
        Step{"config/cell-step-theta-x-predictive.yaml", config::TestAxis::theta_x, 6.0,
             "config/cell-contourd.yaml"},
        Step{"config/cell-step-theta-y-predictive.yaml", config::TestAxis::theta_y, 6.0,
             "config/cell-contourd.yaml"}}) {
    const config::Config base = load_config(s.base);
    const config::LoadResult r = config::load_file(test::source_path(s.file));
    ASSERT_TRUE(r.ok()) << r.message();
    const config::Config& c = *r.config;
    EXPECT_EQ(c.test_signal.axis, s.axis) << s.file;
    EXPECT_EQ(c.test_signal.amplitude, s.amplitude) << s.file;
    EXPECT_EQ(c.test_signal.frequency_hz, 0.1) << s.file;
    // 50 % of the tool's range (src/cell/presets/tool.yaml).
    const ToolModel tool = test::shipped_tool();
    const double range =
        s.axis == config::TestAxis::dz ? tool.tool.stroke_mm : tool.tool.angle_range_deg;
    EXPECT_DOUBLE_EQ(s.amplitude, 0.5 * range) << s.file;
    // Everything else as in its base: the base's text after the header comment.
    const std::string text = test::read_text(test::source_path(s.file));
    EXPECT_NE(text.find(body_of(s.base)), std::string::npos)
        << s.file << " no longer contains " << s.base;
    EXPECT_EQ(c.prediction, base.prediction) << s.file;
    EXPECT_EQ(c.cycle.period_s, base.cycle.period_s);
    EXPECT_EQ(c.sync.source, base.sync.source);
    EXPECT_EQ(c.control.dz.P, base.control.dz.P);
    EXPECT_EQ(c.control.theta_x.P, base.control.theta_x.P);
    EXPECT_EQ(c.sensors.dz.calibration[1].mV, base.sensors.dz.calibration[1].mV);
    EXPECT_EQ(c.sensors.theta_y.calibration[0].value, base.sensors.theta_y.calibration[0].value);
    EXPECT_EQ(c.robot.host, base.robot.host);
  }
}

TEST(DaemonCompat, TheDaemonsIioReaderReadsTheCellsSensors) {
  test::TempDir dir;
  config::SensorsConfig sensors = cell_daemon_config().sensors;
  sensors.sysfs_root = dir.file("sysfs");
  SensorParams params = test::shipped_tool().sensors;
  params.noise_counts_rms = 0.0;
  auto created = SysfsWriter::create(sensors.sysfs_root, params);
  ASSERT_TRUE(created.ok()) << created.error();
  const std::unique_ptr<SysfsWriter> writer = created.take();
  Adc adc(params, 1);
  const JointPositions joints{-3.2, 4.5, -7.25};
  ASSERT_TRUE(writer->write(adc.sample(joints)));

  util::Result<std::unique_ptr<io::IioToolSensors>> opened = io::IioToolSensors::open(sensors);
  ASSERT_TRUE(opened.ok()) << opened.error();
  const std::unique_ptr<io::IioToolSensors> sensors_device = opened.take();
  io::IioToolSensors& reader = *sensors_device;
  const io::SensorRead r = reader.read();
  ASSERT_EQ(r.fault, io::SensorFault::none);
  // Within half a count: 0.81 mV = 0.0054 mm or 0.0081 deg.
  EXPECT_NEAR(r.reading.dz_mm, joints.dz_mm, 0.5 * params.scale_mV() / 150.0);
  EXPECT_NEAR(r.reading.theta_x_deg, joints.theta_x_deg, 0.5 * params.scale_mV() / 100.0);
  EXPECT_NEAR(r.reading.theta_y_deg, joints.theta_y_deg, 0.5 * params.scale_mV() / 100.0);
}

}  // namespace
}  // namespace contourd::cell
