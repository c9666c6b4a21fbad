#include "core/particles.hpp"

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace isph {

void Particles::resize(std::size_t n) {
  id.resize(n);
  x.resize(n); y.resize(n); u.resize(n); v.resize(n); ax.resize(n); ay.resize(n);
  p.resize(n); p_s.resize(n); free_surface.resize(n); density_ratio.resize(n);
}

void Particles::add(double px, double py, ParticleKind kind) {
  if (kind == ParticleKind::fluid && n_fluid != size())
    throw std::logic_error("fluid particles must be added before wall particles");
  const std::size_t i = size();
  resize(i + 1);
  id[i] = static_cast<std::int64_t>(i);
  x[i] = px; y[i] = py; u[i] = v[i] = ax[i] = ay[i] = p[i] = p_s[i] = 0.0;
  free_surface[i] = 0; density_ratio[i] = 1.0;
  if (kind == ParticleKind::fluid) ++n_fluid;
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
  for (auto* a : {&x, &y, &u, &v, &ax, &ay, &p, &p_s, &density_ratio}) apply(*a, order, scratch);
  apply(free_surface, order, scratch);
}

}  // namespace isph
