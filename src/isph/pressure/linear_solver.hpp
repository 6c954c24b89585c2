#pragma once
// The linear-solver interface for the pressure Poisson equation, and the Eigen implementations.
#include <memory>

#include <Eigen/Sparse>

#include "isph/model/numerics.hpp"
#include "isph/pressure/csr_matrix.hpp"

namespace isph {

using Vector = Eigen::VectorXd;

struct SolveReport {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // relative residual |b - A x| / |b|
};

// What a solver carries from one solve to the next besides the warm start x: for the AMG solver, the
// matrix its hierarchy was built on and how many solves the hierarchy has served. A checkpoint keeps it, so
// that a resumed run rebuilds the very hierarchy the uninterrupted run would still be using.
struct SolverMemory {
  CsrMatrix hierarchy_matrix;  // no rows: no hierarchy (the next solve builds one), or not kept
  int solves_on_hierarchy = 0;
  int fresh_iterations = 0;  // iterations of the first solve on it (the test of its ageing)
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Solve A x = b to the relative tolerance, starting from the x given (warm start).
  virtual SolveReport solve(const CsrMatrix& A, const Vector& b, Vector& x) = 0;
  // The same with the rows in their own and halo blocks (csr_matrix.hpp), as a distributed run assembles
  // them; a solver on one process takes a halo block without entries alone (std::logic_error otherwise).
  virtual SolveReport solve_blocks(const CsrMatrix& own, const CsrMatrix& halo, const Vector& b, Vector& x);
  // The memory above (kept by the solver, not copied); solvers that build everything afresh in each solve
  // have none (nullptr).
  virtual const SolverMemory* memory() const { return nullptr; }
  virtual void restore(const SolverMemory&) {}
};

// This process's solve (a distributed run's is its RankExchange's). amg_reuse: steps one AMG hierarchy may
// serve; keep_setup_matrix: keep a copy of the matrix of each AMG set-up in SolverMemory, which only a
// checkpoint needs (12 bytes a nonzero, some 1.3 KB a particle in 3D); these and the smoother bicgstab-amg
// only: the Eigen solvers run with this process's OpenMP threads.
std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind, double tolerance, int max_iterations,
                                                 int amg_reuse = 20,
                                                 AmgSmoother smoother = AmgSmoother::l1_gauss_seidel,
                                                 bool keep_setup_matrix = true);

}  // namespace isph
