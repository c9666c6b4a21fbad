#include "pressure/ppe_assembly.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/work_array.hpp"

namespace isph {

void PpeSystem::assemble(const PpeInputs& in) {
  const Particles& P = in.particles;
  const NeighbourList& list = in.pairs.neighbours;
  const PairGeometry& pg = in.pairs;
  const OperatorContext ctx{P, pg};
  const std::size_t n = P.size(), nf = P.n_fluid;
  const double rho0 = P.density;

  // Which particles are unknowns.
  const bool every_particle = layout_ == PpeLayout::every_particle;
  row_of_.resize(n);
  unknown_.resize(n);
  particle_of_.clear();
  unknowns_ = 0;
  wall_weight_sum_.resize(n - nf);  // by wall particle
  if (in.surface_pressure) prescribed_.assign(n, 0.0);
  else prescribed_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    bool active;
    if (i < nf) {
      active = !P.free_surface[i];
      if (!active && in.surface_pressure) prescribed_[i] = in.surface_pressure[i];
    } else {
      double s = 0.0;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.index[k];
        s += pg.w(P.x[i] - P.x[j], P.y[i] - P.y[j]);
      }
      wall_weight_sum_[i - nf] = s;
      active = s > 0.0;
    }
    unknown_[i] = active;
    unknowns_ += active;
    if (!active && !every_particle) {
      row_of_[i] = no_row;
      continue;
    }
    row_of_[i] = static_cast<std::uint32_t>(particle_of_.size());
    particle_of_.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t rows = particle_of_.size();
  a_.rows = rows;
  a_.row_start.resize(rows + 1);
  a_.diag.resize(rows);
  b_.resize(rows);
  gamma_.assign(nf, 0.0);

  // Row lengths: the diagonal plus every unknown neighbour (all of them inside the kernel
  // support); a placeholder row the diagonal alone.
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = particle_of_[r];
    std::uint32_t len = 1;
    if (unknown_[i])
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k)
        if (unknown_[list.index[k]]) ++len;
    a_.row_start[r + 1] = len;
  }
  a_.row_start[0] = 0;
  for (std::size_t r = 0; r < rows; ++r) a_.row_start[r + 1] += a_.row_start[r];
  const std::size_t nnz = a_.row_start[rows];
  resize_for_overwrite(a_.col, nnz);
  resize_for_overwrite(a_.val, nnz);

  const double dt = in.dt, alpha = in.alpha;
  const bool normal_velocity = in.u_star && in.v_star && in.wall_normal_x && in.wall_normal_y;
  const double share = in.normal_velocity_share;
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = particle_of_[r];
    std::uint32_t* col = a_.col.data() + a_.row_start[r];
    double* val = a_.val.data() + a_.row_start[r];
    std::uint32_t len = 1;
    col[0] = static_cast<std::uint32_t>(r);
    double diag = 0.0, rhs = 0.0;
    if (!unknown_[i]) {  // a placeholder (every_particle layout): x = 0
      val[0] = 1.0;
      b_[r] = 0.0;
      a_.diag[r] = a_.row_start[r];
      continue;
    }
    if (i < nf) {
      double known = 0.0;  // the prescribed neighbours' share, moved to the right-hand side
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const double c = in.laplacian ? in.laplacian[k] : in.conventional.laplacian_coefficient(ctx, i, k);
        diag += c;
        const std::uint32_t j = list.index[k];
        if (unknown_[j]) { col[len] = row_of_[j]; val[len] = -c; ++len; }
        else known += c * prescribed(j);
      }
      const double reference = in.density_reference ? in.density_reference[i] : 1.0;
      const double gamma = alpha * rho0 * (1.0 - P.density_ratio[i] / reference) / dt + (1.0 - alpha) * rho0 * in.divergence[i];
      gamma_[i] = gamma;
      rhs = -gamma / dt + known;
      if (in.dirichlet_share && in.dirichlet_share[i] > 0.0) {
        const double keep = 1.0 - in.dirichlet_share[i];
        for (std::uint32_t a = 1; a < len; ++a) val[a] *= keep;
        rhs *= keep;
        // The Dirichlet row the blend tends to: p_i = the surface pressure given (0 without one).
        if (in.surface_pressure) rhs += in.dirichlet_share[i] * diag * in.surface_pressure[i];
      }
    } else {
      const double inv_s = 1.0 / wall_weight_sum_[i - nf];
      const double gx = in.gravity_x - P.wall_ax[i - nf], gy = in.gravity_y - P.wall_ay[i - nf];
      const double nx = normal_velocity ? in.wall_normal_x[i - nf] : 0.0, ny = normal_velocity ? in.wall_normal_y[i - nf] : 0.0;
      diag = 1.0;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.index[k];
        const double rx = P.x[i] - P.x[j], ry = P.y[i] - P.y[j];
        const double w = pg.w(rx, ry) * inv_s;
        rhs += rho0 * w * (gx * rx + gy * ry);
        if (normal_velocity) {
          const double dn = -(rx * nx + ry * ny);
          const double un = (in.u_star[j] - in.u_star[i]) * nx + (in.v_star[j] - in.v_star[i]) * ny;
          rhs -= share * rho0 * w * dn * un / dt;
        }
        if (unknown_[j]) { col[len] = row_of_[j]; val[len] = -w; ++len; }
        else rhs += w * prescribed(j);
      }
    }
    val[0] = diag;
    b_[r] = rhs;
    // Sort the row by column (rows are short: insertion sort); every_particle: the entries after
    // the diagonal.
    const std::uint32_t first = every_particle ? 1 : 0;
    for (std::uint32_t a = first + 1; a < len; ++a) {
      const std::uint32_t c = col[a];
      const double v = val[a];
      std::uint32_t b = a;
      while (b > first && col[b - 1] > c) { col[b] = col[b - 1]; val[b] = val[b - 1]; --b; }
      col[b] = c; val[b] = v;
    }
    a_.diag[r] = static_cast<std::uint32_t>(std::find(col, col + len, static_cast<std::uint32_t>(r)) - col) + a_.row_start[r];
  }

  // Scale the wall rows (serial sum: the result must not depend on the thread count).
  double diag_sum = 0.0;
  std::size_t diag_count = 0;
  for (std::size_t r = 0; r < rows; ++r)
    if (particle_of_[r] < nf && unknown_[particle_of_[r]]) { diag_sum += a_.val[a_.diag[r]]; ++diag_count; }
  const double scale = diag_count > 0 ? diag_sum / double(diag_count) : 1.0;
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    if (particle_of_[r] < nf || !unknown_[particle_of_[r]]) continue;
    for (std::uint32_t k = a_.row_start[r]; k < a_.row_start[r + 1]; ++k) a_.val[k] *= scale;
    b_[r] *= scale;
  }
  pin_floating_groups(nf);
}

void PpeSystem::pin_floating_groups(std::size_t nf) {
  // A row is anchored where it is strictly diagonally dominant: a Dirichlet value entered it.
  // Every row the matrix's graph connects to an anchored one is tied to that value; the rows
  // left over form the floating groups. The graph is the matrix's pattern, which is symmetric
  // (a row has a column for every unknown neighbour, and pairs are symmetric), so a group is a
  // connected component. Found breadth first from all anchored rows at once, a level a pass over
  // the rows on all threads: which rows a level reaches does not depend on the order they are
  // taken in. A row's state: not reached; in one of the two levels in hand (the frontier and the
  // next, alternating); done.
  constexpr std::uint8_t unreached = 0, done = 1, level_state[2] = {2, 3};
  const std::size_t rows = a_.rows;
  reached_.resize(rows);
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    double off = 0.0;
    for (std::uint32_t k = a_.row_start[r]; k < a_.row_start[r + 1]; ++k)
      if (k != a_.diag[r]) off += std::abs(a_.val[k]);
    reached_[r] = a_.val[a_.diag[r]] > off * (1.0 + 1e-9) ? level_state[0] : unreached;
  }
  for (int level = 0;; ++level) {
    const std::uint8_t frontier = level_state[level & 1], next = level_state[(level + 1) & 1];
    bool grew = false;
#pragma omp parallel for schedule(static) reduction(|| : grew)
    for (std::size_t r = 0; r < rows; ++r) {
      if (std::atomic_ref<std::uint8_t>(reached_[r]).load(std::memory_order_relaxed) != frontier) continue;
      for (std::uint32_t k = a_.row_start[r]; k < a_.row_start[r + 1]; ++k) {
        std::atomic_ref<std::uint8_t> q(reached_[a_.col[k]]);
        if (q.load(std::memory_order_relaxed) == unreached) {
          q.store(next, std::memory_order_relaxed);
          grew = true;
        }
      }
      std::atomic_ref<std::uint8_t>(reached_[r]).store(done, std::memory_order_relaxed);
    }
    if (!grew) break;
  }
  floating_.clear();
  for (std::size_t r = 0; r < rows; ++r) {
    if (reached_[r] != unreached || particle_of_[r] >= nf) continue;
    for (std::uint32_t k = a_.row_start[r]; k < a_.row_start[r + 1]; ++k) a_.val[k] = 0.0;
    a_.val[a_.diag[r]] = 1.0;
    b_[r] = 0.0;
    floating_.push_back(particle_of_[r]);
  }
}

}  // namespace isph
