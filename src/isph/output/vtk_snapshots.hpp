#pragma once
// Particle snapshots in VTK XML (.vtu, inline base64 binary) and the ParaView series file (.pvd) that lists
// them. The fields written are those the ParticleSet registry marks for snapshots; none is named here.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "isph/output/vtk_xml.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

// The .vtu text of one snapshot: one VTK_VERTEX cell per particle, points (x, y, 0) in 2D and (x, y, z)
// in 3D from the position field, point data for every other snapshot field (vectors as 3-component Float64,
// z = 0 in 2D; double as Float64, int32 as Int32), and the time as field data TimeValue.
template <int D>
std::string vtu_text(const ParticleSet<D>& particles, double t);

class VtkSeries {
 public:
  // Creates output_dir/snapshots/ (and output_dir) if needed; a distributed run's rank writes part `part`
  // of `parts` (PvdSeries).
  explicit VtkSeries(const std::filesystem::path& output_dir, int part = 0, int parts = 1);

  // Writes output_dir/snapshots/particles_NNNNN.vtu (NNNNN = the number of snapshots before this one), then
  // rewrites output_dir/particles.pvd to list every snapshot so far. Both files are written to a temporary
  // name and renamed, so they are always complete. Returns the path of the .vtu.
  template <int D>
  std::filesystem::path write(const ParticleSet<D>& particles, double t);

  std::size_t snapshot_count() const { return series_.size(); }
  // The times of the files so far, and a series continued from them (PvdSeries::resume).
  std::vector<double> times() const { return series_.times(); }
  void resume(const std::vector<double>& times) { series_.resume(times); }
  std::filesystem::path pvd_path() const { return series_.path(); }

 private:
  PvdSeries series_;
};

}  // namespace isph
