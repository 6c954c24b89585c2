#include "isph/operators/operators.hpp"

#include "isph/core/parallel.hpp"

namespace isph {

template <int D>
void point_volumes(const Points<D>& points, const std::vector<double>& psi, std::vector<double>& volumes) {
  volumes.resize(points.size());
  for_each_particle(points.size(), [&](std::size_t j) { volumes[j] = 1.0 / psi[points.parent[j]]; });
}

template <int D>
void compute_correction(const Neighbourhood<D>& nb, double det_min, Correction<D>& c) {
  const std::size_t n = nb.list.rows();
  c.a_inverse.resize(n);
  c.laplacian_factor.resize(n);
  for_each_particle(n, [&](std::size_t i) {
    Mat<D> a = corrective_tensor(nb, i);
    if (!(a.det() >= det_min)) a = Mat<D>::identity();  // guard, notes §4
    c.a_inverse[i] = a.inverse();
    c.laplacian_factor[i] = laplacian_factor(a);
  });
}

template void point_volumes(const Points<2>&, const std::vector<double>&, std::vector<double>&);
template void point_volumes(const Points<3>&, const std::vector<double>&, std::vector<double>&);
template void compute_correction(const Neighbourhood<2>&, double, Correction<2>&);
template void compute_correction(const Neighbourhood<3>&, double, Correction<3>&);

}  // namespace isph
