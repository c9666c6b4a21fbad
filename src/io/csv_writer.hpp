#pragma once
// An append-only CSV log (probes.csv, diagnostics.csv). A resumed run reopens it and cuts it back
// to the size it had at the checkpoint, so rows are never duplicated or lost.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace isph {

class CsvLog {
 public:
  CsvLog() = default;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  ~CsvLog();

  // Starts a new file with the header row.
  void create(const std::filesystem::path& path, const std::vector<std::string>& columns);
  // Reopens an existing file, cut back to `size` bytes.
  void resume(const std::filesystem::path& path, std::uint64_t size);
  void row(double time, const std::vector<double>& values);
  void flush();
  std::uint64_t size() const { return size_; }

 private:
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  std::uint64_t size_ = 0;
  std::string line_;
};

}  // namespace isph
