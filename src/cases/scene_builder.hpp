#pragma once
// Builds the particles and solids of a case. Fluid particles sit on the lattice
// ((i + 1/2) dx, (j + 1/2) dx) inside the water region (the column of a dam break; the still
// water of a sloshing tank or a flume), minus the lattice points closer than dx/2 to an
// obstacle. The tank walls are `layers` rows of wall particles on the same lattice outside the
// tank, corners filled; a flume has a piston wavemaker instead of a left wall. Obstacles are
// filled with `layers` rows of wall particles that follow their surface (offset copies of each
// edge, concentric rings of a circle).
#include <vector>

#include "cases/case_config.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "geometry/solids.hpp"

namespace isph {

struct Scene {
  double length = 0.0, height = 0.0;  // inner tank, x in [0, length], y in [0, height] (rest frame)
  double wall_thickness = 0.0;        // layers * dx
  double excursion = 0.0;             // the largest displacement of a moving wall
  std::vector<Solid> solids;          // tank, piston, obstacles
  // Per wall particle (index i - n_fluid): its rest x and the body it moves with (bodies move
  // horizontally only, so a wall particle keeps its y).
  std::vector<double> wall_rest_x;
  std::vector<BodyId> wall_body;
  // Per wall particle, the offset from its rest position to its mirror image across the nearest
  // face of the fluid region (mirror_offset; physics/wall_wetness.hpp).
  std::vector<double> wall_mirror_x, wall_mirror_y;

  // The region outside which a particle has left the domain (a divergence).
  GridBounds domain() const;
  // Bounds for the neighbour grid (particles above are clamped into the top cells).
  GridBounds grid() const;
  // Per wall particle, the unit normal into the fluid: the direction of its mirror offset (0 where
  // the offset is 0).
  void wall_normals(std::vector<double>& nx, std::vector<double>& ny) const;
};

// The obstacles of a case as solids (fixed to the tank): [[obstacles]] plus a flume's slope and baffle.
std::vector<Solid> obstacle_solids(const CaseConfig& config);

// `excursion`: the largest displacement of a moving wall over the run (BodyMotions::max_excursion).
Scene build_scene(const CaseConfig& config, double excursion, Particles& particles);

}  // namespace isph
