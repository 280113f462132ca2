#include "contourd/cell/sim/surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace contourd::cell {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

/// Index of the segment [points[i], points[i+1]] holding x (clamped to the ends).
std::size_t profile_segment(const ProfileSpec& p, double x) {
  const auto it =
      std::upper_bound(p.points_mm.begin(), p.points_mm.end(), x,
                       [](double v, const std::array<double, 2>& pt) { return v < pt[0]; });
  const auto i =
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - p.points_mm.begin() - 1, 0));
  return std::min(i, p.points_mm.size() - 2);
}

struct GridCell {
  std::size_t i = 0, j = 0;  // row (y), column (x)
  double fx = 0, fy = 0;     // position inside the cell, 0..1
};

GridCell grid_cell(const GridSpec& g, double x, double y) {
  const std::size_t ncol = g.z_mm.front().size();
  const std::size_t nrow = g.z_mm.size();
  const double cx = std::clamp(x / g.dx_mm, 0.0, static_cast<double>(ncol - 1));
  const double cy = std::clamp(y / g.dy_mm, 0.0, static_cast<double>(nrow - 1));
  GridCell c;
  c.j = std::min(static_cast<std::size_t>(cx), ncol - 2);
  c.i = std::min(static_cast<std::size_t>(cy), nrow - 2);
  c.fx = cx - static_cast<double>(c.j);
  c.fy = cy - static_cast<double>(c.i);
  return c;
}

}  // namespace

Surface::Surface(SurfaceSpec spec) : spec_(std::move(spec)) {
  if (const auto* s = std::get_if<SineSpec>(&spec_.shape)) {
    x_max_ = s->length_mm;
    y_max_ = s->width_mm;
  } else if (const auto* p = std::get_if<ProfileSpec>(&spec_.shape)) {
    x_min_ = p->points_mm.front()[0];
    x_max_ = p->points_mm.back()[0];
    y_max_ = p->width_mm;
  } else {
    const auto& g = std::get<GridSpec>(spec_.shape);
    x_max_ = g.dx_mm * static_cast<double>(g.z_mm.front().size() - 1);
    y_max_ = g.dy_mm * static_cast<double>(g.z_mm.size() - 1);
  }
}

double Surface::height_mm(double x, double y) const {
  if (const auto* s = std::get_if<SineSpec>(&spec_.shape)) {
    return -s->amplitude_mm * std::cos(two_pi * x / s->wavelength_mm);
  }
  if (const auto* p = std::get_if<ProfileSpec>(&spec_.shape)) {
    const std::size_t i = profile_segment(*p, x);
    const auto& a = p->points_mm[i];
    const auto& b = p->points_mm[i + 1];
    const double u = std::clamp((x - a[0]) / (b[0] - a[0]), 0.0, 1.0);
    return a[1] + u * (b[1] - a[1]);
  }
  const auto& g = std::get<GridSpec>(spec_.shape);
  const GridCell c = grid_cell(g, x, y);
  const double z00 = g.z_mm[c.i][c.j], z01 = g.z_mm[c.i][c.j + 1];
  const double z10 = g.z_mm[c.i + 1][c.j], z11 = g.z_mm[c.i + 1][c.j + 1];
  if (c.fx >= c.fy) return z00 * (1 - c.fx) + z01 * (c.fx - c.fy) + z11 * c.fy;
  return z00 * (1 - c.fy) + z10 * (c.fy - c.fx) + z11 * c.fx;
}

std::array<double, 2> Surface::gradient(double x, double y) const {
  if (const auto* s = std::get_if<SineSpec>(&spec_.shape)) {
    const double k = two_pi / s->wavelength_mm;
    return {s->amplitude_mm * k * std::sin(k * x), 0.0};
  }
  if (const auto* p = std::get_if<ProfileSpec>(&spec_.shape)) {
    const std::size_t i = profile_segment(*p, x);
    const auto& a = p->points_mm[i];
    const auto& b = p->points_mm[i + 1];
    return {(b[1] - a[1]) / (b[0] - a[0]), 0.0};
  }
  const auto& g = std::get<GridSpec>(spec_.shape);
  const GridCell c = grid_cell(g, x, y);
  const double z00 = g.z_mm[c.i][c.j], z01 = g.z_mm[c.i][c.j + 1];
  const double z10 = g.z_mm[c.i + 1][c.j], z11 = g.z_mm[c.i + 1][c.j + 1];
  if (c.fx >= c.fy) return {(z01 - z00) / g.dx_mm, (z11 - z01) / g.dy_mm};
  return {(z11 - z10) / g.dx_mm, (z10 - z00) / g.dy_mm};
}

Vec3 Surface::normal(double x, double y) const {
  const auto [gx, gy] = gradient(x, y);
  return Vec3(-gx, -gy, 1.0).normalized();
}

bool Surface::contains(double x, double y) const {
  return x >= x_min_ && x <= x_max_ && y >= y_min_ && y <= y_max_;
}

std::array<double, 2> Surface::start_mm(double plate_length_mm) const {
  if (spec_.start_mm) return *spec_.start_mm;
  return {x_min_ + 10.0 + 0.5 * plate_length_mm, 0.5 * (y_min_ + y_max_)};
}

HeightGrid Surface::height_grid(double spacing_mm) const {
  HeightGrid h;
  h.x0_mm = x_min_;
  h.y0_mm = y_min_;
  if (const auto* g = std::get_if<GridSpec>(&spec_.shape)) {
    h.nrow = static_cast<int>(g->z_mm.size());
    h.ncol = static_cast<int>(g->z_mm.front().size());
    h.dx_mm = g->dx_mm;
    h.dy_mm = g->dy_mm;
    for (const auto& row : g->z_mm) h.z_mm.insert(h.z_mm.end(), row.begin(), row.end());
    return h;
  }
  const double length = x_max_ - x_min_;
  h.ncol = std::max(2, static_cast<int>(std::ceil(length / spacing_mm)) + 1);
  h.nrow = 2;
  h.dx_mm = length / (h.ncol - 1);
  h.dy_mm = y_max_ - y_min_;
  h.z_mm.resize(static_cast<std::size_t>(h.nrow * h.ncol));
  for (int r = 0; r < h.nrow; ++r) {
    for (int c = 0; c < h.ncol; ++c) {
      h.z_mm[static_cast<std::size_t>(r * h.ncol + c)] =
          height_mm(h.x0_mm + c * h.dx_mm, h.y0_mm + r * h.dy_mm);
    }
  }
  return h;
}

}  // namespace contourd::cell
