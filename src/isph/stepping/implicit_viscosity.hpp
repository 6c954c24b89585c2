#pragma once
// Backward Euler of the viscous term (notes §10): (I - s V) u* = u^n + dt f, with s_i = dt / (rho_i Re) and V
// the case's viscous term (nested or pairwise), which is linear in u (a wall image carries S u). V is never
// assembled: BiCGSTAB applies it, two or four particle sweeps per product (on a distributed run the unknowns
// are the rank's own particles' and V reads its copies' from their owners; pressure/operator_bicgstab.hpp). Its preconditioner is either the
// diagonal of I - s V_pairwise (jacobi) or one BoomerAMG V-cycle on I - s V_pairwise assembled with the
// case's viscosities (amg; docs/decisions.md). Stable at any step for a dissipative V, so the viscous limit
// no longer sets the step.
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "isph/core/vec.hpp"
#include "isph/model/numerics.hpp"
#include "isph/operators/viscous.hpp"
#include "isph/pressure/amg_preconditioner.hpp"
#include "isph/pressure/csr_matrix.hpp"
#include "isph/pressure/operator_bicgstab.hpp"

namespace isph {

struct ViscousSolveReport {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // relative residual |b - (I - s V) u| / |b|
};

// I - s V_pairwise in compressed rows (csr_matrix.hpp's layout), the D components of the unknowns
// interleaved (u_0x, u_0y, (u_0z,) u_1x, ...): row D i + m holds the columns D p + m of the parents p of i's
// neighbours. A row with s_i = 0 is the identity (a held body's Dirichlet row). scratch: one row's staging
// per thread, grown as needed.
template <int D>
struct PairwiseStepMatrix {
  void assemble(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousTerm& term,
                const std::vector<double>& mu, const std::vector<double>& scale);
  CsrMatrix A;

 private:
  struct RowScratch {
    std::vector<std::int32_t> column;
    std::vector<Vec<D>> value;
  };
  std::vector<std::int32_t> row_length_;
  std::vector<RowScratch> scratch_;
};

// The stiff rows' own block of I - s V: the rows whose viscous part outweighs the identity, s_i mu_j >=
// threshold for some neighbour j, exact (ViscousTerm::linearised_row), restricted to the stiff columns and
// factorised by sparse LU. In a settling body these are the solid and one support of fluid around it. At
// most max_members rows, the stiffest: the factorisation grows faster than the block (a whole box of fluid
// at Re = 1 is stiff, and its LU would take gigabytes).
template <int D>
class StiffBlock {
 public:
  void assemble(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousTerm& term,
                const std::vector<double>& mu, const std::vector<double>& scale, double threshold,
                std::size_t max_members);
  // Whether it holds rows and its factorisation succeeded.
  bool usable() const { return !members_.empty() && factorised_; }
  // z_S = A_SS^{-1} r_S on the stiff unknowns; the others of z are left as they are.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> z) const;
  // The particles of the block in its order; its unknowns are D k, ..., D k + D - 1 for the k-th.
  const std::vector<std::int32_t>& members() const { return members_; }
  const Eigen::SparseMatrix<double>& matrix() const { return A_; }

 private:
  std::vector<std::int32_t> members_, local_;  // local_: the index in members_, -1 outside
  std::vector<double> stiffness_, ordered_;     // s_i max_j mu_j, and a copy for the selection
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> A_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
  bool factorised_ = false;
  mutable Eigen::VectorXd r_s_, z_s_;
};

template <int D>
class ImplicitViscosity {
 public:
  // div_tau = V(u) at every row of the neighbourhood. u holds the rows' values; on a distributed run V first
  // refreshes the entries of the halo's copies that follow them.
  using Term = std::function<void(std::vector<Vec<D>>& u, std::vector<Vec<D>>& div_tau)>;

  // krylov: BiCGSTAB on this process or over the ranks, with the case's tolerance; stiff_threshold: s mu at
  // and above which a row is stiff (stiff-block), h^2 in a run; max_block: the most rows the stiff block
  // takes (on each rank of a distributed run, whose block holds its own rows alone: block Jacobi over them);
  // amg: the V-cycle of the amg preconditioner, on this process or over the ranks.
  ImplicitViscosity(ViscousPreconditioner preconditioner, std::unique_ptr<OperatorBiCGSTAB> krylov,
                    double stiff_threshold, std::size_t max_block,
                    std::unique_ptr<AmgPreconditioner> amg = make_amg_preconditioner())
      : preconditioner_(preconditioner),
        krylov_(std::move(krylov)),
        stiff_threshold_(stiff_threshold),
        max_block_(max_block),
        amg_(std::move(amg)) {}

  // This step's preconditioner for the scales s_i (0 in a Dirichlet row), from the pairwise form with the
  // term's blending and eta; the unknowns are the neighbourhood's rows.
  void prepare(const Neighbourhood<D>& nb, const Correction<D>& c, const ViscousTerm& term,
               const std::vector<double>& mu, const std::vector<double>& scale);
  // u: in, the starting guess; out, u* (at the rows: a distributed run's copies are left as they were).
  ViscousSolveReport solve(const Term& V, const std::vector<double>& scale, const std::vector<Vec<D>>& b,
                           std::vector<Vec<D>>& u);

 private:
  ViscousPreconditioner preconditioner_;
  std::unique_ptr<OperatorBiCGSTAB> krylov_;
  std::size_t rows_ = 0;  // the unknowns' particles, [0, rows_)
  double stiff_threshold_;
  std::size_t max_block_;
  std::vector<Vec<D>> in_, out_;  // V's argument and value, reused between products
  Eigen::VectorXd b_, x_, inverse_diagonal_;
  PairwiseStepMatrix<D> pairwise_;
  std::unique_ptr<AmgPreconditioner> amg_;
  StiffBlock<D> stiff_;
};

}  // namespace isph
