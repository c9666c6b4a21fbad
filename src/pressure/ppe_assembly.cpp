#include "pressure/ppe_assembly.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/work_array.hpp"

namespace isph {
namespace {

// A row's state in the search for floating groups (pin_floating_groups): not reached; done; or in
// one of the two levels in hand (the frontier and the next, alternating). Anchored rows start in
// the first level.
constexpr std::uint8_t kUnreached = 0, kDone = 1, kLevel[2] = {2, 3};

// Whether a row is anchored: strictly diagonally dominant, so that a Dirichlet value entered it.
// Entry d of the row's n values is the diagonal.
std::uint8_t anchor_state(const double* val, std::uint32_t n, std::uint32_t d) {
  double off = 0.0;
  for (std::uint32_t a = 0; a < n; ++a)
    if (a != d) off += std::abs(val[a]);
  return val[d] > off * (1.0 + 1e-9) ? kLevel[0] : kUnreached;
}

// Whether wall particle k's row takes the pressure at its mirror image (PpeInputs::wall_mirror).
bool mirrored(const PpeInputs& in, std::size_t k) {
  return in.wall_mirror && in.wall_mirror->applies(k);
}

}  // namespace

void PpeSystem::assemble(const PpeInputs& in, PpeContents contents) {
  contents_ = contents;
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
      active = s > 0.0 || mirrored(in, i - nf);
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
  // support); a placeholder row the diagonal alone, and so a fluid row of the network's inputs.
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = particle_of_[r];
    std::uint32_t len = 1;
    if (unknown_[i] && i >= nf && mirrored(in, i - nf)) {
      const WallMirrorStencils& m = *in.wall_mirror;
      for (std::uint32_t a = m.start[i - nf]; a < m.start[i - nf + 1]; ++a)
        if (unknown_[m.index[a]]) ++len;
    } else if (unknown_[i] && row_stored(i, nf)) {
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k)
        if (unknown_[list.index[k]]) ++len;
    }
    a_.row_start[r + 1] = len;
  }
  a_.row_start[0] = 0;
  for (std::size_t r = 0; r < rows; ++r) a_.row_start[r + 1] += a_.row_start[r];
  const std::size_t nnz = a_.row_start[rows];
  if (!whole() && a_.col.capacity() > 2 * nnz) {  // the whole system's storage, no longer needed
    std::vector<std::uint32_t>().swap(a_.col);
    std::vector<double>().swap(a_.val);
  }
  resize_for_overwrite(a_.col, nnz);
  resize_for_overwrite(a_.val, nnz);
  reached_.resize(rows);

  const double dt = in.dt, alpha = in.alpha;
  const bool normal_velocity = in.u_star && in.v_star && in.wall_normal_x && in.wall_normal_y;
  const double share = in.normal_velocity_share;
#pragma omp parallel
  {
  // A fluid row of the network's inputs is formed here, and only its diagonal kept.
  std::vector<std::uint32_t> row_col;
  std::vector<double> row_val;
#pragma omp for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = particle_of_[r];
    const bool kept = row_stored(i, nf);
    if (!kept && row_col.size() < list.count(i) + 1) {
      row_col.resize(list.count(i) + 1);
      row_val.resize(list.count(i) + 1);
    }
    std::uint32_t* col = kept ? a_.col.data() + a_.row_start[r] : row_col.data();
    double* val = kept ? a_.val.data() + a_.row_start[r] : row_val.data();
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
      const double s = wall_weight_sum_[i - nf], inv_s = s > 0.0 ? 1.0 / s : 0.0;
      const double gx = in.gravity_x - P.wall_ax[i - nf], gy = in.gravity_y - P.wall_ay[i - nf];
      const double nx = normal_velocity ? in.wall_normal_x[i - nf] : 0.0, ny = normal_velocity ? in.wall_normal_y[i - nf] : 0.0;
      diag = 1.0;
      const bool mirror = mirrored(in, i - nf);
      if (mirror) {  // the pressure at the mirror image, continued along the normal
        const WallMirrorStencils& m = *in.wall_mirror;
        rhs -= rho0 * (gx * in.wall_mirror_x[i - nf] + gy * in.wall_mirror_y[i - nf]);
        for (std::uint32_t a = m.start[i - nf]; a < m.start[i - nf + 1]; ++a) {
          const std::uint32_t j = m.index[a];
          if (unknown_[j]) { col[len] = row_of_[j]; val[len] = -m.weight[a]; ++len; }
          else rhs += m.weight[a] * prescribed(j);
        }
      }
      if (!mirror || normal_velocity)
        for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
          const std::uint32_t j = list.index[k];
          const double rx = P.x[i] - P.x[j], ry = P.y[i] - P.y[j];
          const double w = pg.w(rx, ry) * inv_s;
          if (normal_velocity) {
            const double dn = -(rx * nx + ry * ny);
            const double un = (in.u_star[j] - in.u_star[i]) * nx + (in.v_star[j] - in.v_star[i]) * ny;
            rhs -= share * rho0 * w * dn * un / dt;
          }
          if (mirror) continue;
          rhs += rho0 * w * (gx * rx + gy * ry);
          if (unknown_[j]) { col[len] = row_of_[j]; val[len] = -w; ++len; }
          else rhs += w * prescribed(j);
        }
    }
    val[0] = diag;
    b_[r] = rhs;
    // A fluid row's anchor state, its off-diagonal magnitudes summed in the pairs' order; a wall
    // row's comes after its scaling, below.
    if (i < nf) reached_[r] = anchor_state(val, len, 0);
    if (!kept) {  // a fluid row of the network's inputs: its diagonal alone
      a_.col[a_.row_start[r]] = static_cast<std::uint32_t>(r);
      a_.val[a_.row_start[r]] = diag;
      a_.diag[r] = a_.row_start[r];
      continue;
    }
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
  // Which wall and placeholder rows are anchored (the fluid rows were marked as they were formed).
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = particle_of_[r];
    if (i >= nf || !unknown_[i])
      reached_[r] = anchor_state(a_.val.data() + a_.row_start[r], a_.row_start[r + 1] - a_.row_start[r],
                                 a_.diag[r] - a_.row_start[r]);
  }
  pin_floating_groups(list, nf);
}

void PpeSystem::pin_floating_groups(const NeighbourList& list, std::size_t nf) {
  // Every row the matrix's graph connects to an anchored one is tied to that row's Dirichlet
  // value; the rows left over form the floating groups. The graph is the matrix's pattern, which
  // is symmetric (a row has a column for every unknown neighbour, and pairs are symmetric), so a
  // group is a connected component. Found breadth first from all anchored rows at once, a level a
  // pass over the rows on all threads: which rows a level reaches does not depend on the order
  // they are taken in. A fluid row of the network's inputs, not kept, has its columns read from
  // the pairs: its unknown neighbours' rows.
  const std::size_t rows = a_.rows;
  for (int level = 0;; ++level) {
    const std::uint8_t frontier = kLevel[level & 1], next = kLevel[(level + 1) & 1];
    bool grew = false;
#pragma omp parallel for schedule(static) reduction(|| : grew)
    for (std::size_t r = 0; r < rows; ++r) {
      if (std::atomic_ref<std::uint8_t>(reached_[r]).load(std::memory_order_relaxed) != frontier) continue;
      const auto reach = [&](std::uint32_t c) {
        std::atomic_ref<std::uint8_t> q(reached_[c]);
        if (q.load(std::memory_order_relaxed) == kUnreached) {
          q.store(next, std::memory_order_relaxed);
          grew = true;
        }
      };
      const std::size_t i = particle_of_[r];
      if (row_stored(i, nf)) {
        for (std::uint32_t k = a_.row_start[r]; k < a_.row_start[r + 1]; ++k) reach(a_.col[k]);
      } else {
        for (std::uint32_t k = list.begin(i); k < list.end(i); ++k)
          if (unknown_[list.index[k]]) reach(row_of_[list.index[k]]);
      }
      std::atomic_ref<std::uint8_t>(reached_[r]).store(kDone, std::memory_order_relaxed);
    }
    if (!grew) break;
  }
  floating_.clear();
  for (std::size_t r = 0; r < rows; ++r) {
    if (reached_[r] != kUnreached || particle_of_[r] >= nf) continue;
    for (std::uint32_t k = a_.row_start[r]; k < a_.row_start[r + 1]; ++k) a_.val[k] = 0.0;
    a_.val[a_.diag[r]] = 1.0;
    b_[r] = 0.0;
    floating_.push_back(particle_of_[r]);
  }
}

}  // namespace isph
