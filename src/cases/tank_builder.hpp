#pragma once
// Builds the particles of a dam-break case: a rectangular water column against the left wall of
// an open rectangular tank. Fluid particles sit on the lattice ((i + 1/2) dx, (j + 1/2) dx); the
// left, right and bottom walls are `layers` rows of wall particles on the same lattice outside
// the tank, corners filled.
#include "cases/case_config.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/wall_contact.hpp"

namespace isph {

struct TankGeometry {
  double length = 0.0, height = 0.0;  // inner tank, x in [0, length], y in [0, height]
  double wall_thickness = 0.0;        // layers * dx
  // The region outside which a particle has left the domain (a divergence).
  GridBounds domain() const;
  // The wall faces in contact with the fluid: bottom, left and right.
  std::vector<WallFace> faces() const;
  // Bounds for the neighbour grid (particles above are clamped into the top cells).
  GridBounds grid() const;
};

TankGeometry build_dam_break(const CaseConfig& config, Particles& particles);

}  // namespace isph
