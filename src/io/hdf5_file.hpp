#pragma once
// A small RAII layer over the HDF5 C library, for the dataset and model files: files, groups,
// n-dimensional datasets of numbers (chunked and deflate-compressed on request) and attributes.
// Objects are written without modification times, so the same content gives the same bytes.
// Every failure throws Hdf5Error naming the file and the object.
#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace isph {

class Hdf5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An open HDF5 object (file or group); closes itself.
class Hdf5Location {
 public:
  Hdf5Location() = default;
  Hdf5Location(hid_t id, bool is_file, std::string where) : id_(id), file_(is_file), where_(std::move(where)) {}
  Hdf5Location(Hdf5Location&& o) noexcept { *this = std::move(o); }
  Hdf5Location& operator=(Hdf5Location&& o) noexcept;
  Hdf5Location(const Hdf5Location&) = delete;
  Hdf5Location& operator=(const Hdf5Location&) = delete;
  ~Hdf5Location();

  hid_t id() const { return id_; }
  const std::string& where() const { return where_; }  // "file.h5:/group" for messages

  Hdf5Location create_group(const std::string& name) const;
  Hdf5Location open_group(const std::string& name) const;
  bool has(const std::string& name) const;

  // Datasets: dims (e.g. {T, N, 2}), data in C order. compress: chunked by the first dimension, deflate level 4.
  template <class T>
  void write(const std::string& name, const std::vector<hsize_t>& dims, const T* data, bool compress = false) const;
  template <class T>
  void write(const std::string& name, const std::vector<T>& data, bool compress = false) const {
    write(name, {static_cast<hsize_t>(data.size())}, data.data(), compress);
  }
  std::vector<hsize_t> dims(const std::string& name) const;
  // Reads a dataset converted to T (any numeric stored type); dims_out receives its shape.
  template <class T>
  std::vector<T> read(const std::string& name, std::vector<hsize_t>* dims_out = nullptr) const;

  void set_attribute(const std::string& name, const std::string& value) const;
  void set_attribute(const std::string& name, double value) const;
  void set_attribute(const std::string& name, std::int64_t value) const;
  bool has_attribute(const std::string& name) const;
  std::string string_attribute(const std::string& name) const;
  double number_attribute(const std::string& name) const;

 private:
  std::string child(const std::string& name) const;
  hid_t id_ = H5I_INVALID_HID;
  bool file_ = false;
  std::string where_;
};

// Creates (truncates) a file for writing.
Hdf5Location create_hdf5_file(const std::string& path);
// Opens an existing file read-only; a missing file or one that is not HDF5 throws.
Hdf5Location open_hdf5_file(const std::string& path);

}  // namespace isph
