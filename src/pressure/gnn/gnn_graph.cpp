#include "pressure/gnn/gnn_graph.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <array>
#include <utility>

namespace isph {
namespace {

// Bins the points into square cells of side r0 (counting sort, stable), then lists for each point
// the others within r0, sorted by index.
template <class Pos>
void build(Pos pos, std::size_t n, double r0, bool normalised, GnnGraph& g) {
  g.nodes = n;
  g.offset.assign(n + 1, 0);
  g.column.clear();
  g.weight.clear();
  if (n == 0) return;
  double xmin = pos(0)[0], xmax = xmin, ymin = pos(0)[1], ymax = ymin;
  for (std::size_t i = 1; i < n; ++i) {
    const auto p = pos(i);
    xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  }
  const int nx = static_cast<int>((xmax - xmin) / r0) + 1, ny = static_cast<int>((ymax - ymin) / r0) + 1;
  auto cell_of = [&](double px, double py) {
    const int cx = std::min(nx - 1, static_cast<int>((px - xmin) / r0));
    const int cy = std::min(ny - 1, static_cast<int>((py - ymin) / r0));
    return std::pair<int, int>{cx, cy};
  };
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx) * ny + 1, 0), sorted(n);
  std::vector<std::uint32_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = pos(i);
    const auto [cx, cy] = cell_of(p[0], p[1]);
    cell[i] = static_cast<std::uint32_t>(cy) * nx + cx;
    ++start[cell[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
  }
  const double r0sq = r0 * r0;
  std::vector<std::pair<std::uint32_t, float>> row;
  for (std::size_t i = 0; i < n; ++i) {
    const auto pi = pos(i);
    const int cx = static_cast<int>(cell[i] % nx), cy = static_cast<int>(cell[i] / nx);
    row.clear();
    for (int b = std::max(cy - 1, 0); b <= std::min(cy + 1, ny - 1); ++b)
      for (int a = std::max(cx - 1, 0); a <= std::min(cx + 1, nx - 1); ++a) {
        const std::size_t c = static_cast<std::size_t>(b) * nx + a;
        for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
          const std::uint32_t j = sorted[k];
          if (j == i) continue;
          const auto pj = pos(j);
          const double dx = pi[0] - pj[0], dy = pi[1] - pj[1], r2 = dx * dx + dy * dy;
          if (r2 >= r0sq || r2 == 0.0) continue;
          row.emplace_back(j, static_cast<float>(r0 / std::sqrt(r2) - 1.0));
        }
      }
    std::sort(row.begin(), row.end());
    double sum = 0.0;
    for (const auto& e : row) sum += e.second;
    const double scale = normalised && sum > 0.0 ? 1.0 / sum : 1.0;
    for (const auto& e : row) {
      g.column.push_back(e.first);
      g.weight.push_back(static_cast<float>(e.second * scale));
    }
    g.offset[i + 1] = static_cast<std::uint32_t>(g.column.size());
  }
}

}  // namespace

void build_gnn_graph(const double* x, const double* y, std::size_t n, double r0, bool normalised, GnnGraph& out) {
  build([&](std::size_t i) { return std::array<double, 2>{x[i], y[i]}; }, n, r0, normalised, out);
}

void build_gnn_graph(const float* xy, std::size_t n, double r0, bool normalised, GnnGraph& out) {
  build([&](std::size_t i) { return std::array<double, 2>{xy[2 * i], xy[2 * i + 1]}; }, n, r0, normalised, out);
}

}  // namespace isph
