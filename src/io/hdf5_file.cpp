#include "io/hdf5_file.hpp"

#include <algorithm>
#include <filesystem>

namespace isph {
namespace {

// HDF5 prints its own error stack by default; the messages thrown here replace it.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence;

template <class T>
hid_t memory_type();
template <> hid_t memory_type<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t memory_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t memory_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t memory_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t memory_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t memory_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }

// File types: little-endian standard types, so files read the same everywhere.
template <class T>
hid_t file_type();
template <> hid_t file_type<float>() { return H5T_IEEE_F32LE; }
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<std::int32_t>() { return H5T_STD_I32LE; }
template <> hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> hid_t file_type<std::uint8_t>() { return H5T_STD_U8LE; }
template <> hid_t file_type<std::uint32_t>() { return H5T_STD_U32LE; }

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw Hdf5Error(what);
  return id;
}

hid_t object_properties(bool dataset) {
  const hid_t p = H5Pcreate(dataset ? H5P_DATASET_CREATE : H5P_GROUP_CREATE);
  H5Pset_obj_track_times(p, false);
  return p;
}

}  // namespace

Hdf5Location& Hdf5Location::operator=(Hdf5Location&& o) noexcept {
  std::swap(id_, o.id_);
  std::swap(file_, o.file_);
  std::swap(where_, o.where_);
  return *this;
}

Hdf5Location::~Hdf5Location() {
  if (id_ >= 0) file_ ? H5Fclose(id_) : H5Gclose(id_);
}

std::string Hdf5Location::child(const std::string& name) const {
  return where_ + (where_.back() == '/' ? "" : "/") + name;
}

Hdf5Location create_hdf5_file(const std::string& path) {
  const Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_libver_bounds(fapl.id, H5F_LIBVER_V18, H5F_LIBVER_V18);  // readable by every h5py in use
  const Handle fcpl{H5Pcreate(H5P_FILE_CREATE), H5Pclose};
  H5Pset_obj_track_times(fcpl.id, false);  // the root group's times
  const hid_t f = check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id, fapl.id), "cannot create HDF5 file " + path);
  return Hdf5Location(f, true, path + ":/");
}

Hdf5Location open_hdf5_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw Hdf5Error(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Hdf5Error(path + ": not an HDF5 file");
  const hid_t f = check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path + ": cannot open (corrupt HDF5 file?)");
  return Hdf5Location(f, true, path + ":/");
}

Hdf5Location Hdf5Location::create_group(const std::string& name) const {
  const Handle gcpl{object_properties(false), H5Pclose};
  const hid_t g = check(H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, gcpl.id, H5P_DEFAULT), "cannot create group " + child(name));
  return Hdf5Location(g, false, child(name));
}

Hdf5Location Hdf5Location::open_group(const std::string& name) const {
  if (!has(name)) throw Hdf5Error(child(name) + ": no such group");
  const hid_t g = check(H5Gopen2(id_, name.c_str(), H5P_DEFAULT), child(name) + ": not a group");
  return Hdf5Location(g, false, child(name));
}

bool Hdf5Location::has(const std::string& name) const { return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0; }

template <class T>
void Hdf5Location::write(const std::string& name, const std::vector<hsize_t>& dims, const T* data, bool compress) const {
  const Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose};
  const Handle dcpl{object_properties(true), H5Pclose};
  std::size_t total = 1;
  for (auto d : dims) total *= d;
  if (compress && total > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;  // one frame a chunk: a reader of one frame decompresses just that
    std::size_t per_row = 1;
    for (std::size_t k = 1; k < dims.size(); ++k) per_row *= dims[k];
    if (dims.size() == 1 || per_row < 4096) chunk[0] = std::min<hsize_t>(dims[0], std::max<std::size_t>(1, 65536 / std::max<std::size_t>(per_row, 1)));
    H5Pset_chunk(dcpl.id, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(dcpl.id);
    H5Pset_deflate(dcpl.id, 4);
  }
  const Handle ds{check(H5Dcreate2(id_, name.c_str(), file_type<T>(), space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT),
                        "cannot create dataset " + child(name)),
                  H5Dclose};
  if (total > 0 && H5Dwrite(ds.id, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Hdf5Error("cannot write dataset " + child(name));
}

std::vector<hsize_t> Hdf5Location::dims(const std::string& name) const {
  if (!has(name)) throw Hdf5Error(child(name) + ": no such dataset");
  const Handle ds{check(H5Dopen2(id_, name.c_str(), H5P_DEFAULT), child(name) + ": not a dataset"), H5Dclose};
  const Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> d(std::max(rank, 0));
  H5Sget_simple_extent_dims(space.id, d.data(), nullptr);
  return d;
}

template <class T>
std::vector<T> Hdf5Location::read(const std::string& name, std::vector<hsize_t>* dims_out) const {
  const std::vector<hsize_t> d = dims(name);
  std::size_t total = 1;
  for (auto v : d) total *= v;
  std::vector<T> out(total);
  const Handle ds{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (total > 0 && H5Dread(ds.id, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Hdf5Error("cannot read dataset " + child(name));
  if (dims_out) *dims_out = d;
  return out;
}

void Hdf5Location::set_attribute(const std::string& name, const std::string& value) const {
  const Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(value.size(), 1));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  const Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  const Handle a{check(H5Acreate2(id_, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), "cannot create attribute " + name + " of " + where_), H5Aclose};
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(a.id, type.id, padded.data()) < 0) throw Hdf5Error("cannot write attribute " + name + " of " + where_);
}

void Hdf5Location::set_attribute(const std::string& name, double value) const {
  const Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  const Handle a{check(H5Acreate2(id_, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), "cannot create attribute " + name + " of " + where_), H5Aclose};
  H5Awrite(a.id, H5T_NATIVE_DOUBLE, &value);
}

void Hdf5Location::set_attribute(const std::string& name, std::int64_t value) const {
  const Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  const Handle a{check(H5Acreate2(id_, name.c_str(), H5T_STD_I64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), "cannot create attribute " + name + " of " + where_), H5Aclose};
  H5Awrite(a.id, H5T_NATIVE_INT64, &value);
}

bool Hdf5Location::has_attribute(const std::string& name) const { return H5Aexists(id_, name.c_str()) > 0; }

std::string Hdf5Location::string_attribute(const std::string& name) const {
  if (!has_attribute(name)) throw Hdf5Error(where_ + ": no attribute " + name);
  const Handle a{H5Aopen(id_, name.c_str(), H5P_DEFAULT), H5Aclose};
  const Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) throw Hdf5Error(where_ + ": attribute " + name + " is not a string");
  if (H5Tis_variable_str(type.id) > 0) {  // as h5py writes them
    const Handle mem{H5Tget_native_type(type.id, H5T_DIR_ASCEND), H5Tclose};
    char* s = nullptr;
    H5Aread(a.id, mem.id, &s);
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  std::string out(H5Tget_size(type.id), '\0');
  H5Aread(a.id, type.id, out.data());
  out.erase(std::find(out.begin(), out.end(), '\0'), out.end());
  return out;
}

double Hdf5Location::number_attribute(const std::string& name) const {
  if (!has_attribute(name)) throw Hdf5Error(where_ + ": no attribute " + name);
  const Handle a{H5Aopen(id_, name.c_str(), H5P_DEFAULT), H5Aclose};
  double v = 0.0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0) throw Hdf5Error(where_ + ": attribute " + name + " is not a number");
  return v;
}

#define ISPH_HDF5_INSTANTIATE(T)                                                                                     \
  template void Hdf5Location::write<T>(const std::string&, const std::vector<hsize_t>&, const T*, bool) const;       \
  template std::vector<T> Hdf5Location::read<T>(const std::string&, std::vector<hsize_t>*) const;
ISPH_HDF5_INSTANTIATE(float)
ISPH_HDF5_INSTANTIATE(double)
ISPH_HDF5_INSTANTIATE(std::int32_t)
ISPH_HDF5_INSTANTIATE(std::int64_t)
ISPH_HDF5_INSTANTIATE(std::uint8_t)
ISPH_HDF5_INSTANTIATE(std::uint32_t)
#undef ISPH_HDF5_INSTANTIATE

}  // namespace isph
