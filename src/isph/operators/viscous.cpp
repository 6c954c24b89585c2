#include "isph/operators/viscous.hpp"

#include "isph/core/parallel.hpp"

namespace isph {

template <int D>
void ViscousTerm::apply(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u,
                        const std::vector<double>& mu, ViscousWorkspace<D>& w, std::vector<Vec<D>>& div_tau) const {
  const std::size_t n = nb.list.rows();
  if (form == ViscousOperator::nested) {
    // Every real point's entry, as the divergence reads them: a rank's copies of other ranks' particles are
    // real points past the list's rows, whose entries their owners compute.
    w.grad_u.resize(nb.points.n_real);
    w.stress.resize(nb.points.n_real);
    for_each_particle(n, [&](std::size_t i) {
      const Mat<D> G = vector_gradient(nb, c, u, i);
      w.grad_u[i] = G;
      w.stress[i] = mu[i] * (G + G.transpose());  // Eq. (3)
    });
    if (w.refresh_copies) {
      w.refresh_copies(w.grad_u);
      w.refresh_copies(w.stress);
    }
    const bool banded = in_wall_band_.size() == n;
    for_each_particle(n, [&](std::size_t i) {
      div_tau[i] = banded && in_wall_band_[i] ? pairwise_viscous_term(nb, c, u, mu, blending, eta2, i)
                                              : nested_viscous_divergence(nb, c, w, mu, i);
    });
  } else {
    for_each_particle(n, [&](std::size_t i) {
      div_tau[i] = pairwise_viscous_term(nb, c, u, mu, blending, eta2, i);
    });
  }
}

template <int D>
void ViscousTerm::find_wall_band(const Neighbourhood<D>& nb,
                                 const std::vector<std::uint8_t>& at_no_slip_body) {
  if (form != ViscousOperator::nested || band_form != WallBand::pairwise) {
    in_wall_band_.clear();
    return;
  }
  const bool bodies = !at_no_slip_body.empty();
  in_wall_band_.resize(nb.list.rows());
  for_each_particle(nb.list.rows(), [&](std::size_t i) {
    bool meets_a_wall = false;
    for (auto k = nb.list.begin(i); k < nb.list.end(i) && !meets_a_wall; ++k) {
      const auto j = nb.list.index[k];
      const Vec<D> r = nb.points.reflect[j];
      for (int a = 0; a < D; ++a) meets_a_wall = meets_a_wall || r[a] != 1.0;
      meets_a_wall = meets_a_wall || (bodies && at_no_slip_body[nb.points.parent[j]]);
    }
    in_wall_band_[i] = meets_a_wall;
  });
}

template <int D>
double ViscousTerm::diagonal(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& mu,
                             std::size_t i) const {
  double d = 0.0;
  for (auto k = nb.list.begin(i); k < nb.list.end(i); ++k) {
    const auto j = nb.list.index[k];
    const auto p = nb.points.parent[j];
    // A wall image of i itself carries S u_i: its pair adds w (1 - S) to the diagonal (S averaged over the
    // components: -1 at a no-slip wall, 0 at a slip wall, 1 for a periodic copy).
    const Vec<D> scale = nb.points.velocity_scale[j];
    const double self_image = p == static_cast<std::int32_t>(i) ? sum(scale) / D : 0.0;
    d -= laplacian_weight(nb, c, i, k, eta2) * pair_viscosity(blending, mu[i], mu[p]) * (1.0 - self_image);
  }
  return d;  // lap f_i = sum_j w_ij (f_i - f_j) with w_ij < 0, so -d lap_i / d f_i > 0
}

template void ViscousTerm::apply(const Neighbourhood<2>&, const Correction<2>&, const std::vector<Vec<2>>&,
                                 const std::vector<double>&, ViscousWorkspace<2>&, std::vector<Vec<2>>&) const;
template void ViscousTerm::find_wall_band(const Neighbourhood<2>&, const std::vector<std::uint8_t>&);
template double ViscousTerm::diagonal(const Neighbourhood<2>&, const Correction<2>&, const std::vector<double>&,
                                      std::size_t) const;
template void ViscousTerm::apply(const Neighbourhood<3>&, const Correction<3>&, const std::vector<Vec<3>>&,
                                 const std::vector<double>&, ViscousWorkspace<3>&, std::vector<Vec<3>>&) const;
template void ViscousTerm::find_wall_band(const Neighbourhood<3>&, const std::vector<std::uint8_t>&);
template double ViscousTerm::diagonal(const Neighbourhood<3>&, const Correction<3>&, const std::vector<double>&,
                                      std::size_t) const;

}  // namespace isph
