#pragma once
// Wet and dry wall particles. A wall particle stands in for the fluid beyond the wall face.
// Above the free surface there is no fluid beside it, and such a dry wall particle, counted in a
// fluid particle's kernel sum and quadrant tests, makes a particle at the contact line look
// surrounded by fluid: its density ratio nears the 0.9 of the detection's density test, it loses
// its free-surface flag from step to step (and gets a pressure at the surface), and the
// particles under it look compressed against the density reference r0(z) of a flat surface.
//
// A wall particle's mirror image is its reflection across the nearest face of the fluid region:
// the fluid it stands in for. Its wetness is 1 where a fluid particle lies within dx/2 of the
// mirror image, 0 where none lies within dx, and linear in the nearest distance between, so that
// it changes continuously as the contact line moves along the wall. It weighs the wall particles
// in the density ratio and the free-surface detection only: the pressure gradient, divergence
// and Laplacian keep every wall particle (leaving the dry ones out of them made the sloshing at
// the paper's settings far worse; README, "Clean pressure").
#include <vector>

#include "core/neighbour_search.hpp"
#include "core/particles.hpp"

namespace isph {

// wetness[k] for wall particle n_fluid + k, whose mirror offset (geometry/solids.hpp,
// Scene::wall_mirror_x/y) is (mirror_x[k], mirror_y[k]) (bodies translate, so the offsets stay
// fixed). `search` holds the particles binned no longer
// ago than the last neighbour-list build (its cells reach a spacing beyond any mirror image).
void compute_wall_wetness(const Particles& particles, const NeighbourSearch& search, const std::vector<double>& mirror_x,
                          const std::vector<double>& mirror_y, std::vector<double>& wetness);

}  // namespace isph
