#include "isph/neighbours/neighbour_list.hpp"

#include <omp.h>

#include "isph/core/storage.hpp"

namespace isph {

void NeighbourList::build(const Points& points, const Kernel& kernel, CellGrid& grid) {
  const std::size_t n = points.n_real;
  const auto& x = points.position;
  const double support = kernel.support();
  const double support2 = support * support;
  grid.bin(x);

  // Pass 1: count neighbours; pass 2: fill.
  resize_for_overwrite(count_, n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t c = 0;
    grid.for_each_near(x[i], [&](std::int32_t j) { c += norm2(x[i] - x[j]) < support2; });
    count_[i] = c;
  }
  resize_for_overwrite(offset, n + 1);
  offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + count_[i];
  const auto total = static_cast<std::size_t>(offset[n]);
  resize_for_overwrite(index, total);
  resize_for_overwrite(W, total);
  resize_for_overwrite(gradW, total);

  kernel.visit([&](const auto& k) {
    const double cutoff2 = support2;  // a local of the lambda: clang 14 cannot reach support2 from the loop
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::int64_t at = offset[i];
      grid.for_each_near(x[i], [&](std::int32_t j) {
        const Vec2 rij = x[i] - x[j];
        const double r2 = norm2(rij);
        if (r2 >= cutoff2) return;
        const double r = std::sqrt(r2);
        index[at] = j;
        W[at] = k.W(r);
        gradW[at] = r > 0.0 ? (k.dW(r) / r) * rij : Vec2{};
        ++at;
      });
    }
  });
}

}  // namespace isph
