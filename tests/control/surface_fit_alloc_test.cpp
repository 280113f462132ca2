// control::SurfaceFit will run on the cycle thread: adding samples and predicting must not touch
// the heap. Its own executable (allocation_counter.hpp replaces malloc and friends).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "contourd/control/surface_fit.hpp"

namespace contourd::control {
namespace {

using fakes::heap::allocations;
using fakes::heap::counting;
using fakes::heap::frees;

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

}  // namespace
}  // namespace contourd::control
