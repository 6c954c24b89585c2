#include "isph/operators/operators.hpp"

#include "isph/core/parallel.hpp"

namespace isph {

void point_volumes(const Points& points, const std::vector<double>& psi, std::vector<double>& volumes) {
  volumes.resize(points.size());
  for_each_particle(points.size(), [&](std::size_t j) { volumes[j] = 1.0 / psi[points.parent[j]]; });
}

void compute_correction(const Neighbourhood& nb, double det_min, Correction& c) {
  const std::size_t n = nb.points.n_real;
  c.a_inverse.resize(n);
  c.laplacian_factor.resize(n);
  for_each_particle(n, [&](std::size_t i) {
    Mat2 a = corrective_tensor(nb, i);
    if (!(a.det() >= det_min)) a = Mat2::identity();  // guard, notes §4
    c.a_inverse[i] = a.inverse();
    c.laplacian_factor[i] = 8.0 / (2.0 + a.trace());
  });
}

}  // namespace isph
