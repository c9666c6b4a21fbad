#include "dataset/trajectory.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/simulation.hpp"

namespace isph {

void Trajectory::resize(std::size_t t, std::size_t n) {
  frames = t, particles = n;
  time.assign(t, 0.0);
  particle_type.assign(n, 0);
  position.assign(t * n * 2, 0.0f);
  u_star.assign(t * n * 2, 0.0f);
  free_surface.assign(t * n, 0);
  for (auto* f : {&wall_distance, &gamma, &p_previous_dynamic, &p_dynamic, &p_s}) f->assign(t * n, 0.0f);
}

namespace {

double nearest_solid(const Scene& scene, const BodyStates& bodies, double x, double y) {
  double d = std::numeric_limits<double>::infinity();
  for (const Solid& s : scene.solids)
    d = std::min(d, signed_distance(s, x, y, bodies[static_cast<int>(s.body)].x).d);
  return std::max(d, 0.0);
}

void store_frame(const Simulation& sim, const PressureStepRecord& r, std::size_t frame, Trajectory& t) {
  const std::size_t n = t.particles;
  if (r.id.size() != n) throw std::runtime_error("the particle count changed during the run");
  const BodyStates bodies = sim.bodies();
  t.time[frame] = r.time;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::size_t>(r.id[i]);
    const std::size_t k = t.at(frame, id);
    t.position[2 * k] = static_cast<float>(r.x[i]);
    t.position[2 * k + 1] = static_cast<float>(r.y[i]);
    t.u_star[2 * k] = static_cast<float>(r.u_star[i]);
    t.u_star[2 * k + 1] = static_cast<float>(r.v_star[i]);
    t.free_surface[k] = r.free_surface[i];
    t.wall_distance[k] = r.kind[i] == static_cast<std::uint8_t>(ParticleKind::fluid)
                             ? static_cast<float>(nearest_solid(sim.scene(), bodies, r.x[i], r.y[i]))
                             : 0.0f;
    t.gamma[k] = static_cast<float>(r.gamma[i]);
    t.p_previous_dynamic[k] = static_cast<float>(r.p_previous[i] - r.p_s[i]);
    t.p_dynamic[k] = static_cast<float>(r.p[i] - r.p_s[i]);
    t.p_s[k] = static_cast<float>(r.p_s[i]);
  }
}

}  // namespace

Trajectory record_trajectory(const CaseConfig& config, int frames, double interval, const std::function<void(int)>& progress) {
  Simulation sim(config);
  const Particles& P = sim.particles();
  Trajectory t;
  t.resize(static_cast<std::size_t>(frames), P.size());
  t.n_fluid = P.n_fluid;
  t.dx = P.dx;
  t.dt = sim.dt();
  // Ids are 0..n-1 (the scene builder numbers particles as it adds them): they index the columns.
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.id[i] < 0 || static_cast<std::size_t>(P.id[i]) >= P.size()) throw std::logic_error("particle ids are not 0..n-1");
    t.particle_type[static_cast<std::size_t>(P.id[i])] = P.is_fluid(i) ? 0 : 1;
  }
  PressureStepRecord record;
  const double dt = sim.dt();
  for (int f = 0; f < frames; ++f) {
    const double target = (f + 1) * interval;
    // Advance until the next step's solve time reaches the frame time, then record that step.
    while (static_cast<double>(sim.step_index() + 1) * dt < target - 1e-9 * dt) {
      sim.record_pressure_steps(nullptr);
      sim.step();
    }
    sim.record_pressure_steps(&record);
    sim.step();
    sim.record_pressure_steps(nullptr);
    if (auto bad = sim.check_state()) throw TrajectoryDiverged(fmt::format("diverged at t = {:.4f} s: {}", sim.time(), *bad));
    store_frame(sim, record, static_cast<std::size_t>(f), t);
    if (progress) progress(f + 1);
  }
  return t;
}

void write_trajectory(const Hdf5Location& g, const Trajectory& t) {
  const hsize_t T = t.frames, N = t.particles;
  g.set_attribute("parameters", t.parameters_json);
  g.set_attribute("n_fluid", static_cast<std::int64_t>(t.n_fluid));
  g.set_attribute("dx", t.dx);
  g.set_attribute("dt", t.dt);
  g.write("time", {T}, t.time.data(), false);
  g.write("particle_type", {N}, t.particle_type.data(), true);
  g.write("position", {T, N, 2}, t.position.data(), true);
  g.write("u_star", {T, N, 2}, t.u_star.data(), true);
  g.write("free_surface", {T, N}, t.free_surface.data(), true);
  g.write("wall_distance", {T, N}, t.wall_distance.data(), true);
  g.write("gamma", {T, N}, t.gamma.data(), true);
  g.write("p_previous_dynamic", {T, N}, t.p_previous_dynamic.data(), true);
  g.write("p_dynamic", {T, N}, t.p_dynamic.data(), true);
  g.write("p_s", {T, N}, t.p_s.data(), true);
}

Trajectory read_trajectory(const Hdf5Location& g) {
  Trajectory t;
  std::vector<hsize_t> d;
  t.position = g.read<float>("position", &d);
  if (d.size() != 3 || d[2] != 2) throw Hdf5Error(g.where() + "/position: expected shape (T, N, 2)");
  t.frames = d[0], t.particles = d[1];
  auto field = [&](const char* name, auto& out, std::size_t per) {
    std::vector<hsize_t> dd;
    out = g.read<typename std::decay_t<decltype(out)>::value_type>(name, &dd);
    if (out.size() != t.frames * t.particles * per) throw Hdf5Error(fmt::format("{}/{}: expected {} x {} values", g.where(), name, t.frames, t.particles * per));
  };
  field("u_star", t.u_star, 2);
  field("free_surface", t.free_surface, 1);
  field("wall_distance", t.wall_distance, 1);
  field("gamma", t.gamma, 1);
  field("p_previous_dynamic", t.p_previous_dynamic, 1);
  field("p_dynamic", t.p_dynamic, 1);
  field("p_s", t.p_s, 1);
  t.time = g.read<double>("time");
  t.particle_type = g.read<std::int32_t>("particle_type");
  if (t.time.size() != t.frames || t.particle_type.size() != t.particles) throw Hdf5Error(g.where() + ": time or particle_type has the wrong size");
  t.parameters_json = g.string_attribute("parameters");
  t.n_fluid = static_cast<std::size_t>(g.number_attribute("n_fluid"));
  t.dx = g.number_attribute("dx");
  t.dt = g.number_attribute("dt");
  return t;
}

}  // namespace isph
