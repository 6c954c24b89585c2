#include "isph/neighbours/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace isph {

void CellGrid::reset(Vec2 lo, Vec2 hi, double search_radius, int subdivisions) {
  const double cell_size = search_radius / subdivisions;
  reach_ = subdivisions;
  lo_ = lo;
  nx_ = std::max(1, static_cast<int>(std::floor((hi.x - lo.x) / cell_size)));
  ny_ = std::max(1, static_cast<int>(std::floor((hi.y - lo.y) / cell_size)));
  inv_size_ = {nx_ / (hi.x - lo.x), ny_ / (hi.y - lo.y)};  // cells of side >= cell_size
}

int CellGrid::cell_x(Vec2 p) const {
  return std::clamp(static_cast<int>((p.x - lo_.x) * inv_size_.x), 0, nx_ - 1);
}
int CellGrid::cell_y(Vec2 p) const {
  return std::clamp(static_cast<int>((p.y - lo_.y) * inv_size_.y), 0, ny_ - 1);
}

void CellGrid::bin(const std::vector<Vec2>& points) {
  const std::size_t n = points.size();
  const std::size_t n_cells = static_cast<std::size_t>(nx_) * ny_;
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
  sorted_position_.resize(n);
  for (std::size_t k = 0; k < n; ++k) sorted_position_[k] = points[sorted_[k]];
}

void order_by_cell(const CellGrid& grid, const std::vector<Vec2>& positions, std::vector<std::int32_t>& order) {
  CellGrid copy = grid;
  copy.bin(positions);
  order.assign(copy.sorted().begin(), copy.sorted().end());
}

}  // namespace isph
