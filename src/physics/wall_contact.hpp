#pragma once
// The kinematic wall condition u.n = U.n (Eq. 3) for fluid particles that touch a wall.
// Interior particles are kept off the walls by the PPE, but free-surface particles have p = 0
// prescribed and nothing else stops them: a thin jet or a front tip sliding along the bed would
// otherwise cross it. A fluid particle closer than dx/2 to a wall face loses the part of its
// velocity that moves it into the wall, and one closer than dx/4 is put back at dx/4.
#include <vector>

#include "core/particles.hpp"

namespace isph {

// A straight wall face: the points p0 + s (p1 - p0), s in [0, 1], with the unit normal n pointing
// into the fluid.
struct WallFace {
  double x0, y0, x1, y1;
  double nx, ny;
  double u = 0.0, v = 0.0;  // face velocity
};

// Applies the condition to every fluid particle; returns the number of particles corrected.
std::size_t enforce_wall_contact(Particles& particles, const std::vector<WallFace>& faces);

}  // namespace isph
