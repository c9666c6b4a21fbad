#pragma once
// A case file (TOML) turned into a validated configuration. Every key is checked against the
// schema in case_config.cpp: unknown keys, wrong types and impossible values are reported as a
// CaseError naming the key and, where known, the line.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace isph {

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ProbeKind { pressure, wave_gauge };

struct ProbeConfig {
  std::string name;
  ProbeKind kind = ProbeKind::pressure;
  double x = 0.0, y = 0.0;
};

struct CaseConfig {
  // [case]
  std::string name;
  std::string kind;  // "dam_break"
  // [fluid]
  double density = 1000.0;    // kg/m^3
  double viscosity = 1.0e-6;  // kinematic, m^2/s
  double gravity = 9.81;      // m/s^2, pointing down (-y)
  std::string turbulence = "none";  // "none" (laminar) or "sps" (Smagorinsky sub-particle scale)
  // [geometry]
  double tank_length = 0.0, tank_height = 0.0, column_width = 0.0, column_height = 0.0;
  // [resolution]
  double dx = 0.0;
  double h_over_dx = 1.3;
  std::size_t max_particles = 2'000'000;
  // [time]
  double end = 0.0;
  double dt = 0.0;  // 0: 0.1 * dx (s, dx in m)
  double output_interval = 0.0;  // 0: frames at start and end only
  double sample_interval = 0.0;  // probes and diagnostics; 0: every step
  double checkpoint_interval = 0.0;  // simulated seconds; 0: none
  // [solver]
  std::string scheme = "conventional";
  std::string pressure = "ppe";
  std::string linear_solver = "bicgstab_ilu0";
  double tolerance = 1e-6;
  int max_iterations = 2000;
  double alpha = 0.01;
  bool clamp_negative_pressure = true;
  bool shifting = true;
  double shifting_coefficient = 2.0;
  // [[probes]]
  std::vector<ProbeConfig> probes;

  double time_step() const { return dt > 0.0 ? dt : 0.1 * dx; }
  int wall_layers() const;
  // Particle count of the case, computed before anything is allocated.
  std::size_t estimated_particles() const;
};

// Reads and validates a case file; `overrides` are "section.key=value" strings applied on top
// (the value is read as a TOML value, or as a string where it is not one).
CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides = {});
// Same, from TOML text (for tests); `source` names it in messages.
CaseConfig parse_case(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

}  // namespace isph
