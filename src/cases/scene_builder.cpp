#include "cases/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>


namespace isph {
namespace {

// Wall particles closer than half a spacing to an existing one are not added twice.
class WallDeduplicator {
 public:
  explicit WallDeduplicator(double dx) : dx_(dx) {}
  void insert(double x, double y) { cells_[key(cell(x), cell(y))].push_back({x, y}); }
  bool near_existing(double x, double y) const {
    const long cx = cell(x), cy = cell(y);
    for (long i = cx - 1; i <= cx + 1; ++i)
      for (long j = cy - 1; j <= cy + 1; ++j) {
        const auto it = cells_.find(key(i, j));
        if (it == cells_.end()) continue;
        for (const auto& p : it->second)
          if ((p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) < 0.25 * dx_ * dx_) return true;
      }
    return false;
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v / dx_)); }
  static long long key(long i, long j) { return (static_cast<long long>(i) << 32) ^ (j & 0xffffffffLL); }
  double dx_;
  std::unordered_map<long long, std::vector<std::array<double, 2>>> cells_;
};

// Points `layers` rows deep inside a solid, following its surface.
std::vector<std::array<double, 2>> surface_layers(const Solid& s, double dx, int layers, double tank_length) {
  std::vector<std::array<double, 2>> out;
  if (s.kind == SolidKind::circle) {
    for (int k = 0; k < layers; ++k) {
      const double r = s.radius - (k + 0.5) * dx;
      if (r <= 0.0) break;
      const long n = std::max(1L, std::lround(2.0 * std::numbers::pi * r / dx));
      for (long m = 0; m < n; ++m) {
        const double a = 2.0 * std::numbers::pi * (m + 0.5) / double(n);
        out.push_back({s.cx + r * std::cos(a), s.cy + r * std::sin(a)});
      }
    }
    if (s.radius < 0.5 * dx) out.push_back({s.cx, s.cy});
    return out;
  }
  const auto& v = s.vertices;
  auto on_tank_boundary = [&](const std::array<double, 2>& p) {
    const double e = 1e-9 * std::max(1.0, tank_length);
    return std::abs(p[1]) < e || std::abs(p[0] - tank_length) < e || std::abs(p[0]) < e;
  };
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const auto& a = v[j];
    const auto& b = v[i];
    // An edge lying on the tank's bottom or side walls is not wetted.
    if (on_tank_boundary(a) && on_tank_boundary(b) &&
        (std::abs(a[0] - b[0]) < 1e-12 || std::abs(a[1] - b[1]) < 1e-12))
      continue;
    const double tx = b[0] - a[0], ty = b[1] - a[1], len = std::hypot(tx, ty);
    if (len <= 0.0) continue;
    const double nx = -ty / len, ny = tx / len;  // inward (left of a counter-clockwise edge)
    const long n = std::max(1L, std::lround(len / dx));
    for (int k = 0; k < layers; ++k) {
      const double depth = (k + 0.5) * dx;
      for (long m = 0; m < n; ++m) {
        const double f = (m + 0.5) / double(n);
        const double x = a[0] + f * tx + depth * nx, y = a[1] + f * ty + depth * ny;
        // Keep the point only where this edge is the nearest surface (concave corners, thin shapes).
        const double d = -signed_distance(s, x, y).d;
        if (d > depth - 0.25 * dx && d < depth + 0.25 * dx) out.push_back({x, y});
      }
    }
  }
  return out;
}

}  // namespace

GridBounds Scene::domain() const {
  const double m = wall_thickness + excursion;
  return {-m, -m, length + m, 4.0 * height + m};
}

GridBounds Scene::grid() const {
  const double m = wall_thickness + excursion + 1e-9;
  return {-m, -wall_thickness - 1e-9, length + m, 1.5 * height + m};
}

void Scene::wall_normals(std::vector<double>& nx, std::vector<double>& ny) const {
  nx.assign(wall_mirror_x.size(), 0.0);
  ny.assign(wall_mirror_x.size(), 0.0);
  for (std::size_t k = 0; k < wall_mirror_x.size(); ++k) {
    const double mx = wall_mirror_x[k], my = wall_mirror_y[k], m = std::hypot(mx, my);
    if (m > 0.0) { nx[k] = mx / m; ny[k] = my / m; }
  }
}

std::vector<Solid> obstacle_solids(const CaseConfig& c) {
  std::vector<Solid> out;
  for (const ObstacleConfig& o : c.obstacles) {
    if (o.shape == ObstacleShape::circle) out.push_back(make_circle(o.x, o.y, o.radius, o.name));
    else if (o.shape == ObstacleShape::rectangle)
      out.push_back(make_rectangle(o.points[0][0], o.points[0][1], o.points[1][0], o.points[1][1], o.name));
    else out.push_back(make_polygon(o.points, o.name));
  }
  if (c.kind == CaseKind::solitary_wave && c.slope_angle > 0.0) {
    const double tan_a = std::tan(c.slope_angle * std::numbers::pi / 180.0);
    const double top = std::min(c.tank_height, (c.tank_length - c.slope_toe) * tan_a);
    const double x_top = c.slope_toe + top / tan_a;
    std::vector<std::array<double, 2>> v = {{c.slope_toe, 0.0}, {c.tank_length, 0.0}, {c.tank_length, top}};
    if (x_top < c.tank_length - 1e-12) v.push_back({x_top, top});
    out.push_back(make_polygon(v, "slope"));
  }
  if (c.kind == CaseKind::solitary_wave && c.baffle_height > 0.0)
    out.push_back(make_rectangle(c.baffle_x, 0.0, c.baffle_x + c.baffle_thickness, c.baffle_height, "baffle"));
  return out;
}

Scene build_scene(const CaseConfig& c, double excursion, Particles& P) {
  const double dx = c.dx;
  const int layers = c.wall_layers();
  const double L = c.tank_length, H = c.tank_height;
  const bool flume = c.kind == CaseKind::solitary_wave;
  P = Particles{};
  P.dx = dx;
  P.density = c.density;
  const std::size_t estimate = c.estimated_particles();
  for (auto* a : {&P.x, &P.y}) a->reserve(estimate);

  Scene scene;
  scene.length = L;
  scene.height = H;
  scene.wall_thickness = layers * dx;
  scene.excursion = excursion;
  // Bottom, left, right: the order in which the contact corrections are applied in a corner.
  scene.solids.push_back(make_half_plane(0.0, 1.0, 0.0, BodyId::tank, "bottom"));
  if (flume) scene.solids.push_back(make_half_plane(1.0, 0.0, 0.0, BodyId::piston, "piston"));
  else scene.solids.push_back(make_half_plane(1.0, 0.0, 0.0, BodyId::tank, "left wall"));
  scene.solids.push_back(make_half_plane(-1.0, 0.0, -L, BodyId::tank, "right wall"));
  const std::vector<Solid> obstacles = obstacle_solids(c);
  scene.solids.insert(scene.solids.end(), obstacles.begin(), obstacles.end());

  // Fluid.
  const double width = c.kind == CaseKind::dam_break ? c.column_width : L;
  const double depth = c.kind == CaseKind::dam_break ? c.column_height : c.water_depth;
  const long nw = std::lround(width / dx), nh = std::lround(depth / dx);
  std::mt19937_64 jitter_rng(static_cast<std::uint64_t>(c.jitter_seed));
  std::uniform_real_distribution<double> jitter(-c.jitter * dx, c.jitter * dx);
  for (long j = 0; j < nh; ++j)
    for (long i = 0; i < nw; ++i) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      bool clear = true;
      for (const Solid& s : obstacles) clear = clear && signed_distance(s, x, y).d >= 0.5 * dx * (1.0 - 1e-9);
      if (!clear) continue;
      if (c.jitter > 0.0) {
        const double ox = jitter(jitter_rng);
        P.add(x + ox, y + jitter(jitter_rng), ParticleKind::fluid);
      } else {
        P.add(x, y, ParticleKind::fluid);
      }
    }

  // Tank walls: bottom (corners included), right wall, and the left wall or the piston.
  WallDeduplicator dedup(dx);
  auto add_wall = [&](double x, double y, BodyId body) {
    P.add(x, y, ParticleKind::wall);
    scene.wall_rest_x.push_back(x);
    scene.wall_body.push_back(body);
    const auto m = mirror_offset(scene.solids, x, y);
    scene.wall_mirror_x.push_back(m[0]);
    scene.wall_mirror_y.push_back(m[1]);
    dedup.insert(x, y);
  };
  for (int k = 0; k < layers; ++k)
    for (long i = 0;; ++i) {
      const double x = (static_cast<double>(i) - layers + 0.5) * dx;
      if (x > L + layers * dx) break;
      add_wall(x, -(k + 0.5) * dx, BodyId::tank);
    }
  const long ns = static_cast<long>(std::floor(H / dx + 1e-9));
  for (int k = 0; k < layers; ++k)
    for (long j = 0; j < ns; ++j) {
      add_wall(-(k + 0.5) * dx, (j + 0.5) * dx, flume ? BodyId::piston : BodyId::tank);
      add_wall(L + (k + 0.5) * dx, (j + 0.5) * dx, BodyId::tank);
    }
  // Obstacles.
  for (const Solid& s : obstacles)
    for (const auto& p : surface_layers(s, dx, layers, L)) {
      if (p[1] < 0.0 || p[0] > L || (!flume && p[0] < 0.0)) continue;  // inside the tank walls
      if (dedup.near_existing(p[0], p[1])) continue;
      add_wall(p[0], p[1], BodyId::tank);
    }
  return scene;
}

}  // namespace isph
