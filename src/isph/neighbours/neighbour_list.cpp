#include "isph/neighbours/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "isph/core/storage.hpp"

namespace isph {

template <int D>
void NeighbourList<D>::build(const Points<D>& points, const Kernel<D>& kernel, CellGrid<D>& grid,
                             std::size_t rows, const std::vector<std::int64_t>* point_id) {
  const std::size_t n = std::min(rows, points.n_real);
  const auto& x = points.position;
  const double support = kernel.support();
  const double support2 = support * support;
  if (point_id) {
    const std::vector<std::int64_t>& id = *point_id;
    grid.bin(x, [&](std::int32_t a, std::int32_t b) {
      if (id[a] != id[b]) return id[a] < id[b];
      for (int k = 0; k < D; ++k)
        if (x[a][k] != x[b][k]) return x[a][k] < x[b][k];
      return false;
    });
  } else {
    grid.bin(x);
  }

  // The candidates of row i are the slots of the grid's runs around x_i, in order; the points' positions in
  // slot order (rather than through the slots' indices) let the distance tests stream through memory.
  const auto& slot_point = grid.sorted();
  const auto& slot_position = grid.sorted_position();

  // Pass 1: count neighbours; pass 2: fill.
  resize_for_overwrite(count_, n);
  std::int32_t longest = 0;  // the longest row: the size of the threads' scratch rows
#pragma omp parallel for schedule(static) reduction(max : longest)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<D> xi = x[i];
    std::int32_t c = 0;
    grid.for_each_run_near(xi, [&](std::int32_t first, std::int32_t last) {
      for (std::int32_t s = first; s < last; ++s) c += norm2(xi - slot_position[s]) < support2;
    });
    count_[i] = c;
    longest = std::max(longest, c);
  }
  resize_for_overwrite(offset, n + 1);
  offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + count_[i];
  const auto total = static_cast<std::size_t>(offset[n]);
  resize_for_overwrite(index, total);
  resize_for_overwrite(W, total);
  resize_for_overwrite(gradient, total);
  row_r2_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  for (auto& row : row_r2_) resize_for_overwrite(row, static_cast<std::size_t>(longest));

  kernel.visit([&](const auto& k) {
    // Locals of the lambda, not of build(): clang 14 cannot reach build()'s locals from inside the loop.
    const double cutoff2 = support2;
    const auto& point_of_slot = slot_point;
    const auto& position_of_slot = slot_position;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      // The row's neighbours first, with |r_ij|^2 in the thread's scratch row (double, whatever the
      // precision kept); then the kernel over the row, a loop without branches.
      double* const r2 = row_r2_[static_cast<std::size_t>(omp_get_thread_num())].data();
      const Vec<D> xi = x[i];
      const std::int64_t row = offset[i];
      std::int64_t at = row;
      grid.for_each_run_near(xi, [&](std::int32_t first, std::int32_t last) {
        for (std::int32_t s = first; s < last; ++s) {
          const Vec<D> rij = xi - position_of_slot[s];
          const double d2 = norm2(rij);
          if (d2 >= cutoff2) continue;
          index[at] = point_of_slot[s];
          r2[at - row] = d2;
          PairData<D>::hold(gradient[at], rij);
          ++at;
        }
      });
      for (std::int64_t m = row; m < at; ++m) {
        const double r = std::sqrt(r2[m - row]);
        W[m] = static_cast<typename PairData<D>::Value>(k.W(r));
        const double dW_over_r = k.dW(r) / (r > 0.0 ? r : 1.0);  // the self pair (r = 0) has no gradient
        gradient[m] = PairData<D>::store(r > 0.0 ? dW_over_r : 0.0, gradient[m]);
      }
    }
  });
}

template struct NeighbourList<2>;
template struct NeighbourList<3>;

}  // namespace isph
