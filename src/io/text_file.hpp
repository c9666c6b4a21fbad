#pragma once
// The whole content of a file as a string (empty if it cannot be read): for fingerprints of the
// inputs a run or a sweep was made from.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace isph {

inline std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace isph
