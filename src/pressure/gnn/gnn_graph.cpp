#include "pressure/gnn/gnn_graph.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <utility>

namespace isph {
namespace {

// Bins the points into square cells of side r0 (counting sort, stable), then lists for each point
// the others within r0, sorted by index. The rows are searched in parallel, each thread its
// contiguous block of rows, the first thread's into the graph's arrays and the others' into their
// own (kept from call to call), which are then appended in row order: the graph does not depend
// on the thread count.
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
  GnnGraph::Scratch& s = g.scratch;
  s.cell.resize(n);
  s.sorted.resize(n);
  s.start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = pos(i);
    const int cx = std::min(nx - 1, static_cast<int>((p[0] - xmin) / r0));
    const int cy = std::min(ny - 1, static_cast<int>((p[1] - ymin) / r0));
    s.cell[i] = static_cast<std::uint32_t>(cy) * nx + cx;
    ++s.start[s.cell[i] + 1];
  }
  std::partial_sum(s.start.begin(), s.start.end(), s.start.begin());
  s.fill.assign(s.start.begin(), s.start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) s.sorted[s.fill[s.cell[i]]++] = static_cast<std::uint32_t>(i);

  const double r0sq = r0 * r0;
  const std::size_t threads = static_cast<std::size_t>(omp_get_max_threads());
  if (s.column.size() < threads) {
    s.column.resize(threads);
    s.weight.resize(threads);
  }
#pragma omp parallel num_threads(static_cast<int>(threads))
  {
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), team = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t lo = n * t / team, hi = n * (t + 1) / team;
    // The first block of rows goes into the graph's arrays, the others into their thread's own.
    // Each thread takes its arrays out for the search, so that their headers, written at every
    // edge, lie on its own stack and not on a cache line another thread reads or writes.
    std::vector<std::uint32_t>& column_home = t == 0 ? g.column : s.column[t];
    std::vector<float>& weight_home = t == 0 ? g.weight : s.weight[t];
    std::vector<std::uint32_t> column;
    std::vector<float> weight;
    column.swap(column_home);
    weight.swap(weight_home);
    column.clear();
    weight.clear();
    std::uint32_t* const offset = g.offset.data();
    std::vector<std::pair<std::uint32_t, float>> row;
    for (std::size_t i = lo; i < hi; ++i) {
      const auto pi = pos(i);
      const int cx = static_cast<int>(s.cell[i] % nx), cy = static_cast<int>(s.cell[i] / nx);
      row.clear();
      for (int b = std::max(cy - 1, 0); b <= std::min(cy + 1, ny - 1); ++b)
        for (int a = std::max(cx - 1, 0); a <= std::min(cx + 1, nx - 1); ++a) {
          const std::size_t c = static_cast<std::size_t>(b) * nx + a;
          for (std::uint32_t k = s.start[c]; k < s.start[c + 1]; ++k) {
            const std::uint32_t j = s.sorted[k];
            if (j == i) continue;
            const auto pj = pos(j);
            const double dx = pi[0] - pj[0], dy = pi[1] - pj[1], r2 = dx * dx + dy * dy;
            if (r2 >= r0sq || r2 == 0.0) continue;
            row.emplace_back(j, static_cast<float>(r0 / std::sqrt(r2) - 1.0));
          }
        }
      // By column (rows are short: insertion sort; the columns are distinct).
      for (std::size_t a = 1; a < row.size(); ++a) {
        const auto e = row[a];
        std::size_t b = a;
        for (; b > 0 && row[b - 1].first > e.first; --b) row[b] = row[b - 1];
        row[b] = e;
      }
      double sum = 0.0;
      for (const auto& e : row) sum += e.second;
      const double scale = normalised && sum > 0.0 ? 1.0 / sum : 1.0;
      for (const auto& e : row) {
        column.push_back(e.first);
        weight.push_back(static_cast<float>(e.second * scale));
      }
      offset[i + 1] = static_cast<std::uint32_t>(row.size());
    }
    column.swap(column_home);
    weight.swap(weight_home);
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) g.offset[i + 1] += g.offset[i];
      g.column.resize(g.offset[n]);
      g.weight.resize(g.offset[n]);
    }
    if (t > 0 && !column_home.empty()) {
      const std::size_t at = g.offset[lo];
      std::memcpy(g.column.data() + at, column_home.data(), column_home.size() * sizeof(std::uint32_t));
      std::memcpy(g.weight.data() + at, weight_home.data(), weight_home.size() * sizeof(float));
    }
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
