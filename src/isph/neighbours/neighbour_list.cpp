#include "isph/neighbours/neighbour_list.hpp"

#include <omp.h>

namespace isph {

void NeighbourList::build(const Points& points, const Kernel& kernel, const Kernel& colour_kernel,
                          CellGrid& grid) {
  const std::size_t n = points.n_real;
  const auto& x = points.position;
  const double support = kernel.support();
  const double support2 = support * support;
  grid.bin(x);

  // Pass 1: count neighbours; pass 2: fill. Storage only grows, so steady steps do not allocate.
  count_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t c = 0;
    grid.for_each_near(x[i], [&](std::int32_t j) { c += norm2(x[i] - x[j]) < support2; });
    count_[i] = c;
  }
  offset.resize(n + 1);
  offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + count_[i];
  const auto total = static_cast<std::size_t>(offset[n]);
  index.resize(total);
  W.resize(total);
  gradW.resize(total);
  W_colour.resize(total);

  kernel.visit([&](const auto& k) {
    colour_kernel.visit([&](const auto& kc) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        std::int64_t at = offset[i];
        grid.for_each_near(x[i], [&](std::int32_t j) {
          const Vec2 rij = x[i] - x[j];
          const double r2 = norm2(rij);
          if (r2 >= support2) return;
          const double r = std::sqrt(r2);
          index[at] = j;
          W[at] = k.W(r);
          gradW[at] = r > 0.0 ? (k.dW(r) / r) * rij : Vec2{};
          W_colour[at] = kc.W(r);
          ++at;
        });
      }
    });
  });
}

}  // namespace isph
