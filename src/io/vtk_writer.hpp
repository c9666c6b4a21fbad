#pragma once
// ParaView output: one VTK XML unstructured-grid file (.vtu, raw appended binary) per frame with
// the particles as vertices, and a .pvd collection that indexes the frames by time.
#include <filesystem>
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace isph {

void write_vtu(const std::filesystem::path& path, const Particles& particles);

struct FrameEntry {
  double time;
  std::string file;  // relative to the .pvd
};

void write_pvd(const std::filesystem::path& path, const std::vector<FrameEntry>& frames);

}  // namespace isph
