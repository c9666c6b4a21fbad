#include "io/vtk_writer.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>

#include "io/atomic_file.hpp"

namespace isph {
namespace {

struct Array {
  std::string name, type;
  int components;
  std::vector<char> bytes;
};

template <class T>
Array make_array(const std::string& name, const std::string& type, int components, const std::vector<T>& data) {
  Array a{name, type, components, {}};
  a.bytes.resize(data.size() * sizeof(T));
  if (!data.empty()) std::memcpy(a.bytes.data(), data.data(), a.bytes.size());
  return a;
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const Particles& P) {
  const std::size_t n = P.size();
  std::vector<double> points(3 * n), velocity(3 * n);
  std::vector<std::int32_t> kind(n);
  std::vector<std::uint8_t> fs(n);
  std::vector<std::int64_t> connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    points[3 * i] = P.x[i]; points[3 * i + 1] = P.y[i]; points[3 * i + 2] = 0.0;
    velocity[3 * i] = P.u[i]; velocity[3 * i + 1] = P.v[i]; velocity[3 * i + 2] = 0.0;
    kind[i] = P.is_fluid(i) ? 0 : 1;
    fs[i] = P.free_surface[i];
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  std::vector<Array> point_data;
  point_data.push_back(make_array("velocity", "Float64", 3, velocity));
  point_data.push_back(make_array("pressure", "Float64", 1, P.p));
  point_data.push_back(make_array("p_s", "Float64", 1, P.p_s));
  point_data.push_back(make_array("kind", "Int32", 1, kind));
  point_data.push_back(make_array("free_surface", "UInt8", 1, fs));
  point_data.push_back(make_array("id", "Int64", 1, P.id));
  Array pts = make_array("Points", "Float64", 3, points);
  std::vector<Array> cells;
  cells.push_back(make_array("connectivity", "Int64", 1, connectivity));
  cells.push_back(make_array("offsets", "Int64", 1, offsets));
  cells.push_back(make_array("types", "UInt8", 1, types));

  write_atomically(path, [&](std::ostream& out) {
    std::uint64_t offset = 0;
    auto header = [&](const Array& a) {
      out << fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
                         a.type, a.name, a.components, offset);
      offset += sizeof(std::uint64_t) + a.bytes.size();
    };
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <UnstructuredGrid>\n"
        << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n)
        << "      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n";
    for (const Array& a : point_data) header(a);
    out << "      </PointData>\n      <Points>\n";
    header(pts);
    out << "      </Points>\n      <Cells>\n";
    for (const Array& a : cells) header(a);
    out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
    auto blob = [&](const Array& a) {
      const std::uint64_t size = a.bytes.size();
      out.write(reinterpret_cast<const char*>(&size), sizeof(size));
      out.write(a.bytes.data(), static_cast<std::streamsize>(a.bytes.size()));
    };
    for (const Array& a : point_data) blob(a);
    blob(pts);
    for (const Array& a : cells) blob(a);
    out << "\n  </AppendedData>\n</VTKFile>\n";
  }, true);
}

void write_pvd(const std::filesystem::path& path, const std::vector<FrameEntry>& frames) {
  write_atomically(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const FrameEntry& f : frames)
      out << fmt::format("    <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", f.time, f.file);
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace isph
