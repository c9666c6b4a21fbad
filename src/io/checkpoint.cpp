#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/atomic_file.hpp"

namespace isph {
namespace {

// The last character is the layout's version: 5 keeps the accelerations of the wall particles only.
constexpr char kMagic[8] = {'I', 'S', 'P', 'H', 'C', 'K', 'P', '5'};

struct Writer {
  std::ostream& out;
  template <class T> void pod(const T& v) { out.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T> void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
};

struct Reader {
  std::istream& in;
  std::string name;
  void need(bool ok) const {
    if (!ok) throw std::runtime_error(name + ": truncated or corrupt checkpoint");
  }
  template <class T> void pod(T& v) { in.read(reinterpret_cast<char*>(&v), sizeof(T)); need(bool(in)); }
  template <class T> void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    need(n < (std::uint64_t(1) << 34));
    v.resize(n);
    in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    need(bool(in));
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    need(n < (std::uint64_t(1) << 30));
    s.resize(n);
    in.read(s.data(), static_cast<std::streamsize>(n));
    need(bool(in));
  }
};

template <class IO, class P>
void particle_arrays(IO& io, P& p) {
  io.vec(p.id); io.vec(p.x); io.vec(p.y); io.vec(p.u); io.vec(p.v); io.vec(p.wall_ax); io.vec(p.wall_ay);
  io.vec(p.p); io.vec(p.p_s); io.vec(p.free_surface); io.vec(p.density_ratio);
}

}  // namespace

void save_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  write_atomically(path, [&](std::ostream& out) {
    Writer w{out};
    out.write(kMagic, sizeof(kMagic));
    w.str(c.case_fingerprint);
    w.pod(c.clock.step); w.pod(c.clock.last_reorder_step);
    w.pod<std::uint64_t>(c.particles.n_fluid); w.pod(c.particles.dx); w.pod(c.particles.density);
    particle_arrays(w, c.particles);
    w.vec(c.neighbours.x); w.vec(c.neighbours.y);
    w.pod<std::uint64_t>(c.frames.size());
    for (const FrameEntry& f : c.frames) { w.pod(f.time); w.str(f.file); }
    w.pod(c.probes_bytes); w.pod(c.diagnostics_bytes); w.pod(c.initial_volume);
    w.pod(c.stats.ppe_iterations_sum); w.pod(c.stats.ppe_unconverged_steps); w.pod(c.stats.volume_error_max);
    w.pod(c.stats.wall_crossings); w.pod(c.stats.cfl_max); w.pod(c.stats.wall_seconds);
    w.pod(c.stats.wall_penetration_max); w.pod(c.stats.gnn_steps); w.pod(c.stats.ppe_steps);
    w.pod(c.stats.guard_fallbacks); w.pod(c.stats.pressure_seconds);
    w.pod(c.stats.checkpoints_written); w.pod(c.stats.checkpoint_seconds);
    out.write(kMagic, sizeof(kMagic));  // trailer: the file is complete
  }, true);
}

Checkpoint load_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": no checkpoint to resume from");
  Reader r{in, path.string()};
  char magic[8];
  in.read(magic, sizeof(magic));
  if (in && std::memcmp(magic, kMagic, sizeof(kMagic) - 1) == 0 && magic[7] != kMagic[7])
    throw std::runtime_error(path.string() + ": checkpoint of layout " + std::string(1, magic[7]) +
                             ", written by another version (this one reads layout " + std::string(1, kMagic[7]) +
                             "); start the run afresh");
  r.need(bool(in) && std::memcmp(magic, kMagic, sizeof(kMagic)) == 0);
  Checkpoint c;
  r.str(c.case_fingerprint);
  r.pod(c.clock.step); r.pod(c.clock.last_reorder_step);
  std::uint64_t nf = 0;
  r.pod(nf); r.pod(c.particles.dx); r.pod(c.particles.density);
  c.particles.n_fluid = nf;
  particle_arrays(r, c.particles);
  const std::size_t n = c.particles.x.size();
  for (std::size_t s : {c.particles.id.size(), c.particles.y.size(), c.particles.u.size(), c.particles.v.size(),
                        c.particles.p.size(), c.particles.free_surface.size(), c.particles.density_ratio.size()})
    r.need(s == n);
  r.need(nf <= n);
  r.need(c.particles.wall_ax.size() == n - nf && c.particles.wall_ay.size() == n - nf);
  r.vec(c.neighbours.x); r.vec(c.neighbours.y);
  r.need(c.neighbours.x.size() == c.neighbours.y.size());
  std::uint64_t nframes = 0;
  r.pod(nframes);
  r.need(nframes < (1u << 24));
  c.frames.resize(nframes);
  for (FrameEntry& f : c.frames) { r.pod(f.time); r.str(f.file); }
  r.pod(c.probes_bytes); r.pod(c.diagnostics_bytes); r.pod(c.initial_volume);
  r.pod(c.stats.ppe_iterations_sum); r.pod(c.stats.ppe_unconverged_steps); r.pod(c.stats.volume_error_max);
  r.pod(c.stats.wall_crossings); r.pod(c.stats.cfl_max); r.pod(c.stats.wall_seconds);
  r.pod(c.stats.wall_penetration_max); r.pod(c.stats.gnn_steps); r.pod(c.stats.ppe_steps);
  r.pod(c.stats.guard_fallbacks); r.pod(c.stats.pressure_seconds);
  r.pod(c.stats.checkpoints_written); r.pod(c.stats.checkpoint_seconds);
  in.read(magic, sizeof(magic));
  r.need(bool(in) && std::memcmp(magic, kMagic, sizeof(kMagic)) == 0);
  return c;
}

}  // namespace isph
