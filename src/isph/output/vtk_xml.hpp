#pragma once
// The pieces of VTK's XML formats that the particle snapshots (.vtu) and the body outlines (.vtp) share:
// inline base64 binary data arrays with a UInt32 byte count, and the ParaView series file (.pvd) that lists
// the files of a series with their times.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "isph/core/vec.hpp"

namespace isph {

// The XML declaration and the opening <VTKFile> and <type> tags of a little-endian file of that type
// ("UnstructuredGrid", "PolyData") with UInt32 block headers; vtk_file_end closes both.
std::string vtk_file_begin(std::string_view type);
std::string vtk_file_end(std::string_view type);

// The time of a dataset as its field data TimeValue, which ParaView shows.
std::string vtk_time_value(double t);

// Standard base64 (RFC 4648, with '=' padding) of a byte string.
std::string base64_encode(std::string_view bytes);

// VTK's inline binary block: base64 of (UInt32 byte count, then the raw little-endian bytes).
std::string vtk_binary_block(const void* data, std::size_t bytes);

template <class T>
std::string vtk_binary_block(const std::vector<T>& values) {
  return vtk_binary_block(values.data(), values.size() * sizeof(T));
}

// One <DataArray format="binary"> line (indented for a Piece's sections) holding block; no Name attribute
// when name is empty.
std::string vtk_data_array(std::string_view type, std::string_view name, int components,
                           const std::string& block);

// The binary block of vectors as VTK's 3-component Float64 tuples: (x, y, 0) in 2D, (x, y, z) in 3D.
template <int D>
std::string vtk_xyz_block(const std::vector<Vec<D>>& values);

// A ParaView series: output_dir/<name>.pvd listing every file added, rewritten atomically at each addition.
// A distributed run's series has one part per rank: rank r writes its own file of each step,
// <name>_NNNNN_RRRR.<extension>, and part 0 the .pvd, which lists every part's file at each time
// (ParaView shows the parts of a time together).
class PvdSeries {
 public:
  // output_dir/<name>.pvd, listing output_dir/snapshots/<name>_NNNNN.<extension> (the folder is created).
  PvdSeries(const std::filesystem::path& output_dir, std::string_view name, std::string_view extension,
            int part = 0, int parts = 1);

  // Writes `text` as the next file of the series (NNNNN = the number written before) and rewrites the .pvd
  // to list it at time t; both atomically, so that they are always complete. Returns the file's path.
  std::filesystem::path write_next(const std::string& text, double t);

  // Continues a series whose first times.size() files stand (those a checkpoint saw): the .pvd is rewritten
  // to list them, in as many parts as each was written in (a run resumed on another number of ranks), and
  // later files of the series are removed.
  void resume(const std::vector<double>& times);
  std::vector<double> times() const;

  std::size_t size() const { return times_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::string text() const;
  // Of the k-th file of a part of `parts`, relative to the .pvd's folder.
  std::string file_name(std::size_t k, int part, int parts) const;
  // The parts the k-th time stands in on disk: 1 for one file, its parts' count, or 0 for none.
  int parts_on_disk(std::size_t k) const;

  std::filesystem::path dir_, path_;
  std::string name_, extension_;
  int part_, parts_;
  std::vector<double> times_;
  std::vector<int> parts_of_;  // of each time: how many parts it was written in
};

}  // namespace isph
