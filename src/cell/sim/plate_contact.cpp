#include "contourd/cell/sim/plate_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace contourd::cell {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
/// Sampling pitch along the polygon's edges and over the face before a minimum is refined, mm:
/// every feature a scenario can describe (1 mm facets, grid cells) is bracketed by it.
constexpr double edge_pitch_mm = 2.0;
constexpr double area_pitch_mm = 4.0;
constexpr int max_area_intervals = 32;
/// A refined minimum is located to this, mm: as lever on a crest of radius R it moves the plate by
/// tolerance / R, far below any angle the truth reports.
constexpr double tolerance_mm = 1e-3;
/// An interior minimum is kept only if the gap rises this much 1 mm away in every direction
/// (mm): along a crest line or on a plateau the edges' points carry the face instead.
constexpr double strict_rise_mm = 1e-7;
constexpr double strict_probe_mm = 1.0;
/// Candidates closer than this are one contact, the deeper kept, mm.
constexpr double merge_mm = 0.5;
/// The object's extent is shrunk by this before the face is clipped to it, mm: a clipped corner
/// then lies on the object, not a rounding error outside it.
constexpr double inset_mm = 1e-9;

/// A point of the face: u along its length, v along its width, mm from its centre.
struct Uv {
  double u = 0.0;
  double v = 0.0;
};

Uv lerp(Uv a, Uv b, double t) { return {a.u + t * (b.u - a.u), a.v + t * (b.v - a.v)}; }

/// The face over the object: the rectangle clipped to the object's extent (convex, at most 8
/// corners).
struct Polygon {
  std::array<Uv, 12> corners{};
  int count = 0;
};

/// Keeps the part of `in` where a u + b v + c >= 0 (Sutherland-Hodgman, one edge).
Polygon clip(const Polygon& in, double a, double b, double c) {
  Polygon out;
  for (int i = 0; i < in.count; ++i) {
    const Uv p = in.corners[i];
    const Uv q = in.corners[(i + 1) % in.count];
    const double fp = a * p.u + b * p.v + c;
    const double fq = a * q.u + b * q.v + c;
    if (fp >= 0.0) out.corners[out.count++] = p;
    if ((fp >= 0.0) != (fq >= 0.0)) out.corners[out.count++] = lerp(p, q, fp / (fp - fq));
  }
  return out;
}

/// The vertical gap from the face down to the surface, mm.
class Gap {
 public:
  Gap(const PlateFace& face, const Surface& surface) : face_(face), surface_(surface) {}

  Vec3 point(Uv p) const { return face_.centre_mm + p.u * face_.axis_u + p.v * face_.axis_v; }

  /// +inf where the point is not over the object or not on the face.
  double operator()(Uv p) const {
    if (std::abs(p.u) > face_.half_u_mm || std::abs(p.v) > face_.half_v_mm) return inf;
    const Vec3 q = point(p);
    if (!surface_.contains(q.x(), q.y())) return inf;
    return q.z() - surface_.height_mm(q.x(), q.y());
  }

  Polygon over_object() const {
    const double a = face_.half_u_mm;
    const double b = face_.half_v_mm;
    Polygon p;
    p.corners[0] = {-a, -b};
    p.corners[1] = {a, -b};
    p.corners[2] = {a, b};
    p.corners[3] = {-a, b};
    p.count = 4;
    const Vec3& c = face_.centre_mm;
    const Vec3& eu = face_.axis_u;
    const Vec3& ev = face_.axis_v;
    p = clip(p, eu.x(), ev.x(), c.x() - surface_.x_min() - inset_mm);
    p = clip(p, -eu.x(), -ev.x(), surface_.x_max() - c.x() - inset_mm);
    p = clip(p, eu.y(), ev.y(), c.y() - surface_.y_min() - inset_mm);
    p = clip(p, -eu.y(), -ev.y(), surface_.y_max() - c.y() - inset_mm);
    return p;
  }

 private:
  const PlateFace& face_;
  const Surface& surface_;
};

struct Candidate {
  Uv at;
  double gap_mm = inf;
};

struct Candidates {
  std::array<Candidate, 64> items{};
  int count = 0;
  void add(Uv at, double gap_mm) {
    if (std::isfinite(gap_mm) && count < static_cast<int>(items.size())) {
      items[count++] = {at, gap_mm};
    }
  }
};

/// The minimum of the gap on the segment a-b within the bracket [t0, t1] (golden section).
Candidate edge_minimum(const Gap& gap, Uv a, Uv b, double t0, double t1, double length_mm) {
  constexpr double r = 0.6180339887498949;
  double x1 = t1 - r * (t1 - t0);
  double x2 = t0 + r * (t1 - t0);
  double g1 = gap(lerp(a, b, x1));
  double g2 = gap(lerp(a, b, x2));
  while ((t1 - t0) * length_mm > tolerance_mm) {
    if (g1 <= g2) {
      t1 = x2;
      x2 = x1;
      g2 = g1;
      x1 = t1 - r * (t1 - t0);
      g1 = gap(lerp(a, b, x1));
    } else {
      t0 = x1;
      x1 = x2;
      g1 = g2;
      x2 = t0 + r * (t1 - t0);
      g2 = gap(lerp(a, b, x2));
    }
  }
  return g1 <= g2 ? Candidate{lerp(a, b, x1), g1} : Candidate{lerp(a, b, x2), g2};
}

/// The gap's minima inside an edge of the polygon: samples every edge_pitch_mm, each local
/// minimum refined.
void add_edge_minima(const Gap& gap, Uv a, Uv b, Candidates& out) {
  const double length = std::hypot(b.u - a.u, b.v - a.v);
  if (length < merge_mm) return;
  constexpr int max_intervals = 64;
  const int n = std::clamp(static_cast<int>(std::ceil(length / edge_pitch_mm)), 2, max_intervals);
  std::array<double, max_intervals + 1> g{};
  for (int i = 0; i <= n; ++i) g[i] = gap(lerp(a, b, static_cast<double>(i) / n));
  for (int i = 1; i < n; ++i) {
    if (g[i] < g[i - 1] && g[i] <= g[i + 1]) {
      const Candidate c = edge_minimum(gap, a, b, static_cast<double>(i - 1) / n,
                                       static_cast<double>(i + 1) / n, length);
      out.add(c.at, c.gap_mm);
    }
  }
}

/// From a sampled minimum down to tolerance_mm by compass search (smooth surfaces and the kinks
/// of grids and profiles alike), then a parabola through the last stencil along u and v.
Candidate refine_interior(const Gap& gap, Uv start, double step_mm) {
  Uv x = start;
  double gx = gap(x);
  constexpr std::array<Uv, 4> directions = {Uv{1, 0}, Uv{-1, 0}, Uv{0, 1}, Uv{0, -1}};
  while (step_mm > tolerance_mm) {
    bool moved = false;
    for (const Uv d : directions) {
      const Uv y{x.u + step_mm * d.u, x.v + step_mm * d.v};
      const double gy = gap(y);
      if (gy < gx) {
        x = y;
        gx = gy;
        moved = true;
        break;
      }
    }
    if (!moved) step_mm *= 0.5;
  }
  const double h = 4.0 * tolerance_mm;
  auto vertex = [&](double minus, double plus) {
    const double curvature = minus - 2.0 * gx + plus;
    if (!(curvature > 0.0) || !std::isfinite(curvature)) return 0.0;
    return std::clamp(0.5 * h * (minus - plus) / curvature, -h, h);
  };
  const Uv y{x.u + vertex(gap({x.u - h, x.v}), gap({x.u + h, x.v})),
             x.v + vertex(gap({x.u, x.v - h}), gap({x.u, x.v + h}))};
  const double gy = gap(y);
  return gy <= gx ? Candidate{y, gy} : Candidate{x, gx};
}

/// Whether the gap rises in every direction around `c`: a point minimum, not a line or plateau.
bool strict_minimum(const Gap& gap, const Candidate& c) {
  for (int k = 0; k < 8; ++k) {
    const double a = k * 0.25 * std::numbers::pi;
    const double g =
        gap({c.at.u + strict_probe_mm * std::cos(a), c.at.v + strict_probe_mm * std::sin(a)});
    if (!(g > c.gap_mm + strict_rise_mm)) return false;
  }
  return true;
}

/// The gap's point minima inside the face: a grid of samples, each sample no higher than its 8
/// neighbours and lower than one of them refined, kept if it is a strict minimum.
void add_interior_minima(const Gap& gap, const PlateFace& face, Candidates& out) {
  const int nu = std::clamp(static_cast<int>(std::ceil(2.0 * face.half_u_mm / area_pitch_mm)), 2,
                            max_area_intervals);
  const int nv = std::clamp(static_cast<int>(std::ceil(2.0 * face.half_v_mm / area_pitch_mm)), 2,
                            max_area_intervals);
  const double du = 2.0 * face.half_u_mm / nu;
  const double dv = 2.0 * face.half_v_mm / nv;
  std::array<double, (max_area_intervals + 1) * (max_area_intervals + 1)> g{};
  auto at = [&](int i, int j) -> double& { return g[static_cast<std::size_t>(i * (nv + 1) + j)]; };
  auto uv = [&](int i, int j) { return Uv{-face.half_u_mm + i * du, -face.half_v_mm + j * dv}; };
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) at(i, j) = gap(uv(i, j));
  }
  for (int i = 1; i < nu; ++i) {
    for (int j = 1; j < nv; ++j) {
      const double g0 = at(i, j);
      if (!std::isfinite(g0)) continue;
      bool lowest = true;
      bool lower_than_one = false;
      for (int di = -1; di <= 1 && lowest; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          if (di == 0 && dj == 0) continue;
          const double n = at(i + di, j + dj);
          if (n < g0) {
            lowest = false;
            break;
          }
          lower_than_one = lower_than_one || g0 < n;
        }
      }
      if (!lowest || !lower_than_one) continue;
      const Candidate c = refine_interior(gap, uv(i, j), 0.5 * std::min(du, dv));
      if (strict_minimum(gap, c)) out.add(c.at, c.gap_mm);
    }
  }
}

}  // namespace

FaceContacts face_contacts(const PlateFace& face, const Surface& surface, double margin_mm) {
  FaceContacts result;
  const Gap gap(face, surface);
  const Polygon polygon = gap.over_object();
  if (polygon.count < 3) return result;

  Candidates candidates;
  for (int i = 0; i < polygon.count; ++i) {
    const Uv a = polygon.corners[i];
    candidates.add(a, gap(a));
    add_edge_minima(gap, a, polygon.corners[(i + 1) % polygon.count], candidates);
  }
  add_interior_minima(gap, face, candidates);

  // Closer than the margin along the surface normal, deepest first, one per merge_mm.
  std::array<FaceContact, 64> near{};
  int n = 0;
  for (int i = 0; i < candidates.count; ++i) {
    const Vec3 q = gap.point(candidates.items[i].at);
    const Vec3 normal = surface.normal(q.x(), q.y());
    const double distance = candidates.items[i].gap_mm * normal.z();
    if (distance < margin_mm) near[n++] = {q, normal, distance};
  }
  std::sort(near.begin(), near.begin() + n, [](const FaceContact& a, const FaceContact& b) {
    return a.distance_mm < b.distance_mm;
  });
  for (int i = 0; i < n && result.count < max_face_contacts; ++i) {
    const bool merged = std::any_of(
        result.points.begin(), result.points.begin() + result.count, [&](const FaceContact& kept) {
          return (kept.face_point_mm - near[i].face_point_mm).norm() < merge_mm;
        });
    if (!merged) result.points[result.count++] = near[i];
  }
  return result;
}

}  // namespace contourd::cell
