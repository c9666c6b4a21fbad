#include "io/csv_writer.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace isph {

CsvLog::~CsvLog() {
  if (file_) std::fclose(file_);
}

void CsvLog::create(const std::filesystem::path& path, const std::vector<std::string>& columns) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot write " + path.string());
  std::string header = "time";
  for (const auto& c : columns) header += "," + c;
  header += "\n";
  std::fwrite(header.data(), 1, header.size(), file_);
  size_ = header.size();
}

void CsvLog::resume(const std::filesystem::path& path, std::uint64_t size) {
  path_ = path;
  if (!std::filesystem::exists(path) || std::filesystem::file_size(path) < size)
    throw std::runtime_error(path.string() + " is shorter than the checkpoint says: cannot resume");
  std::filesystem::resize_file(path, size);
  file_ = std::fopen(path.c_str(), "ab");
  if (!file_) throw std::runtime_error("cannot append to " + path.string());
  size_ = size;
}

void CsvLog::row(double time, const std::vector<double>& values) {
  line_.clear();
  fmt::format_to(std::back_inserter(line_), "{:.10g}", time);
  for (double v : values) fmt::format_to(std::back_inserter(line_), ",{:.10g}", v);
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size())
    throw std::runtime_error("error while writing " + path_.string());
  size_ += line_.size();
}

void CsvLog::flush() {
  if (file_ && std::fflush(file_) != 0) throw std::runtime_error("error while writing " + path_.string());
}

}  // namespace isph
