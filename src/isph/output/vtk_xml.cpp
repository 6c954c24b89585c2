#include "isph/output/vtk_xml.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "isph/output/atomic_file.hpp"

namespace isph {

static_assert(std::endian::native == std::endian::little, "the VTK files declare byte_order=LittleEndian");

std::string vtk_file_begin(std::string_view type) {
  return fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"{0}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
      "  <{0}>\n",
      type);
}

std::string vtk_file_end(std::string_view type) { return fmt::format("  </{}>\n</VTKFile>\n", type); }

std::string vtk_time_value(double t) {
  return fmt::format(
      "    <FieldData>\n"
      "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
      "format=\"ascii\">{:.10g}</DataArray>\n"
      "    </FieldData>\n",
      t);
}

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

std::string vtk_binary_block(const void* data, std::size_t bytes) {
  if (bytes > std::numeric_limits<std::uint32_t>::max()) {
    throw std::runtime_error(fmt::format("VTK data array of {} bytes exceeds the UInt32 header", bytes));
  }
  const auto count = static_cast<std::uint32_t>(bytes);
  std::string raw(sizeof count + bytes, '\0');
  std::memcpy(raw.data(), &count, sizeof count);
  if (bytes > 0) std::memcpy(raw.data() + sizeof count, data, bytes);
  return base64_encode(raw);
}

template <int D>
std::string vtk_xyz_block(const std::vector<Vec<D>>& values) {
  std::vector<double> xyz;
  xyz.reserve(3 * values.size());
  for (const Vec<D>& v : values) xyz.insert(xyz.end(), {v.x, v.y, D == 3 ? v[D - 1] : 0.0});
  return vtk_binary_block(xyz);
}
template std::string vtk_xyz_block(const std::vector<Vec<2>>&);
template std::string vtk_xyz_block(const std::vector<Vec<3>>&);

std::string vtk_data_array(std::string_view type, std::string_view name, int components,
                           const std::string& block) {
  const std::string name_attr = name.empty() ? "" : fmt::format(" Name=\"{}\"", name);
  return fmt::format(
      "        <DataArray type=\"{}\"{} NumberOfComponents=\"{}\" format=\"binary\">{}</DataArray>\n", type,
      name_attr, components, block);
}

PvdSeries::PvdSeries(const std::filesystem::path& output_dir, std::string_view name, std::string_view extension,
                     int part, int parts)
    : dir_(output_dir),
      path_(output_dir / fmt::format("{}.pvd", name)),
      name_(name),
      extension_(extension),
      part_(part),
      parts_(parts) {
  std::filesystem::create_directories(dir_ / "snapshots");
}

std::string PvdSeries::file_name(std::size_t k, int part, int parts) const {
  return parts > 1 ? fmt::format("snapshots/{}_{:05d}_{:04d}.{}", name_, k, part, extension_)
                   : fmt::format("snapshots/{}_{:05d}.{}", name_, k, extension_);
}

int PvdSeries::parts_on_disk(std::size_t k) const {
  if (std::filesystem::exists(dir_ / file_name(k, 0, 1))) return 1;
  int parts = 0;
  while (std::filesystem::exists(dir_ / file_name(k, parts, 2))) ++parts;
  return parts;
}

void PvdSeries::resume(const std::vector<double>& times) {
  times_ = times;
  parts_of_.resize(times_.size());
  for (std::size_t k = 0; k < times_.size(); ++k) parts_of_[k] = std::max(parts_on_disk(k), 1);
  for (std::size_t k = times_.size(); std::filesystem::remove(dir_ / file_name(k, part_, parts_)); ++k) {
  }
  if (part_ != 0) return;
  // Later files in another number of parts (a run that stopped on another number of ranks).
  for (std::size_t k = times_.size(); const int parts = parts_on_disk(k); ++k)
    for (int part = 0; part < parts; ++part) std::filesystem::remove(dir_ / file_name(k, part, parts));
  write_file_atomically(path_, text());
}

std::vector<double> PvdSeries::times() const { return times_; }

std::filesystem::path PvdSeries::write_next(const std::string& text, double t) {
  const std::string file = file_name(times_.size(), part_, parts_);
  write_file_atomically(dir_ / file, text);
  times_.push_back(t);
  parts_of_.push_back(parts_);
  if (part_ == 0) write_file_atomically(path_, this->text());
  return dir_ / file;
}

std::string PvdSeries::text() const {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (std::size_t k = 0; k < times_.size(); ++k)
    for (int part = 0; part < parts_of_[k]; ++part)
      fmt::format_to(std::back_inserter(out), "    <DataSet timestep=\"{:.10g}\" part=\"{}\" file=\"{}\"/>\n",
                     times_[k], part, file_name(k, part, parts_of_[k]));
  return out + "  </Collection>\n</VTKFile>\n";
}

}  // namespace isph
