#pragma once
// The whole content of a file as a string (empty if it cannot be read): for fingerprints of the
// inputs a run or a sweep was made from; and a short stable digest of such a fingerprint.
#include <cstdint>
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

// 64-bit FNV-1a of the bytes, as 16 hex digits: the same on every platform and build.
inline std::string fingerprint_digest(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int k = 15; k >= 0; --k, h >>= 4) out[k] = digits[h & 15];
  return out;
}

}  // namespace isph
