#pragma once
// Assembly of the pressure Poisson equation, Eq. (15), discretised by Eq. (20) with the pair density
// 2 / (rho_i + rho_j) (notes §3). Images are not unknowns: their coefficient folds into the parent's
// column, which makes dp/dn = 0 exact at every kind of side (rows sum to zero). Without an open boundary the
// system is singular, so the row of one pinned particle is replaced by p = 0 (notes §8). The matrix is stored
// as A = -L so that its diagonal is positive.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "isph/core/over_ranks.hpp"
#include "isph/operators/operators.hpp"
#include "isph/pressure/csr_matrix.hpp"

namespace isph {

// How the pressure source also restores the particles' number density (docs/decisions.md, "Density
// relaxation"): alpha = 0 is the paper's divergence-free source alone.
struct DensityRelaxation {
  double alpha = 0.0;
  double psi_0 = 1.0;  // the number density of the square (2D) or cubic (3D) lattice of spacing dx
  double time = 1.0;   // tau = h / U: the term moves particles at a speed that does not depend on dt
  // The phase of each particle, where bodies have any: a solid particle's number density is its body's rigid
  // layout, which no flow can change, so it takes no term (docs/decisions.md, "Forces on a body that moves
  // through its own wake").
  const std::vector<std::int32_t>* phase = nullptr;
};

// The right-hand side of Eq. (15), -div u* / dt, less alpha (1 - psi_i/psi_0) / (dt tau) at the fluid's
// particles where density relaxation is on, with its volume-weighted mean removed so that the pinned row (set
// to p = 0) absorbs only what is left of the inconsistency of the singular Neumann problem. Returns the
// largest |div u*|. In a distributed run (`ranks`) the rows are this rank's own particles', the mean and the
// largest value those of all ranks, and `pinned` -1 where the pinned particle is another rank's.
template <int D>
double pressure_source(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<Vec<D>>& u_star,
                       double dt, std::int32_t pinned, Eigen::VectorXd& rhs,
                       DensityRelaxation relaxation = {}, const OverRanks* ranks = nullptr);

class PressureSystem {
 public:
  // Assemble A = -L(1/rho) in compressed rows, in parallel, one row for each row of the neighbour list (every
  // real particle, or a rank's own), its columns the real points (images folded into their parents), in the
  // own and halo blocks (csr_matrix.hpp: on one process every column is the own block's); `pinned` is the
  // row replaced by p = 0 (none if it is no row).
  template <int D>
  void assemble(const Neighbourhood<D>& nb, const Correction<D>& c, const std::vector<double>& rho, double eta2,
                std::int32_t pinned);
  const CsrMatrix& matrix() const { return A_; }  // the own block: the whole matrix on one process
  const CsrMatrix& halo_block() const { return halo_; }

 private:
  struct RowScratch {  // one thread's unmerged row
    std::vector<std::int32_t> column;
    std::vector<double> value;
  };
  CsrMatrix A_, halo_;
  std::vector<std::array<std::int32_t, 2>> row_length_;  // each row's entries in the own and halo blocks
  std::vector<RowScratch> scratch_;
};

}  // namespace isph
