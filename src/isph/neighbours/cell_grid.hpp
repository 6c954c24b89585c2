#pragma once
// A uniform grid of square (2D) or cubic (3D) cells, side >= the kernel support, over a box; points are
// binned by a counting sort so that each cell's points are contiguous. Cells are numbered with x fastest,
// then y, then z.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "isph/core/vec.hpp"

namespace isph {

template <int D>
class CellGrid {
 public:
  // Cells of side >= search_radius / subdivisions covering [lo, hi]; a query scans `subdivisions` cells
  // on each side, so finer cells test fewer candidates per particle.
  void reset(Vec<D> lo, Vec<D> hi, double search_radius, int subdivisions = 1);
  void bin(const std::vector<Vec<D>>& points);
  // As bin, each cell's points then in the order of before(a, b) (a strict weak order on point indices)
  // rather than their indices': a distributed run's cells so hold their points in an order that does not
  // depend on how the particles are dealt out to the ranks.
  template <class Before>
  void bin(const std::vector<Vec<D>>& points, Before&& before) {
    sort_into_cells(points);
    for (std::size_t c = 0; c + 1 < cell_start_.size(); ++c)
      std::sort(sorted_.begin() + cell_start_[c], sorted_.begin() + cell_start_[c + 1], before);
    gather_positions(points);
  }

  // The number of cells along axis k, and the cell of p along it.
  int cells(int k) const { return n_[k]; }
  int cell_along(int k, Vec<D> p) const {
    return std::clamp(static_cast<int>((p[k] - lo_[k]) * inv_size_[k]), 0, n_[k] - 1);
  }
  int cell_of(Vec<D> p) const {
    int c = cell_along(D - 1, p);
    for (int k = D - 2; k >= 0; --k) c = c * n_[k] + cell_along(k, p);
    return c;
  }
  // Points of cell c are sorted()[start(c) .. start(c + 1)).
  std::int32_t start(int c) const { return cell_start_[c]; }
  const std::vector<std::int32_t>& sorted() const { return sorted_; }
  // The binned points' positions in that order: sorted_position()[k] = points[sorted()[k]].
  const std::vector<Vec<D>>& sorted_position() const { return sorted_position_; }

  // Visit the block of cells within the search radius of p's cell (3^D cells for one subdivision) as its
  // rows along x, each a run of consecutive slots [first, last) of sorted(): f(first, last), rows in
  // ascending y, then z.
  template <class F>
  void for_each_run_near(Vec<D> p, F&& f) const {
    std::array<int, D> lo, hi;
    for (int k = 0; k < D; ++k) {
      const int c = cell_along(k, p);
      lo[k] = std::max(c - reach_, 0);
      hi[k] = std::min(c + reach_, n_[k] - 1);
    }
    auto run = [&](int row) { f(cell_start_[row + lo[0]], cell_start_[row + hi[0] + 1]); };
    if constexpr (D == 2) {
      for (int y = lo[1]; y <= hi[1]; ++y) run(y * n_[0]);
    } else {
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) run((z * n_[1] + y) * n_[0]);
    }
  }
  // Visit every point in the block of cells within the search radius of p's cell.
  template <class F>
  void for_each_near(Vec<D> p, F&& f) const {
    for_each_run_near(p, [&](std::int32_t first, std::int32_t last) {
      for (std::int32_t k = first; k < last; ++k) f(sorted_[k]);
    });
  }

 private:
  void sort_into_cells(const std::vector<Vec<D>>& points);   // bin's counting sort
  void gather_positions(const std::vector<Vec<D>>& points);  // sorted_position_ in the slots' order
  Vec<D> lo_;
  Vec<D> inv_size_ = filled<D>(1.0);
  std::array<int, D> n_{};
  int reach_ = 1;
  std::vector<std::int32_t> cell_start_, sorted_, cell_index_, cursor_;
  std::vector<Vec<D>> sorted_position_;
};

// The permutation that orders particles by cell (x fastest), stable within a cell:
// new position k holds old particle order[k].
template <int D>
void order_by_cell(const CellGrid<D>& grid, const std::vector<Vec<D>>& positions, std::vector<std::int32_t>& order);

}  // namespace isph
