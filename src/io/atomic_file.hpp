#pragma once
// Writes a file atomically: the content goes to PATH.tmp, which is renamed to PATH when complete,
// so a reader (or a run killed half way) never sees a half-written file.
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace isph {

inline void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                             bool binary = false) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace isph
