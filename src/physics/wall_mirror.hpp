#pragma once
// The fluid pressure at each wall particle's mirror image, as weights on the fluid particles
// (the wall pressure of solver.wall_pressure = "mirror").
//
// A wall particle stands in for the fluid beyond the wall face; its mirror image r_m = r_w + o
// (o = Scene::wall_mirror_x/y, twice its depth behind the face, along the face's normal) lies in
// the fluid it stands in for. The wall pressure that continues the fluid's across the face along
// the normal alone is p_w = p(r_m) - rho0 (g - a_w).o: the Neumann condition
// dp/dn = rho0 (g - a_w).n of the momentum equation at the wall, with the fluid's own pressure
// along it. Eq. (20) instead continues each fluid neighbour's pressure from where that neighbour
// is, by rho0 (g - a_w).(r_w - r_j): hydrostatic along the wall as well as across it, which
// departs from the fluid's where it accelerates, and goes past the free surface's p = 0 at the
// contact line (docs/clean_pressure.md, "Built: the wall pressure at the mirror image").
//
// p(r_m) is interpolated from the fluid particles within the kernel support of r_m (free-surface
// particles with their prescribed pressure among them) by the moving-least-squares weights that
// reproduce a linear field. Where those are ill conditioned, or extrapolate (the sum of their
// magnitudes 2 or more: an image at or above the free surface, at the contact line), the wall
// particle keeps Eq. (20): Shepard weights there fed the particle noise (Eq. 23 error 31 % at
// L/dx 50) and linear extrapolation made it worse too.
#include <cstdint>
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"

namespace isph {

struct WallMirrorStencils {
  // Wall particle k = i - n_fluid interpolates at its mirror image from fluid particles
  // index[start[k] .. start[k + 1]) with weights weight[...] (summing to 1), where taken[k].
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> index;
  std::vector<double> weight;
  std::vector<std::uint8_t> taken;

  bool applies(std::size_t k) const { return taken[k] != 0; }

  // `search` holds the particles binned no longer ago than the last neighbour-list build, with
  // cells of at least the kernel support plus the skin, and the particles have moved less than
  // half the skin since (Simulation's search).
  void compute(const Particles& particles, const NeighbourSearch& search, const CubicSpline2D& kernel,
               const std::vector<double>& mirror_x, const std::vector<double>& mirror_y);
};

}  // namespace isph
