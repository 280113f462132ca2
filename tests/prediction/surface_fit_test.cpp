// prediction::SurfaceFit on surfaces whose heights and normals are known in closed form: a tilted
// plane, a parabola, a plane tilted across the travel, a surface that changes under the ring;
// and each reason a prediction is refused.
#include "contourd/prediction/surface_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace contourd::prediction {
namespace {

/// A profile along base x, heights along base z: h(x) and its slope.
struct Profile {
  std::function<double(double)> h;
  std::function<double(double)> dh;
};

SurfaceSample sample_at(const Profile& p, double x, double y = 0.0) {
  const Vec3 normal = Vec3(-p.dh(x), 0.0, 1.0).normalized();
  return SurfaceSample{Vec3(x, y, p.h(x)), normal};
}

/// Samples every `step_mm` from x0 to x1 (the tool moving along +x).
SurfaceFit sampled(const Profile& p, double x0, double x1, double step_mm,
                   const SurfaceFitLimits& limits = {}) {
  SurfaceFit fit(limits);
  for (double x = x0; x <= x1 + 1e-9; x += step_mm) fit.add(sample_at(p, x));
  return fit;
}

const Vec3 along_x = Vec3::UnitX();
const Vec3 up_z = Vec3::UnitZ();

TEST(SurfaceFit, ATiltedPlaneIsPredictedExactlyAhead) {
  const double slope = std::tan(deg_to_rad(5.0));
  const Profile plane{[=](double x) { return 3.0 + slope * x; }, [=](double) { return slope; }};
  const SurfaceFit fit = sampled(plane, -60.0, 0.0, 2.0);
  const Vec3 from(0.0, 0.0, plane.h(0.0));
  const SurfacePrediction p = fit.predict(from, along_x, up_z, 30.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.height_mm, slope * 30.0, 1e-9);
  EXPECT_NEAR(p.slope, slope, 1e-9);
  EXPECT_NEAR((p.point_mm - Vec3(30.0, 0.0, plane.h(30.0))).norm(), 0.0, 1e-9);
  EXPECT_NEAR((p.normal - Vec3(-slope, 0.0, 1.0).normalized()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(p.rms_residual_mm, 0.0, 1e-9);
  EXPECT_NEAR(p.rms_normal_error_deg, 0.0, 1e-9);
  EXPECT_EQ(p.samples, 31u);
  EXPECT_NEAR(p.span_mm, 60.0, 1e-9);
}

TEST(SurfaceFit, AnchoredItStartsFromTheNewestSamplesOwnPointAndSlope) {
  // A parabola h = x^2 / 400 sampled to x = 0, the newest sample 0.3 mm high and its normal
  // 1 deg off (a bump the fit smooths over): anchored, the prediction ahead is that sample's
  // point and slope plus the parabola's curvature, h(a) = 0.3 + tan(1 deg) a + a^2 / 400.
  const Profile parabola{[](double x) { return x * x / 400.0; },
                         [](double x) { return x / 200.0; }};
  SurfaceFitLimits limits;
  limits.anchor_newest = true;
  limits.max_rms_residual_mm = 10.0;
  limits.max_rms_normal_error_deg = 10.0;
  SurfaceFit fit(limits);
  for (double x = -60.0; x < -1.0; x += 2.0) fit.add(sample_at(parabola, x));
  const double tilt = std::tan(deg_to_rad(1.0));
  fit.add(SurfaceSample{Vec3(0.0, 0.0, 0.3), Vec3(-tilt, 0.0, 1.0).normalized()});
  const SurfacePrediction p = fit.predict(Vec3::Zero(), along_x, up_z, 20.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  // The fit over 31 samples is the parabola to within the newest one's pull.
  EXPECT_NEAR(p.height_mm, 0.3 + tilt * 20.0 + 400.0 / 400.0, 0.05);
  EXPECT_NEAR(p.slope, tilt + 20.0 / 200.0, 0.005);
  const SurfacePrediction at_newest = fit.predict(Vec3::Zero(), along_x, up_z, 0.0);
  EXPECT_NEAR(at_newest.height_mm, 0.3, 1e-9);  // exactly the sample
  EXPECT_NEAR(at_newest.slope, tilt, 1e-9);
}

TEST(SurfaceFit, BeyondCurveAheadTheProfileGoesOnAlongItsTangent) {
  // The parabola h = x^2 / 400 up to x = 0, predicted 40 mm ahead with its curvature allowed for
  // 10 mm only: at 10 mm h = 0.25 and the slope 0.05; from there a straight line.
  const Profile parabola{[](double x) { return x * x / 400.0; },
                         [](double x) { return x / 200.0; }};
  const SurfaceFit fit = sampled(parabola, -60.0, 0.0, 2.0);
  const SurfacePrediction p = fit.predict(Vec3::Zero(), along_x, up_z, 40.0, 80.0, 10.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.slope, 0.05, 1e-6);
  EXPECT_NEAR(p.height_mm, 0.25 + 0.05 * 30.0, 1e-6);
  const SurfacePrediction full = fit.predict(Vec3::Zero(), along_x, up_z, 40.0);
  EXPECT_NEAR(full.height_mm, 4.0, 1e-6);  // unbounded: the parabola itself
}

TEST(SurfaceFit, ASampleCountsByItsWeight) {
  // A plane at height 0, and one more sample 2 mm above it with its normal tilted: at full
  // weight it pulls the fit; at weight 1e-9 it does not (to within its weight); and the weighted
  // means of the residuals count it by its weight too.
  const Profile flat{[](double) { return 0.0; }, [](double) { return 0.0; }};
  SurfaceFitLimits limits;
  limits.max_rms_residual_mm = 10.0;
  limits.max_rms_normal_error_deg = 90.0;
  const auto fit_with = [&](double weight) {
    SurfaceFit fit = sampled(flat, -30.0, 0.0, 2.0, limits);
    SurfaceSample odd{Vec3(1.0, 0.0, 2.0), Vec3(-0.2, 0.0, 1.0).normalized(), weight};
    fit.add(odd);
    return fit.predict(Vec3::Zero(), along_x, up_z, 20.0);
  };
  const SurfacePrediction heavy = fit_with(1.0), light = fit_with(1e-9);
  ASSERT_TRUE(heavy.ok()) << to_string(heavy.status);
  ASSERT_TRUE(light.ok()) << to_string(light.status);
  EXPECT_GT(std::abs(heavy.height_mm), 0.1);
  EXPECT_NEAR(light.height_mm, 0.0, 1e-6);
  EXPECT_NEAR(light.slope, 0.0, 1e-6);
  EXPECT_NEAR(light.rms_residual_mm, 0.0, 1e-3);
  EXPECT_GT(heavy.rms_residual_mm, 0.1);
}

TEST(SurfaceFit, AParabolaIsPredictedExactlyOverALongEnoughSpan) {
  // h = 0.004 x^2: curvature radius 125 mm, the height and the slope both change ahead.
  const Profile parabola{[](double x) { return 0.004 * x * x; },
                         [](double x) { return 0.008 * x; }};
  const SurfaceFit fit = sampled(parabola, -40.0, 10.0, 1.0);
  const Vec3 from(10.0, 0.0, parabola.h(10.0));
  const SurfacePrediction p = fit.predict(from, along_x, up_z, 25.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.point_mm.z(), parabola.h(35.0), 1e-9);
  EXPECT_NEAR(p.slope, parabola.dh(35.0), 1e-9);
  EXPECT_NEAR((p.normal - Vec3(-parabola.dh(35.0), 0.0, 1.0).normalized()).norm(), 0.0, 1e-9);
}

TEST(SurfaceFit, AShortSpanIsFittedAsALine) {
  // 10 mm of a parabola: below quadratic_span_mm the fit is the line through it, so the
  // prediction misses the curvature by what a line misses (here exactly computable).
  const Profile parabola{[](double x) { return 0.004 * x * x; },
                         [](double x) { return 0.008 * x; }};
  SurfaceFitLimits limits;
  limits.quadratic_span_mm = 20.0;
  limits.max_rms_normal_error_deg = 10.0;
  const SurfaceFit fit = sampled(parabola, 0.0, 10.0, 1.0, limits);
  const SurfacePrediction p = fit.predict(Vec3(10.0, 0.0, 0.4), along_x, up_z, 5.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_LT(p.point_mm.z(), parabola.h(15.0));  // a line under-predicts a convex profile
  EXPECT_GT(p.point_mm.z(), parabola.h(10.0));
}

TEST(SurfaceFit, ATiltAcrossTheTravelIsInTheNormalButNotInTheHeight) {
  // A plane rising 0.1 per mm across the travel (base y); the tool travels along x on y = 0.
  const Vec3 n = Vec3(0.0, -0.1, 1.0).normalized();
  SurfaceFit fit;
  for (double x = -30.0; x <= 0.0; x += 1.0) fit.add(SurfaceSample{Vec3(x, 0.0, 2.0), n});
  const SurfacePrediction p = fit.predict(Vec3(0.0, 0.0, 2.0), along_x, up_z, 10.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.height_mm, 0.0, 1e-9);
  EXPECT_NEAR((p.normal - n).norm(), 0.0, 1e-9);
}

TEST(SurfaceFit, TheRingKeepsTheNewestSamples) {
  // Forty samples of a plane rising 0.2 per mm, then a whole ring of a flat one: only the flat
  // one is left.
  const Profile rising{[](double x) { return 0.2 * x; }, [](double) { return 0.2; }};
  const Profile flat{[](double) { return 5.0; }, [](double) { return 0.0; }};
  SurfaceFit fit;
  for (int i = 0; i < 40; ++i) fit.add(sample_at(rising, -100.0 + i));
  for (std::size_t i = 0; i < SurfaceFit::capacity; ++i) {
    fit.add(sample_at(flat, static_cast<double>(i)));
  }
  EXPECT_EQ(fit.size(), SurfaceFit::capacity);
  const SurfacePrediction p = fit.predict(Vec3(63.0, 0.0, 5.0), along_x, up_z, 20.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.height_mm, 0.0, 1e-9);
  EXPECT_NEAR(p.slope, 0.0, 1e-9);
}

TEST(SurfaceFit, ACubicIsPredictedExactlyOnceItsSpanIsReached) {
  // h = 1e-4 x^3: the curvature grows ahead; a quadratic cannot see that, a cubic can.
  const Profile cubic{[](double x) { return 1e-4 * x * x * x; },
                      [](double x) { return 3e-4 * x * x; }};
  SurfaceFitLimits limits;
  limits.cubic_span_mm = 30.0;
  limits.max_extrapolation = 2.0;
  const SurfaceFit fit = sampled(cubic, -40.0, 0.0, 2.0, limits);
  const SurfacePrediction p = fit.predict(Vec3::Zero(), along_x, up_z, 40.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.point_mm.z(), cubic.h(40.0), 1e-7);
  EXPECT_NEAR(p.slope, cubic.dh(40.0), 1e-9);
  // The curvature at 40 mm ahead (larger than at the newest sample): h'' / (1 + h'^2)^1.5.
  EXPECT_NEAR(p.curvature_per_mm, 6e-4 * 40.0 / std::pow(1.0 + std::pow(cubic.dh(40.0), 2), 1.5),
              1e-9);
  SurfaceFitLimits quadratic = limits;
  quadratic.cubic_span_mm = 0.0;
  quadratic.max_rms_residual_mm = 10.0;
  quadratic.max_rms_normal_error_deg = 10.0;
  const SurfacePrediction q =
      sampled(cubic, -40.0, 0.0, 2.0, quadratic).predict(Vec3::Zero(), along_x, up_z, 40.0);
  EXPECT_GT(std::abs(q.point_mm.z() - cubic.h(40.0)), 0.5);
}

TEST(SurfaceFit, AParabolasCurvatureIsOneOverItsRadius) {
  // h = x^2 / (2 R), R = 125 mm: at its vertex the curvature is 1 / R.
  const Profile parabola{[](double x) { return 0.004 * x * x; },
                         [](double x) { return 0.008 * x; }};
  const SurfaceFit fit = sampled(parabola, -20.0, 0.0, 1.0);
  const SurfacePrediction p = fit.predict(Vec3::Zero(), along_x, up_z, 0.0);
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR(p.curvature_per_mm, 1.0 / 125.0, 1e-9);
}

TEST(SurfaceFit, OnlyTheWindowAndTheNewestSamplesAreFitted) {
  // Behind a step: a plane 5 mm lower, then the level floor the tool is on now.
  const Profile low{[](double) { return -5.0; }, [](double) { return 0.0; }};
  const Profile floor{[](double) { return 0.0; }, [](double) { return 0.0; }};
  SurfaceFitLimits limits;
  limits.max_rms_residual_mm = 100.0;
  SurfaceFit fit(limits);
  for (double x = -60.0; x < -30.0; x += 2.0) fit.add(sample_at(low, x));
  for (double x = -30.0; x <= 0.0; x += 2.0) fit.add(sample_at(floor, x));
  EXPECT_GT(std::abs(fit.predict(Vec3::Zero(), along_x, up_z, 10.0, 0.0).height_mm), 0.1);
  const SurfacePrediction windowed = fit.predict(Vec3::Zero(), along_x, up_z, 10.0, 25.0);
  ASSERT_TRUE(windowed.ok());
  EXPECT_NEAR(windowed.height_mm, 0.0, 1e-9);
  EXPECT_EQ(windowed.samples, 13u);  // x = -24 ... 0
  limits.max_samples = 10;
  SurfaceFit newest(limits);
  for (double x = -60.0; x < -30.0; x += 2.0) newest.add(sample_at(low, x));
  for (double x = -30.0; x <= 0.0; x += 2.0) newest.add(sample_at(floor, x));
  const SurfacePrediction p = newest.predict(Vec3::Zero(), along_x, up_z, 10.0);
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR(p.height_mm, 0.0, 1e-9);
  EXPECT_EQ(p.samples, 10u);
}

TEST(SurfaceFit, OneContactIsATangentPlaneWhenAllowed) {
  // The tool standing on a 10 deg slope: its one contact and normal give the plane.
  SurfaceFitLimits limits;
  limits.min_samples = 1;
  limits.min_span_mm = 0.0;
  limits.max_extrapolation = std::numeric_limits<double>::infinity();
  SurfaceFit fit(limits);
  const double slope = std::tan(deg_to_rad(10.0));
  fit.add(SurfaceSample{Vec3(5, 0, 1), Vec3(-slope, 0.0, 1.0).normalized()});
  const SurfacePrediction p = fit.predict(Vec3(5, 0, 1), along_x, up_z, 20.0);
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_NEAR(p.point_mm.z(), 1.0 + 20.0 * slope, 1e-9);
  EXPECT_NEAR(p.slope, slope, 1e-9);
  EXPECT_NEAR(p.curvature_per_mm, 0.0, 1e-12);
}

TEST(SurfaceFit, RefusesWhatItCannotSee) {
  const Profile flat{[](double) { return 0.0; }, [](double) { return 0.0; }};
  const Vec3 from = Vec3::Zero();
  {
    SurfaceFit fit;
    EXPECT_EQ(fit.predict(from, along_x, up_z, 10.0).status, SurfaceFitStatus::too_few_samples);
    for (int i = 0; i < 5; ++i) fit.add(sample_at(flat, -i * 2.0));
    EXPECT_EQ(fit.predict(from, along_x, up_z, 5.0).status, SurfaceFitStatus::too_few_samples);
    fit.add(sample_at(flat, -10.0));
    EXPECT_TRUE(fit.predict(from, along_x, up_z, 5.0).ok());
    fit.clear();
    EXPECT_EQ(fit.predict(from, along_x, up_z, 5.0).status, SurfaceFitStatus::too_few_samples);
  }
  {
    // Standing still: every sample at one place.
    SurfaceFit fit;
    for (int i = 0; i < 10; ++i) fit.add(sample_at(flat, 0.0));
    EXPECT_EQ(fit.predict(from, along_x, up_z, 5.0).status, SurfaceFitStatus::too_short);
  }
  {
    const SurfaceFit fit = sampled(flat, -20.0, 0.0, 1.0);
    EXPECT_EQ(fit.predict(from, along_x, along_x, 5.0).status, SurfaceFitStatus::no_travel);
    EXPECT_EQ(fit.predict(from, 2.0 * along_x, up_z, 5.0).status, SurfaceFitStatus::no_travel);
    // 20 mm of samples: up to 20 mm beyond the newest.
    EXPECT_TRUE(fit.predict(from, along_x, up_z, 20.0).ok());
    EXPECT_EQ(fit.predict(from, along_x, up_z, 21.0).status, SurfaceFitStatus::too_far_ahead);
  }
  {
    // Heights scattered by +-1 mm: RMS residual 1 mm, above the 0.5 mm limit.
    SurfaceFit fit;
    for (int i = 0; i < 30; ++i) {
      fit.add(SurfaceSample{Vec3(-i, 0.0, i % 2 == 0 ? 1.0 : -1.0), up_z});
    }
    const SurfacePrediction p = fit.predict(from, along_x, up_z, 5.0);
    EXPECT_EQ(p.status, SurfaceFitStatus::poor_heights);
    EXPECT_NEAR(p.rms_residual_mm, 1.0, 0.05);
  }
  {
    // A flat surface whose normals lean 10 deg forward and back by turns: the heights fit, the
    // normals are 10 deg (RMS) off the fitted ones.
    const double a = deg_to_rad(10.0);
    SurfaceFit fit;
    for (int i = 0; i < 30; ++i) {
      const double sign = i % 2 == 0 ? 1.0 : -1.0;
      fit.add(SurfaceSample{Vec3(-i, 0.0, 0.0), Vec3(sign * std::sin(a), 0.0, std::cos(a))});
    }
    const SurfacePrediction p = fit.predict(from, along_x, up_z, 5.0);
    EXPECT_EQ(p.status, SurfaceFitStatus::inconsistent_normals);
    EXPECT_NEAR(p.rms_normal_error_deg, 10.0, 0.5);
    EXPECT_LT(p.rms_residual_mm, 0.5);
  }
}

}  // namespace
}  // namespace contourd::prediction
