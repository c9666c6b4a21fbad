#pragma once
// One training trajectory: the pressure solves of one simulation at regularly spaced frames,
// particle by particle in id order (the same particle in the same column of every frame).
// Fields, frames first, float32 unless said:
//   time (T, float64)           t of the solve
//   particle_type (N, int32)    0 fluid, 1 wall
//   position (T, N, 2)          r*, where the PPE is solved [m]
//   free_surface (T, N, uint8)  1 on free-surface particles (p = 0 there)
//   wall_distance (T, N)        distance to the nearest solid surface [m]
//   u_star (T, N, 2)            intermediate velocity [m/s]
//   gamma (T, N)                the PPE source of Eq. (9) [1/s^2 ... as assembled, Pa/m^2] (0 on walls)
//   p_previous_dynamic (T, N)   the previous step's pressure minus p_s [Pa]
//   p_dynamic (T, N)            the solved pressure minus p_s [Pa] (the target)
//   p_s (T, N)                  the hydrostatic reference rho g z [Pa]
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/case_config.hpp"
#include "io/hdf5_file.hpp"
#include "pressure/gnn/gnn_model.hpp"

namespace isph {

struct Trajectory {
  std::size_t frames = 0, particles = 0, n_fluid = 0;
  double dx = 0.0, dt = 0.0;
  std::vector<double> time;
  std::vector<std::int32_t> particle_type;
  std::vector<float> position, u_star;  // T x N x 2
  std::vector<std::uint8_t> free_surface;
  std::vector<float> wall_distance, gamma, p_previous_dynamic, p_dynamic, p_s;  // T x N
  std::string parameters_json = "{}";  // the sweep's parameters of this case

  void resize(std::size_t t, std::size_t n);
  std::size_t at(std::size_t frame, std::size_t particle) const { return frame * particles + particle; }
  // The network's raw inputs of particle i in a frame, in the order of kGnnInputNames.
  std::array<float, kGnnInputs> gnn_inputs(std::size_t frame, std::size_t i) const {
    const std::size_t k = at(frame, i);
    return {u_star[2 * k], u_star[2 * k + 1], gamma[k], p_previous_dynamic[k]};
  }
  // The fluid particles' inputs of a frame, row-major (n_fluid x kGnnInputs), into `out`.
  void gnn_inputs(std::size_t frame, std::vector<float>& out) const {
    out.resize(n_fluid * kGnnInputs);
    for (std::size_t i = 0; i < n_fluid; ++i) {
      const auto x = gnn_inputs(frame, i);
      std::copy(x.begin(), x.end(), out.begin() + static_cast<std::ptrdiff_t>(i * kGnnInputs));
    }
  }
};

// Runs `config` and records `frames` pressure solves, the first at the first step whose solve
// time reaches `interval`, then every `interval`. `progress(frame)` is called after each frame.
// The case's simulation diverged (NaN, a particle out of the domain) before its last frame.
class TrajectoryDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws TrajectoryDiverged if the simulation diverges.
Trajectory record_trajectory(const CaseConfig& config, int frames, double interval,
                             const std::function<void(int)>& progress = {});

void write_trajectory(const Hdf5Location& where, const Trajectory& t);
Trajectory read_trajectory(const Hdf5Location& where);

}  // namespace isph
