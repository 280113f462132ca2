// How a run ends (include/contourd/cell/sim/run_end.hpp): which edge is the far end of a traverse,
// and which end completes which plan; and the truth span's counts and extremes (step_truth.hpp).
#include <gtest/gtest.h>

#include "cell_fixture.hpp"
#include "contourd/cell/sim/run_end.hpp"
#include "contourd/cell/sim/step_truth.hpp"
#include "contourd/cell/sim/surface.hpp"

namespace contourd::cell {
namespace {

Surface paper() { return Surface(test::paper_object()); }  // x 0..500, y 0..70

TEST(RunEnd, TheFarEdgeIsWhereTheTraverseLeavesTheSurface) {
  const Surface s = paper();
  const std::array<double, 2> start{60.0, 35.0};
  EXPECT_EQ(far_edge(s, start, std::array<double, 2>{1.0, 0.0}), SurfaceEdge::x_max);
  EXPECT_EQ(far_edge(s, start, std::array<double, 2>{-1.0, 0.0}), SurfaceEdge::x_min);
  EXPECT_EQ(far_edge(s, start, std::array<double, 2>{0.0, 1.0}), SurfaceEdge::y_max);
  EXPECT_EQ(far_edge(s, start, std::array<double, 2>{0.0, -2.0}), SurfaceEdge::y_min);
  // 10 deg off the axis on a 70 mm wide object: the side comes first (35 / tan 10 = 198 mm).
  EXPECT_EQ(far_edge(s, start, std::array<double, 2>{0.985, 0.174}), SurfaceEdge::y_max);
  EXPECT_EQ(far_edge(s, start, std::array<double, 2>{0.9999, 0.01}), SurfaceEdge::x_max);
}

TEST(RunEnd, WithoutADirectionTheFarEdgeIsTheFarthestFromTheStart) {
  const Surface s = paper();
  EXPECT_EQ(far_edge(s, {60.0, 35.0}, std::nullopt), SurfaceEdge::x_max);
  EXPECT_EQ(far_edge(s, {450.0, 35.0}, std::nullopt), SurfaceEdge::x_min);
}

TEST(RunEnd, OnlyThePlannedEndCompletesARun) {
  EXPECT_TRUE(completes(PlannedEnd::far_end, EndReason::far_end));
  EXPECT_TRUE(completes(PlannedEnd::duration, EndReason::duration_over));
  for (const EndReason r : {EndReason::left_surface, EndReason::collision, EndReason::client_closed,
                            EndReason::program_stopped}) {
    EXPECT_FALSE(completes(PlannedEnd::far_end, r)) << to_code(r);
    EXPECT_FALSE(completes(PlannedEnd::duration, r)) << to_code(r);
  }
  EXPECT_FALSE(completes(PlannedEnd::far_end, EndReason::duration_over));
  EXPECT_FALSE(completes(PlannedEnd::duration, EndReason::far_end));
}

TEST(TruthSpan, CountsAndExtremesOfTheStepsAdded) {
  TruthSpan span;
  span.add({true, true, 1.0, -2.0, 0.5, 1.0});
  span.add({false, true, -3.0, 4.0, 0.5, flat_limit_deg});         // at the limit: still flat
  span.add({true, false, 2.0, 0.0, -1.5, flat_limit_deg + 0.01});  // just over: not flat
  EXPECT_EQ(span.steps, 3u);
  EXPECT_EQ(span.contact_steps, 2u);
  EXPECT_EQ(span.in_range_steps, 2u);
  EXPECT_EQ(span.flat_steps, 2u);
  EXPECT_DOUBLE_EQ(span.extension_min_mm, -3.0);
  EXPECT_DOUBLE_EQ(span.extension_max_mm, 2.0);
  EXPECT_DOUBLE_EQ(span.theta_x_min_deg, -2.0);
  EXPECT_DOUBLE_EQ(span.theta_x_max_deg, 4.0);
  EXPECT_DOUBLE_EQ(span.theta_y_min_deg, -1.5);
  EXPECT_DOUBLE_EQ(span.plate_angle_max_deg, flat_limit_deg + 0.01);
  EXPECT_DOUBLE_EQ(span.sum_sq_extension, 1.0 + 9.0 + 4.0);
}

}  // namespace
}  // namespace contourd::cell
