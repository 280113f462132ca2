// The cell's parameter files: the shipped presets and tool load, and their mistakes are reported
// with file:line:column.
#include <gtest/gtest.h>

#include "cell_fixture.hpp"
#include "contourd/cell/sim/adc.hpp"
#include "contourd/cell/sim/cell_params.hpp"

namespace contourd::cell {
namespace {

using test::TempDir;

TEST(CellParams, ShippedPresetsLoad) {
  const CellPreset paper = test::shipped_preset("paper");
  EXPECT_EQ(paper.robot.cycle_s, 0.150);
  EXPECT_EQ(paper.robot.lookahead_moves, 3);
  EXPECT_EQ(paper.robot.move_time_jitter_s, 0.040);
  EXPECT_EQ(paper.robot.interface, RobotInterface::socket);
  const CellPreset fast = test::shipped_preset("fast");
  EXPECT_EQ(fast.robot.cycle_s, 0.020);
  EXPECT_EQ(fast.robot.interface, RobotInterface::socket);
  EXPECT_LT(fast.lockstep.command_arrival_s, fast.robot.cycle_s);
  const CellPreset egm = test::shipped_preset("egm");
  EXPECT_EQ(egm.robot.cycle_s, 0.004);
  EXPECT_EQ(egm.robot.interface, RobotInterface::egm);
}

TEST(CellParams, ShippedToolLoads) {
  const ToolModel t = test::shipped_tool();
  EXPECT_EQ(t.tool.stroke_mm, 8.0);
  EXPECT_EQ(t.tool.angle_range_deg, 12.0);
  EXPECT_EQ(t.sensors.adc_bits, 12);
  EXPECT_DOUBLE_EQ(t.sensors.scale_mV(), 3300.0 / 4096.0);
  EXPECT_EQ(t.sensors.max_count(), 4095);
}

std::string errors_of(const std::string& text, bool preset) {
  TempDir dir;
  const std::string path = dir.write("p.yaml", text);
  std::string e = preset ? load_preset(path).error() : load_tool_model(path).error();
  for (std::size_t at; (at = e.find(path)) != std::string::npos;) e.replace(at, path.size(), "F");
  return e;
}

std::string shipped_text(const std::string& name) {
  return test::read_text(test::source_path("src/cell/presets/" + name));
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CellParams, RejectsInconsistentPresets) {
  const std::string paper = shipped_text("paper.yaml");
  const std::string bad = replace(paper, "command_arrival_s: 0.012", "command_arrival_s: 0.005");
  const std::string e = errors_of(bad, true);
  EXPECT_NE(e.find(": lockstep.command_arrival_s: must be more than sensor_read_s (0.01 s): the "
                   "daemon sends after it has read the sensors"),
            std::string::npos)
      << e;
  const std::string typo = replace(paper, "lookahead_moves:", "look_ahead_moves:");
  const std::string e2 = errors_of(typo, true);
  EXPECT_NE(e2.find(": robot.lookahead_moves: required key is missing"), std::string::npos) << e2;
  EXPECT_NE(e2.find(": robot.look_ahead_moves: unknown key; allowed keys: interface, cycle_s, "
                    "lookahead_moves, move_time_jitter_s, servo_lag"),
            std::string::npos)
      << e2;
}

TEST(CellParams, RejectsAnAdcSpanThatCannotMeasureTheStroke) {
  const std::string tool = shipped_text("tool.yaml");
  const std::string bad = replace(tool, "mV_per_unit: 150.0", "mV_per_unit: 250.0");
  const std::string e = errors_of(bad, false);
  EXPECT_NE(e.find(": sensors.channels.dz: over the joint range +-8 mm the output spans -350 to "
                   "3650 mV, outside the ADC input 0 to 3300 mV"),
            std::string::npos)
      << e;
}

TEST(CellParams, CalibrationPointsInvertTheChannelMap) {
  const AdcChannelParams reversed{2, 1650.0, -100.0};
  const auto p = calibration_points(reversed, 12.0);
  EXPECT_DOUBLE_EQ(p[0][0], 2850.0);
  EXPECT_DOUBLE_EQ(p[0][1], -12.0);
  EXPECT_DOUBLE_EQ(p[1][0], 450.0);
  EXPECT_DOUBLE_EQ(p[1][1], 12.0);
}

}  // namespace
}  // namespace contourd::cell
