#include "isph/neighbours/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace isph {

template <int D>
void CellGrid<D>::reset(Vec<D> lo, Vec<D> hi, double search_radius, int subdivisions) {
  const double cell_size = search_radius / subdivisions;
  reach_ = subdivisions;
  lo_ = lo;
  for (int k = 0; k < D; ++k) {
    n_[k] = std::max(1, static_cast<int>(std::floor((hi[k] - lo[k]) / cell_size)));
    inv_size_[k] = n_[k] / (hi[k] - lo[k]);  // cells of side >= cell_size
  }
}

template <int D>
void CellGrid<D>::bin(const std::vector<Vec<D>>& points) {
  sort_into_cells(points);
  gather_positions(points);
}

template <int D>
void CellGrid<D>::sort_into_cells(const std::vector<Vec<D>>& points) {
  const std::size_t n = points.size();
  std::size_t n_cells = 1;
  for (int k = 0; k < D; ++k) n_cells *= static_cast<std::size_t>(n_[k]);
  cell_start_.assign(n_cells + 1, 0);
  cell_index_.resize(n);
  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_index_[i] = cell_of(points[i]);
    ++cell_start_[cell_index_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[cursor_[cell_index_[i]]++] = static_cast<std::int32_t>(i);
}

template <int D>
void CellGrid<D>::gather_positions(const std::vector<Vec<D>>& points) {
  sorted_position_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) sorted_position_[k] = points[sorted_[k]];
}

template <int D>
void order_by_cell(const CellGrid<D>& grid, const std::vector<Vec<D>>& positions, std::vector<std::int32_t>& order) {
  CellGrid<D> copy = grid;
  copy.bin(positions);
  order.assign(copy.sorted().begin(), copy.sorted().end());
}

template class CellGrid<2>;
template class CellGrid<3>;
template void order_by_cell(const CellGrid<2>&, const std::vector<Vec<2>>&, std::vector<std::int32_t>&);
template void order_by_cell(const CellGrid<3>&, const std::vector<Vec<3>>&, std::vector<std::int32_t>&);

}  // namespace isph
