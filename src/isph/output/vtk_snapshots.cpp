#include "isph/output/vtk_snapshots.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "isph/output/atomic_file.hpp"

namespace isph {
namespace {

constexpr std::uint8_t vtk_vertex = 1;

// One array per registered field type; a field of another type does not compile until it has one here.
template <int D>
std::string field_array(std::string_view name, const std::vector<Vec<D>>& field) {
  return vtk_data_array("Float64", name, 3, vtk_xyz_block(field));
}
std::string field_array(std::string_view name, const std::vector<double>& field) {
  return vtk_data_array("Float64", name, 1, vtk_binary_block(field));
}
std::string field_array(std::string_view name, const std::vector<std::int32_t>& field) {
  return vtk_data_array("Int32", name, 1, vtk_binary_block(field));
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
  return "      <Cells>\n" + vtk_data_array("Int32", "connectivity", 1, vtk_binary_block(connectivity)) +
         vtk_data_array("Int32", "offsets", 1, vtk_binary_block(offsets)) +
         vtk_data_array("UInt8", "types", 1, vtk_binary_block(types)) + "      </Cells>\n";
}

}  // namespace

template <int D>
std::string vtu_text(const ParticleSet<D>& particles, double t) {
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
  return vtk_file_begin("UnstructuredGrid") + vtk_time_value(t) +
         fmt::format(
             "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
             "      <PointData>\n{}      </PointData>\n"
             "      <Points>\n{}      </Points>\n"
             "{}"
             "    </Piece>\n",
             n, n, point_data, points, cells(n)) +
         vtk_file_end("UnstructuredGrid");
}

VtkSeries::VtkSeries(const std::filesystem::path& output_dir, int part, int parts)
    : series_(output_dir, "particles", "vtu", part, parts) {}

template <int D>
std::filesystem::path VtkSeries::write(const ParticleSet<D>& particles, double t) {
  return series_.write_next(vtu_text(particles, t), t);
}

template std::string vtu_text(const ParticleSet<2>&, double);
template std::string vtu_text(const ParticleSet<3>&, double);
template std::filesystem::path VtkSeries::write(const ParticleSet<2>&, double);
template std::filesystem::path VtkSeries::write(const ParticleSet<3>&, double);

}  // namespace isph
