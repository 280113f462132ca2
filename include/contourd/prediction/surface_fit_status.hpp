#pragma once
// Whether the surface fit (surface_fit.hpp) could predict, or why not: on its own, so that what
// a prediction says about itself (tool_prediction.hpp) does not bring the fit in with it.
#include <cstdint>

namespace contourd::prediction {

enum class SurfaceFitStatus : std::uint8_t {
  ok,
  too_few_samples,
  too_short,             ///< the samples span less than min_span_mm along the travel
  no_travel,             ///< travel and up are not two orthogonal unit directions
  poor_heights,          ///< RMS height residual above its limit
  inconsistent_normals,  ///< the normals disagree with the fitted slopes
  too_far_ahead,         ///< beyond max_extrapolation spans of the newest sample
};

const char* to_string(SurfaceFitStatus s);

}  // namespace contourd::prediction
