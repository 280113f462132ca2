#pragma once
// The surface under the tool, in the robot base frame (mm, z up): the scenario's sine, profile or
// grid, as an exact height function for the ground truth and as the sampled height field that
// MuJoCo collides with. The object occupies x in [x_min, x_max], y in [y_min, y_max].
#include <array>
#include <optional>
#include <variant>
#include <vector>

#include "contourd/cell/geometry/geometry.hpp"

namespace contourd::cell {

/// z = -amplitude * cos(2 pi x / wavelength) for x in [0, length], y in [0, width]: starts in a
/// trough; the paper's object is 500 x 70 mm with 20 mm peak-to-peak (amplitude 10).
struct SineSpec {
  double length_mm = 500.0;
  double width_mm = 70.0;
  double amplitude_mm = 10.0;
  double wavelength_mm = 250.0;
};

/// Piecewise-linear z(x) through `points_mm` ([x, z], x strictly increasing), extruded over
/// y in [0, width].
struct ProfileSpec {
  double width_mm = 70.0;
  std::vector<std::array<double, 2>> points_mm;
};

/// Height map: z_mm[i][j] at x = j * dx, y = i * dy (rows along y); between the samples the two
/// triangles of each cell, split along the (i, j)-(i+1, j+1) diagonal as MuJoCo does.
struct GridSpec {
  double dx_mm = 10.0;
  double dy_mm = 10.0;
  std::vector<std::vector<double>> z_mm;
};

struct SurfaceSpec {
  std::variant<SineSpec, ProfileSpec, GridSpec> shape;
  /// Where the plate pivot starts (x, y); default: 10 mm plus half the plate from the x_min edge,
  /// in the middle of the width.
  std::optional<std::array<double, 2>> start_mm;
};

/// Heights sampled on a regular grid, row-major with rows along y (MuJoCo hfield layout).
struct HeightGrid {
  int nrow = 0;
  int ncol = 0;
  double x0_mm = 0, y0_mm = 0, dx_mm = 0, dy_mm = 0;
  std::vector<double> z_mm;
};

class Surface {
 public:
  explicit Surface(SurfaceSpec spec);

  double height_mm(double x_mm, double y_mm) const;
  /// Upward unit normal at (x, y).
  Vec3 normal(double x_mm, double y_mm) const;

  double x_min() const { return x_min_; }
  double x_max() const { return x_max_; }
  double y_min() const { return y_min_; }
  double y_max() const { return y_max_; }
  bool contains(double x_mm, double y_mm) const;

  /// The start point of the plate pivot for a plate of `plate_length_mm` along x.
  std::array<double, 2> start_mm(double plate_length_mm) const;

  /// The height field for the physics: the grid itself for a grid surface; for sine and profile
  /// (constant across y) `spacing_mm` along x and two rows at the edges of the width.
  HeightGrid height_grid(double spacing_mm) const;

 private:
  /// dz/dx and dz/dy at (x, y).
  std::array<double, 2> gradient(double x_mm, double y_mm) const;

  SurfaceSpec spec_;
  double x_min_ = 0, x_max_ = 0, y_min_ = 0, y_max_ = 0;
};

}  // namespace contourd::cell
