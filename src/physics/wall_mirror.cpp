#include "physics/wall_mirror.hpp"

#include <cmath>

namespace isph {
namespace {

// Turns the kernel values w of the fluid particles `cand` around (mx, my) into the linear
// moving-least-squares weights there; false (w left as it was) where they are ill conditioned
// or extrapolate.
bool linear_weights(const Particles& P, double mx, double my, double inv_h, const std::uint32_t* cand,
                    std::size_t count, double* w) {
  if (count < 3) return false;
  // M = sum W [1, d][1, d]^T with d = (r_j - r_m) / h; the weights W_j (1, d_j) . M^-1 e1.
  double m00 = 0, m01 = 0, m02 = 0, m11 = 0, m12 = 0, m22 = 0;
  for (std::size_t a = 0; a < count; ++a) {
    const double dx = (P.x[cand[a]] - mx) * inv_h, dy = (P.y[cand[a]] - my) * inv_h;
    m00 += w[a]; m01 += w[a] * dx; m02 += w[a] * dy;
    m11 += w[a] * dx * dx; m12 += w[a] * dx * dy; m22 += w[a] * dy * dy;
  }
  // M^-1 e1 from the cofactors of M's first row.
  const double c0 = m11 * m22 - m12 * m12, c1 = m02 * m12 - m01 * m22, c2 = m01 * m12 - m02 * m11;
  const double det = m00 * c0 + m01 * c1 + m02 * c2;
  // det / m00^3 is about 0.1 in a full support and 0 where the particles lie on a line.
  if (!(det > 1e-3 * m00 * m00 * m00)) return false;
  const double b0 = c0 / det, b1 = c1 / det, b2 = c2 / det;
  const auto weight = [&](std::size_t a) {
    const double dx = (P.x[cand[a]] - mx) * inv_h, dy = (P.y[cand[a]] - my) * inv_h;
    return w[a] * (b0 + b1 * dx + b2 * dy);
  };
  double magnitude = 0.0;
  for (std::size_t a = 0; a < count; ++a) magnitude += std::abs(weight(a));
  if (magnitude >= 2.0) return false;
  for (std::size_t a = 0; a < count; ++a) w[a] = weight(a);
  return true;
}

}  // namespace

void WallMirrorStencils::compute(const Particles& P, const NeighbourSearch& search, const CubicSpline2D& kernel,
                                 const std::vector<double>& mirror_x, const std::vector<double>& mirror_y) {
  const std::size_t nf = P.n_fluid, nw = P.size() - nf;
  const auto image_x = [&](std::size_t k) { return P.x[nf + k] + mirror_x[k]; };
  const auto image_y = [&](std::size_t k) { return P.y[nf + k] + mirror_y[k]; };
  const auto each_fluid_neighbour = [&](std::size_t k, auto&& f) {
    const double mx = image_x(k), my = image_y(k);
    search.for_each_candidate(mx, my, [&](std::uint32_t j) {
      if (j >= nf) return;
      const double ex = P.x[j] - mx, ey = P.y[j] - my, r2 = ex * ex + ey * ey;
      if (kernel.inside_support_squared(r2)) f(j, kernel.value_inside_support(std::sqrt(r2)));
    });
  };
  start.assign(nw + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nw; ++k) {
    std::uint32_t c = 0;
    each_fluid_neighbour(k, [&](std::uint32_t, double) { ++c; });
    start[k + 1] = c;
  }
  for (std::size_t k = 0; k < nw; ++k) start[k + 1] += start[k];
  index.resize(start[nw]);
  weight.resize(start[nw]);
  taken.assign(nw, 0);
  const double inv_h = 1.0 / kernel.h();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nw; ++k) {
    std::uint32_t c = start[k];
    each_fluid_neighbour(k, [&](std::uint32_t j, double w) { index[c] = j; weight[c] = w; ++c; });
    taken[k] = linear_weights(P, image_x(k), image_y(k), inv_h, index.data() + start[k], start[k + 1] - start[k],
                              weight.data() + start[k]);
  }
}

}  // namespace isph
