#include "isph/output/vtk_snapshots.hpp"

#include "isph/output/atomic_file.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace isph {
namespace {

static_assert(std::endian::native == std::endian::little, "the .vtu files declare byte_order=LittleEndian");

constexpr std::uint8_t vtk_vertex = 1;

// VTK's inline binary block: base64 of (UInt32 byte count, then the raw little-endian bytes).
std::string binary_block(const void* data, std::size_t bytes) {
  if (bytes > std::numeric_limits<std::uint32_t>::max()) {
    throw std::runtime_error(fmt::format("VTK data array of {} bytes exceeds the UInt32 header", bytes));
  }
  const auto count = static_cast<std::uint32_t>(bytes);
  std::string raw(sizeof count + bytes, '\0');
  std::memcpy(raw.data(), &count, sizeof count);
  if (bytes > 0) std::memcpy(raw.data() + sizeof count, data, bytes);
  return base64_encode(raw);
}

template <class T>
std::string binary_block(const std::vector<T>& values) {
  return binary_block(values.data(), values.size() * sizeof(T));
}

std::string data_array(std::string_view type, std::string_view name, int components,
                       const std::string& block) {
  const std::string name_attr = name.empty() ? "" : fmt::format(" Name=\"{}\"", name);
  return fmt::format(
      "        <DataArray type=\"{}\"{} NumberOfComponents=\"{}\" format=\"binary\">{}</DataArray>\n", type,
      name_attr, components, block);
}

// One array per registered field type; a field of another type does not compile until it has one here.
std::string field_array(std::string_view name, const std::vector<Vec2>& field) {
  std::vector<double> xyz;
  xyz.reserve(3 * field.size());
  for (const Vec2& v : field) xyz.insert(xyz.end(), {v.x, v.y, 0.0});
  return data_array("Float64", name, 3, binary_block(xyz));
}
std::string field_array(std::string_view name, const std::vector<double>& field) {
  return data_array("Float64", name, 1, binary_block(field));
}
std::string field_array(std::string_view name, const std::vector<std::int32_t>& field) {
  return data_array("Int32", name, 1, binary_block(field));
}

std::string cells(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::runtime_error(fmt::format("{} particles exceed the Int32 connectivity of the .vtu writer", n));
  }
  std::vector<std::int32_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int32_t>(i);
    offsets[i] = static_cast<std::int32_t>(i + 1);
  }
  const std::vector<std::uint8_t> types(n, vtk_vertex);
  return "      <Cells>\n" + data_array("Int32", "connectivity", 1, binary_block(connectivity)) +
         data_array("Int32", "offsets", 1, binary_block(offsets)) +
         data_array("UInt8", "types", 1, binary_block(types)) + "      </Cells>\n";
}


}  // namespace

std::string base64_encode(std::string_view bytes) {
  constexpr std::string_view alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(4 * ((bytes.size() + 2) / 3));
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16 |
                            static_cast<std::uint8_t>(bytes[i + 1]) << 8 |
                            static_cast<std::uint8_t>(bytes[i + 2]);
    out.append({alphabet[v >> 18], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], alphabet[v & 63]});
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) {
    const std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    out.append({alphabet[v >> 18], alphabet[(v >> 12) & 63], '=', '='});
  } else if (rest == 2) {
    const std::uint32_t v =
        static_cast<std::uint8_t>(bytes[i]) << 16 | static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    out.append({alphabet[v >> 18], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], '='});
  }
  return out;
}

std::string vtu_text(const ParticleSet& particles, double t) {
  const std::size_t n = particles.size();
  std::string points, point_data;
  particles.for_each_field([&](std::string_view name, const auto& field, bool written) {
    if (!written) return;
    if (field.size() != n) {
      throw std::runtime_error(
          fmt::format("field '{}' has {} values for {} particles", name, field.size(), n));
    }
    const bool is_position =
        static_cast<const void*>(&field) == static_cast<const void*>(&particles.position);
    (is_position ? points : point_data) += field_array(name, field);
  });
  return fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt32\">\n"
      "  <UnstructuredGrid>\n"
      "    <FieldData>\n"
      "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
      "format=\"ascii\">{:.10g}</DataArray>\n"
      "    </FieldData>\n"
      "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
      "      <PointData>\n{}      </PointData>\n"
      "      <Points>\n{}      </Points>\n"
      "{}"
      "    </Piece>\n"
      "  </UnstructuredGrid>\n"
      "</VTKFile>\n",
      t, n, n, point_data, points, cells(n));
}

VtkSeries::VtkSeries(const std::filesystem::path& output_dir) : dir_(output_dir) {
  std::filesystem::create_directories(dir_ / "snapshots");
}

std::filesystem::path VtkSeries::write(const ParticleSet& particles, double t) {
  const std::string file = fmt::format("snapshots/particles_{:05d}.vtu", entries_.size());
  const std::filesystem::path vtu = dir_ / file;
  write_file_atomically(vtu, vtu_text(particles, t));
  entries_.push_back({t, file});
  write_file_atomically(pvd_path(), pvd_text());
  return vtu;
}

std::string VtkSeries::pvd_text() const {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const Entry& e : entries_) {
    fmt::format_to(std::back_inserter(out), "    <DataSet timestep=\"{:.10g}\" part=\"0\" file=\"{}\"/>\n",
                   e.t, e.file);
  }
  return out + "  </Collection>\n</VTKFile>\n";
}

}  // namespace isph
