#include "isph/pressure/linear_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "isph/pressure/hypre_solver.hpp"

namespace isph {

SolveReport LinearSolver::solve_blocks(const CsrMatrix& own, const CsrMatrix& halo, const Vector& b,
                                       Vector& x) {
  if (halo.non_zeros() > 0)
    throw std::logic_error("a solver on one process was given rows with a halo block");
  return solve(own, b, x);
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, std::int32_t>;

// Eigen's solvers want each row's columns in ascending order: A's rows, with the diagonal put back.
void copy_sorted(const CsrMatrix& A, SparseMatrix& out) {
  const std::int32_t n = A.rows();
  out.resize(n, n);
  out.resizeNonZeros(A.non_zeros());
  std::copy(A.row_start.begin(), A.row_start.end(), out.outerIndexPtr());
#pragma omp parallel for schedule(static)
  for (std::int32_t i = 0; i < n; ++i) {
    std::int32_t* col = out.innerIndexPtr();
    double* val = out.valuePtr();
    for (std::int32_t a = A.row_start[i]; a < A.row_start[i + 1]; ++a) {
      std::int32_t b = a;
      for (; b > A.row_start[i] && col[b - 1] > A.column[a]; --b) {
        col[b] = col[b - 1];
        val[b] = val[b - 1];
      }
      col[b] = A.column[a];
      val[b] = A.value[a];
    }
  }
}

template <class Preconditioner>
class EigenBiCGSTAB final : public LinearSolver {
 public:
  EigenBiCGSTAB(double tolerance, int max_iterations) {
    solver_.setTolerance(tolerance);
    solver_.setMaxIterations(max_iterations);
  }
  SolveReport solve(const CsrMatrix& matrix, const Vector& b, Vector& x) override {
    copy_sorted(matrix, A_);
    solver_.compute(A_);
    if (solver_.info() != Eigen::Success) return {false, 0, std::numeric_limits<double>::quiet_NaN()};
    x = solver_.solveWithGuess(b, x);
    const double bnorm = b.norm();
    const double residual = bnorm > 0.0 ? (b - A_ * x).norm() / bnorm : 0.0;
    return {solver_.info() == Eigen::Success && x.allFinite(), static_cast<int>(solver_.iterations()), residual};
  }

 private:
  SparseMatrix A_;
  Eigen::BiCGSTAB<SparseMatrix, Preconditioner> solver_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind, double tolerance, int max_iterations,
                                                 int amg_reuse, AmgSmoother smoother,
                                                 bool keep_setup_matrix) {
  switch (kind) {
    case LinearSolverKind::bicgstab_jacobi:
      return std::make_unique<EigenBiCGSTAB<Eigen::DiagonalPreconditioner<double>>>(tolerance, max_iterations);
    case LinearSolverKind::bicgstab_amg:
      return make_hypre_solver(tolerance, max_iterations, amg_reuse, smoother, keep_setup_matrix);
    case LinearSolverKind::bicgstab_ilut:
      break;
  }
  return std::make_unique<EigenBiCGSTAB<Eigen::IncompleteLUT<double, std::int32_t>>>(tolerance, max_iterations);
}

}  // namespace isph
