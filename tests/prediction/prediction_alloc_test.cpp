// The predictive mode runs on the cycle thread: SurfaceFit, ToolPredictor and the law's
// predictive step must not touch the heap. Its own executable (allocation_counter.hpp replaces
// malloc and friends).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "contourd/control/control_law.hpp"
#include "contourd/prediction/surface_fit.hpp"
#include "contourd/prediction/tool_predictor.hpp"

namespace contourd::prediction {
namespace {

using fakes::heap::allocations;
using fakes::heap::counting;
using fakes::heap::frees;

using control::AxisGains;
using control::ControlInput;
using control::ControlLaw;
using control::ControlOutput;
using control::Mode;
using control::MotionParams;
using control::PidParams;

TEST(SurfaceFitAlloc, CountingWorks) {
  counting = true;
  allocations = 0;
  ::operator delete(::operator new(16));
  counting = false;
  EXPECT_EQ(allocations, 1u);
}

TEST(SurfaceFitAlloc, NoHeapCallInAThousandSamplesAndPredictions) {
  SurfaceFit fit;
  double checksum = 0.0;
  allocations = 0;
  frees = 0;
  counting = true;
  for (int i = 0; i < 1000; ++i) {
    const double x = 0.5 * i;
    fit.add(SurfaceSample{Vec3(x, 0.0, 0.01 * x * x), Vec3(-0.02 * x, 0.0, 1.0).normalized()});
    const SurfacePrediction p =
        fit.predict(Vec3(x, 0.0, 0.01 * x * x), Vec3::UnitX(), Vec3::UnitZ(), 10.0);
    checksum += p.height_mm;
  }
  counting = false;
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(frees, 0u);
  EXPECT_NE(checksum, 0.0);  // the work was done
}

TEST(ToolPredictorAlloc, NoHeapCallInAThousandCyclesOfThePredictiveLaw) {
  PredictionParams params;
  params.enabled = true;
  params.lag_source = LagSource::robot;  // measured from the path frames below
  params.tool_stroke_mm = 50.0;          // the readings below (up to 5 mm) far from its end stops
  AxisGains gains;
  for (PidParams* k : {&gains.dz, &gains.theta_x, &gains.theta_y}) {
    k->P = 0.1;
    k->output_limit = 3.0;
  }
  MotionParams motion;
  motion.mode = Mode::programmed;
  ToolPredictor predictor(params);  // constructed before counting: start-up may allocate
  ControlLaw law(gains, motion, 0.1, params);
  const Mat3 down = rot_x(deg_to_rad(180.0));
  int predicted = 0;
  allocations = 0;
  frees = 0;
  counting = true;
  predictor.robot_target(0, Vec3(0, 0, 5), down, 0.0);
  for (int k = 1; k <= 1000; ++k) {
    const double t = 0.1 * k;
    // A level floor at z = 0 under a robot that executes the commanded path 0.3 s late: the
    // shaft reaches down to it from the executed mid point.
    ChainPose executed;
    predictor.chain().at(t - 0.3, executed);
    const double dz = executed.mid_mm.z();
    predictor.observe(dz, 0.0, 0.0, t);
    ControlInput in{0.0, 0.0, false, dz, 0.0, 0.0, predictor.predict(Vec3(5, 0, 0)).readings()};
    const ControlOutput out = law.step(in);
    predicted += out.predicted ? 1 : 0;
    const auto seq = static_cast<std::uint32_t>(k);
    predictor.command_sent(seq,
                           ChainStep{out.ddx_mm, out.ddy_mm, out.ddz_mm, out.dz_mm,
                                     out.dtheta_x_deg, out.dtheta_y_deg, true},
                           t);
    // The status: the target after it, the TCP of its tool (the extension it was sent with).
    const ChainPose& end = predictor.chain().end();
    predictor.robot_target(seq, end.mid_mm + end.rot * Vec3(0, 0, out.dz_mm), end.rot, t);
    // The path frame: the planner 0.3 s behind, its TCP that of the newest tool.
    ChainPose planned;
    predictor.chain().at(t - 0.3, planned);
    predictor.robot_path(seq, planned.mid_mm + planned.rot * Vec3(0, 0, out.dz_mm), planned.rot, t);
  }
  counting = false;
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(frees, 0u);
  // Both the predictive step and its fallback ran. This synthetic 10 Hz loop (3 cycles of lag,
  // no noise) is not stable: the tool oscillates about the floor by a growing millimetre or two
  // (with the earlier predictor too, once its statuses carry the TCP they describe), and once
  // the heights are no smooth surface the fit refuses them and the paper's law runs.
  EXPECT_GT(predicted, 500);
  EXPECT_LT(predicted, 1000);
  EXPECT_NEAR(predictor.lag_s(), 0.3, 1e-6);  // measured
}

}  // namespace
}  // namespace contourd::prediction
