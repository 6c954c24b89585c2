#pragma once
// This process's share of a pressure solve with hypre (only where isph is built with hypre): rows
// [first, first + count) of an n x n system as a ParCSR matrix, its right-hand side and solution, and
// BiCGSTAB preconditioned by a BoomerAMG hierarchy that is kept until rebuild_hierarchy() is called. Every
// rank of the communicator calls the same members in the same order (they are collective).
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "isph/pressure/csr_matrix.hpp"
#include "isph/pressure/linear_solver.hpp"

namespace isph {

// MPI and hypre are process-wide libraries: initialised once, on first use, finalised at exit.
void ensure_mpi();
// After MPI_Finalize no hypre object may be destroyed: one that outlives MPI is left to the ending process.
bool mpi_finalised();
// The BoomerAMG set-up isph uses as the preconditioner of its pressure solve: one V-cycle, HMIS coarsening,
// extended+i interpolation, the smoother named.
HYPRE_Solver make_amg_preconditioner(AmgSmoother smoother);

// A rank's block of unknowns among all ranks', in rank order: [first, first + count) of total. Collective;
// std::runtime_error naming `what` past hypre's 32-bit global indices (Debian's HYPRE_BigInt).
struct RankBlock {
  long long first = 0, count = 0, total = 0;
};
RankBlock rank_block(MPI_Comm comm, long long count, const char* what);

class HypreSystem {
 public:
  HypreSystem(MPI_Comm comm, int n, int first, int count);
  ~HypreSystem();
  HypreSystem(const HypreSystem&) = delete;
  HypreSystem& operator=(const HypreSystem&) = delete;

  int first() const { return first_; }
  int count() const { return count_; }
  // This step's rows, in their own and halo blocks (csr_matrix.hpp), with the global column of each of the
  // halo block's entries. hypre works on the own block in place, as its diagonal block (it must stay
  // unchanged until the solve is done); the halo block, empty on one process, becomes its off-diagonal block.
  void set_rows(const CsrMatrix& own, const CsrMatrix& halo, const std::int32_t* halo_global);
  double* b() { return vector_data(b_); }
  double* x() { return vector_data(x_); }

  bool has_hierarchy() const { return amg_ != nullptr; }
  // A new BoomerAMG hierarchy on the current matrix. Its coarse levels are kept; every solve puts the
  // matrix it is given in as the fine level (hypre_BoomerAMGSolve sets A_array[0] = A), so nothing of the
  // matrix of the set-up step is used later.
  void rebuild_hierarchy(double tolerance, int max_iterations, AmgSmoother smoother);
  SolveReport solve(double tolerance);  // BiCGSTAB from x
  // x = M^{-1} b: one V-cycle of the hierarchy from x = 0, the preconditioner alone.
  void precondition();

 private:
  static double* vector_data(hypre_ParVector* v) { return hypre_VectorData(hypre_ParVectorLocalVector(v)); }
  void view_own_block(const CsrMatrix& own);
  void copy_halo_block(const CsrMatrix& halo, const std::int32_t* halo_global);
  void destroy_matrix();
  void release_solvers();

  MPI_Comm comm_;
  int n_, first_, count_, ranks_ = 1;
  hypre_ParCSRMatrix* A_ = nullptr;
  hypre_ParVector *b_ = nullptr, *x_ = nullptr;
  HYPRE_Solver amg_ = nullptr, krylov_ = nullptr;
  std::vector<HYPRE_BigInt> offd_columns_;
};

}  // namespace isph
