#include "core/particles.hpp"

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace isph {

void Particles::add(double px, double py, ParticleKind kind) {
  if (kind == ParticleKind::fluid && n_fluid != size())
    throw std::logic_error("fluid particles must be added before wall particles");
  id.push_back(static_cast<std::int64_t>(size()));
  x.push_back(px); y.push_back(py);
  for (auto* a : {&u, &v, &p, &p_s}) a->push_back(0.0);
  free_surface.push_back(0);
  density_ratio.push_back(1.0);
  if (kind == ParticleKind::fluid) {
    ++n_fluid;
  } else {
    wall_ax.push_back(0.0);
    wall_ay.push_back(0.0);
  }
}

namespace {
// a[k] = a[order[k]] for k < order.size(), through `scratch`. Every array goes through the same
// doubles: the values as they are, the ids as their bits (copied, never read as doubles), the
// flags converted (0 and 1 are exact).
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& order, double* scratch) {
  static_assert(sizeof(T) <= sizeof(double));
  const std::size_t n = order.size();
  if constexpr (std::is_same_v<T, std::int64_t>) {
    for (std::size_t k = 0; k < n; ++k) std::memcpy(scratch + k, &a[order[k]], sizeof(T));
    for (std::size_t k = 0; k < n; ++k) std::memcpy(&a[k], scratch + k, sizeof(T));
  } else {
    for (std::size_t k = 0; k < n; ++k) scratch[k] = static_cast<double>(a[order[k]]);
    for (std::size_t k = 0; k < n; ++k) a[k] = static_cast<T>(scratch[k]);
  }
}
}  // namespace

void Particles::permute_fluid(const std::vector<std::uint32_t>& order, double* scratch) {
  apply(id, order, scratch);
  for (auto* a : {&x, &y, &u, &v, &p, &p_s, &density_ratio}) apply(*a, order, scratch);
  apply(free_surface, order, scratch);
}

}  // namespace isph
