#pragma once
// Particle state in structure-of-arrays form. Fluid particles occupy [0, n_fluid), wall particles
// [n_fluid, size()). Everything a restart needs is here; scratch data lives with the stages.
#include <cstdint>
#include <vector>

namespace isph {

enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1 };

struct Particles {
  std::size_t n_fluid = 0;
  double dx = 0.0;      // initial spacing [m]; every particle has volume dx^2
  double density = 0.0; // reference density rho0 [kg/m^3]

  std::vector<std::int64_t> id;  // stable identity, survives reordering
  std::vector<double> x, y;      // position [m]
  std::vector<double> u, v;      // velocity [m/s] (walls: wall velocity)
  // Acceleration of the wall particles [m/s^2], wall particle i at [i - n_fluid] (the fluid's
  // acceleration is not state).
  std::vector<double> wall_ax, wall_ay;
  std::vector<double> p;         // pressure [Pa]
  std::vector<double> p_s;       // hydrostatic reference rho g z [Pa]
  std::vector<std::uint8_t> free_surface;  // 1 on free-surface particles
  std::vector<double> density_ratio;       // kernel sum / lattice kernel sum

  std::size_t size() const { return x.size(); }
  std::size_t n_wall() const { return size() - n_fluid; }
  bool is_fluid(std::size_t i) const { return i < n_fluid; }
  double volume() const { return dx * dx; }
  double mass() const { return density * dx * dx; }

  // Appends a particle; fluid particles must all be added before the first wall particle.
  void add(double px, double py, ParticleKind kind);
  // Reorders the fluid range by `order` (a permutation of [0, n_fluid)), through `scratch`
  // (n_fluid doubles).
  void permute_fluid(const std::vector<std::uint32_t>& order, double* scratch);
};

}  // namespace isph
