#include "core/particles.hpp"

#include <stdexcept>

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
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  const std::size_t n = order.size();
  scratch.resize(n);
  for (std::size_t k = 0; k < n; ++k) scratch[k] = a[order[k]];
  for (std::size_t k = 0; k < n; ++k) a[k] = scratch[k];
}
}  // namespace

void Particles::permute_fluid(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                              std::vector<std::int64_t>& scratch_id,
                              std::vector<std::uint8_t>& scratch_u8) {
  apply(id, order, scratch_id);
  for (auto* a : {&x, &y, &u, &v, &ax, &ay, &p, &p_s, &density_ratio}) apply(*a, order, scratch);
  apply(free_surface, order, scratch_u8);
}

}  // namespace isph
