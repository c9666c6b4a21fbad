#include "geometry/solids.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isph {
namespace {

SignedDistance polygon_distance(const std::vector<std::array<double, 2>>& v, double x, double y) {
  const std::size_t n = v.size();
  double best2 = std::numeric_limits<double>::max(), cx = x, cy = y;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double x0 = v[j][0], y0 = v[j][1], x1 = v[i][0], y1 = v[i][1];
    const double tx = x1 - x0, ty = y1 - y0, len2 = tx * tx + ty * ty;
    const double s = len2 > 0.0 ? std::clamp(((x - x0) * tx + (y - y0) * ty) / len2, 0.0, 1.0) : 0.0;
    const double px = x0 + s * tx, py = y0 + s * ty;
    const double d2 = (x - px) * (x - px) + (y - py) * (y - py);
    if (d2 < best2) { best2 = d2; cx = px; cy = py; }
    if ((y0 > y) != (y1 > y) && x < x0 + (y - y0) * tx / ty) inside = !inside;
  }
  const double dist = std::sqrt(best2);
  SignedDistance r;
  r.d = inside ? -dist : dist;
  if (dist > 1e-14) {
    const double sgn = inside ? -1.0 : 1.0;
    r.nx = sgn * (x - cx) / dist;
    r.ny = sgn * (y - cy) / dist;
  }
  return r;
}

}  // namespace

SignedDistance signed_distance(const Solid& s, double x, double y, double offset) {
  x -= offset;
  SignedDistance r;
  switch (s.kind) {
    case SolidKind::half_plane:
      return {s.nx * x + s.ny * y - s.c, s.nx, s.ny};
    case SolidKind::polygon:
      return polygon_distance(s.vertices, x, y);
    case SolidKind::circle: {
      const double dx = x - s.cx, dy = y - s.cy, rr = std::sqrt(dx * dx + dy * dy);
      r.d = rr - s.radius;
      if (rr > 1e-14) { r.nx = dx / rr; r.ny = dy / rr; }
      return r;
    }
  }
  return r;
}

double polygon_area(const std::vector<std::array<double, 2>>& v) {
  double a = 0.0;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) a += v[j][0] * v[i][1] - v[i][0] * v[j][1];
  return 0.5 * a;
}

void make_counter_clockwise(std::vector<std::array<double, 2>>& v) {
  if (polygon_area(v) < 0.0) std::reverse(v.begin(), v.end());
}

std::array<double, 4> bounding_box(const Solid& s) {
  if (s.kind == SolidKind::circle) return {s.cx - s.radius, s.cy - s.radius, s.cx + s.radius, s.cy + s.radius};
  std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
  for (const auto& p : s.vertices) {
    b[0] = std::min(b[0], p[0]); b[1] = std::min(b[1], p[1]);
    b[2] = std::max(b[2], p[0]); b[3] = std::max(b[3], p[1]);
  }
  return b;
}

}  // namespace isph

namespace isph {

Solid make_half_plane(double nx, double ny, double c, BodyId body, std::string name) {
  Solid s;
  s.kind = SolidKind::half_plane;
  s.body = body;
  s.name = std::move(name);
  s.nx = nx;
  s.ny = ny;
  s.c = c;
  return s;
}

Solid make_rectangle(double x0, double y0, double x1, double y1, std::string name) {
  const double xa = std::min(x0, x1), xb = std::max(x0, x1), ya = std::min(y0, y1), yb = std::max(y0, y1);
  return make_polygon({{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}}, std::move(name));
}

Solid make_polygon(std::vector<std::array<double, 2>> vertices, std::string name) {
  Solid s;
  s.kind = SolidKind::polygon;
  s.name = std::move(name);
  s.vertices = std::move(vertices);
  make_counter_clockwise(s.vertices);
  return s;
}

Solid make_circle(double cx, double cy, double radius, std::string name) {
  Solid s;
  s.kind = SolidKind::circle;
  s.name = std::move(name);
  s.cx = cx;
  s.cy = cy;
  s.radius = radius;
  return s;
}

std::array<double, 2> mirror_offset(const std::vector<Solid>& solids, double x, double y) {
  double px = x, py = y;
  for (int pass = 0; pass < 8; ++pass) {
    bool moved = false;
    for (const Solid& s : solids) {
      const SignedDistance sd = signed_distance(s, px, py);
      if (sd.d < 0.0) {
        px -= sd.d * sd.nx;
        py -= sd.d * sd.ny;
        moved = true;
      }
    }
    if (!moved) break;
  }
  return {2.0 * (px - x), 2.0 * (py - y)};
}

}  // namespace isph
