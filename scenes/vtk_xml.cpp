#include "scenes/vtk_xml.h"

#include <algorithm>
#include <bit>
#include <functional>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "scenes/output.h"

namespace wcsph::scenes {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "the VTK XML writer declares LittleEndian and writes host bytes");

namespace {

constexpr std::size_t kChunk = 4096;  // tuples buffered per write

// One array of the appended block: where it sits in the XML, and how to produce its bytes.
struct Array {
  std::string section;  // PointData, Points, Verts, Polys, FieldData
  std::string type;     // VTK type name: Float32, Float64, Int64
  std::string name;
  int components = 1;
  std::uint64_t bytes = 0;
  std::function<void(std::ostream&)> write;
};

// Writes n tuples of `components` values of T, value(i, c) each, through a bounded buffer.
template <typename T, typename F>
void write_tuples(std::ostream& out, std::size_t n, int components, F value) {
  const auto k = static_cast<std::size_t>(components);
  std::vector<T> buffer(kChunk * k);
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t end = std::min(n, begin + kChunk);
    for (std::size_t i = begin; i < end; ++i)
      for (std::size_t c = 0; c < k; ++c)
        buffer[(i - begin) * k + c] = value(i, static_cast<int>(c));
    out.write(reinterpret_cast<const char*>(buffer.data()),
              static_cast<std::streamsize>((end - begin) * k * sizeof(T)));
  }
}

template <typename T, typename F>
Array make_array(std::string section, std::string type, std::string name, int components,
                 std::size_t n, F value) {
  Array a{std::move(section),
          std::move(type),
          std::move(name),
          components,
          static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(components) * sizeof(T),
          nullptr};
  a.write = [n, components, value](std::ostream& out) {
    write_tuples<T>(out, n, components, value);
  };
  return a;
}

// Cell arrays of n cells of `per_cell` points each: connectivity from `point`, end offsets.
template <typename F>
void add_cells(std::vector<Array>& arrays, const std::string& section, std::size_t n, int per_cell,
               F point) {
  arrays.push_back(make_array<std::int64_t>(
      section, "Int64", "connectivity", 1, n * static_cast<std::size_t>(per_cell),
      [point, per_cell](std::size_t i, int) {
        return static_cast<std::int64_t>(point(i / per_cell, static_cast<int>(i % per_cell)));
      }));
  arrays.push_back(
      make_array<std::int64_t>(section, "Int64", "offsets", 1, n, [per_cell](std::size_t i, int) {
        return static_cast<std::int64_t>((i + 1) * static_cast<std::size_t>(per_cell));
      }));
}

void write_section(std::ostream& out, const std::vector<Array>& arrays,
                   const std::vector<std::uint64_t>& offsets, const std::string& section,
                   const std::string& attributes) {
  bool any = false;
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    const Array& a = arrays[k];
    if (a.section != section) continue;
    if (!any) out << "      <" << section << attributes << ">\n";
    any = true;
    out << "        <DataArray type=\"" << a.type << "\"";
    if (!a.name.empty()) out << " Name=\"" << a.name << "\"";
    if (a.components != 1) out << " NumberOfComponents=\"" << a.components << "\"";
    if (section == "FieldData") out << " NumberOfTuples=\"1\"";
    out << " format=\"appended\" offset=\"" << offsets[k] << "\"/>\n";
  }
  if (any) out << "      </" << section << ">\n";
}

// The whole .vtp: XML header naming each array's offset, then the raw appended block.
void write_polydata(const fs::path& path, std::size_t points, std::size_t verts, std::size_t polys,
                    const std::string& point_attributes, const std::vector<Array>& arrays) {
  std::vector<std::uint64_t> offsets;
  std::uint64_t at = 0;
  for (const Array& a : arrays) {
    offsets.push_back(at);
    at += sizeof(std::uint64_t) + a.bytes;
  }
  write_atomic(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
        << "  <PolyData>\n";
    write_section(out, arrays, offsets, "FieldData", "");
    out << "    <Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts
        << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys << "\">\n";
    write_section(out, arrays, offsets, "PointData", point_attributes);
    write_section(out, arrays, offsets, "Points", "");
    write_section(out, arrays, offsets, "Verts", "");
    write_section(out, arrays, offsets, "Polys", "");
    out << "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
    for (const Array& a : arrays) {
      out.write(reinterpret_cast<const char*>(&a.bytes), sizeof(a.bytes));
      a.write(out);
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
  });
}

}  // namespace

void write_particles_vtp(const fs::path& path, const sim::Snapshot& s, UpAxis up) {
  const std::size_t n = s.size();
  auto column = [up](std::size_t i, int c, const std::vector<float>& x, const std::vector<float>& y,
                     const std::vector<float>& z) {
    return to_file_axes(Eigen::Vector3f(x[i], y[i], z[i]), up)[c];
  };
  std::vector<Array> arrays;
  arrays.push_back(
      make_array<float>("PointData", "Float32", "velocity", 3, n,
                        [&](std::size_t i, int c) { return column(i, c, s.vx, s.vy, s.vz); }));
  arrays.push_back(make_array<float>("PointData", "Float32", "density", 1, n,
                                     [&s](std::size_t i, int) { return s.density[i]; }));
  arrays.push_back(make_array<float>("PointData", "Float32", "pressure", 1, n,
                                     [&s](std::size_t i, int) { return s.pressure[i]; }));
  arrays.push_back(make_array<float>("Points", "Float32", "", 3, n, [&](std::size_t i, int c) {
    return column(i, c, s.x, s.y, s.z);
  }));
  add_cells(arrays, "Verts", n, 1, [](std::size_t cell, int) { return cell; });
  write_polydata(path, n, n, 0, " Scalars=\"pressure\" Vectors=\"velocity\"", arrays);
}

void write_mesh_vtp(const fs::path& path, const Mesh& mesh, double time, UpAxis up) {
  const std::size_t n = mesh.vertices.size();
  const bool normals = mesh.normals.size() == n;
  std::vector<Array> arrays;
  arrays.push_back(make_array<double>("FieldData", "Float64", "TimeValue", 1, 1,
                                      [time](std::size_t, int) { return time; }));
  if (normals)
    arrays.push_back(make_array<float>(
        "PointData", "Float32", "normals", 3, n,
        [&mesh, up](std::size_t i, int c) { return to_file_axes(mesh.normals[i], up)[c]; }));
  arrays.push_back(make_array<float>(
      "Points", "Float32", "", 3, n,
      [&mesh, up](std::size_t i, int c) { return to_file_axes(mesh.vertices[i], up)[c]; }));
  add_cells(arrays, "Polys", mesh.triangles.size(), 3,
            [&mesh](std::size_t cell, int k) { return mesh.triangles[cell][k]; });
  write_polydata(path, n, 0, mesh.triangles.size(), normals ? " Normals=\"normals\"" : "", arrays);
}

void PvdCollection::add(double time, const std::string& file) {
  entries_.push_back({time, file});
  write_atomic(path_, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n"
        << std::setprecision(17);
    for (const auto& [t, f] : entries_)
      out << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  });
}

}  // namespace wcsph::scenes
