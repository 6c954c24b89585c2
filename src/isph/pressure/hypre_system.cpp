// Built only with hypre (see CMakeLists.txt).
#ifdef ISPH_HAVE_HYPRE
#include "isph/pressure/hypre_system.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace isph {

bool mpi_finalised() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  return finalised != 0;
}

void ensure_mpi() {
  static const bool ready = [] {
#if defined(__SANITIZE_ADDRESS__)
    __lsan::ScopedDisabler not_ours;  // OpenMPI's start-up allocations live until exit, by design
#endif
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      MPI_Init(nullptr, nullptr);
      std::atexit([] {
#if defined(__SANITIZE_ADDRESS__)
        __lsan::ScopedDisabler not_ours;
#endif
        if (!mpi_finalised()) MPI_Finalize();
      });
    }
    HYPRE_Init();
    return true;
  }();
  (void)ready;
}

RankBlock rank_block(MPI_Comm comm, long long count, const char* what) {
  RankBlock block{0, count, 0};
  MPI_Exscan(&count, &block.first, 1, MPI_LONG_LONG, MPI_SUM, comm);
  MPI_Allreduce(&count, &block.total, 1, MPI_LONG_LONG, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) block.first = 0;  // MPI_Exscan leaves rank 0's result undefined
  if (block.total > INT32_MAX)
    throw std::runtime_error(std::string(what) + " has more than 2^31 - 1 unknowns over all ranks");
  return block;
}

HYPRE_Solver make_amg_preconditioner(AmgSmoother smoother) {
  HYPRE_Solver amg = nullptr;
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);  // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);    // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  if (smoother == AmgSmoother::l1_gauss_seidel) {
    // One forward sweep down the V-cycle and one backward sweep up (the cycle stays symmetric): half the
    // smoothing of a symmetric sweep each way, for about 20 % more BiCGSTAB iterations (docs/performance.md).
    HYPRE_BoomerAMGSetCycleRelaxType(amg, 13, 1);
    HYPRE_BoomerAMGSetCycleRelaxType(amg, 14, 2);
    HYPRE_BoomerAMGSetCycleRelaxType(amg, 9, 3);  // Gaussian elimination on the coarsest level
  } else {
    HYPRE_BoomerAMGSetRelaxType(amg, 6);  // hybrid symmetric Gauss-Seidel
  }
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  return amg;
}

namespace {
// The Krylov solver calls this instead of BoomerAMG's set-up: the hierarchy is built by
// rebuild_hierarchy() and reused while it keeps the iteration count low.
HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }
}  // namespace

HypreSystem::HypreSystem(MPI_Comm comm, int n, int first, int count)
    : comm_(comm), n_(n), first_(first), count_(count) {
  static_assert(sizeof(HYPRE_Int) == sizeof(std::int32_t), "hypre built with 32-bit local indices");
  ensure_mpi();
  MPI_Comm_size(comm_, &ranks_);
  HYPRE_BigInt starts[2] = {first, first + count};
  b_ = hypre_ParVectorCreate(comm_, n, starts);
  x_ = hypre_ParVectorCreate(comm_, n, starts);
  hypre_ParVectorInitialize(b_);
  hypre_ParVectorInitialize(x_);
  if (ranks_ == 1) {  // one matrix object for the whole run, pointed at each step's rows
    A_ = hypre_ParCSRMatrixCreate(comm_, n, n, starts, starts, 0, 0, 0);
    hypre_ParCSRMatrixInitialize(A_);
    hypre_CSRMatrixSetDataOwner(hypre_ParCSRMatrixDiag(A_), 0);
  }
}

HypreSystem::~HypreSystem() {
  if (mpi_finalised()) return;
  release_solvers();
  destroy_matrix();
  hypre_ParVectorDestroy(b_);
  hypre_ParVectorDestroy(x_);
}

void HypreSystem::destroy_matrix() {
  if (!A_) return;
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(A_);
  if (!hypre_CSRMatrixOwnsData(diag)) {  // the PPE's own arrays
    hypre_CSRMatrixJ(diag) = nullptr;
    hypre_CSRMatrixData(diag) = nullptr;
  }
  hypre_ParCSRMatrixDestroy(A_);
  A_ = nullptr;
}

void HypreSystem::set_rows(const CsrMatrix& own, const CsrMatrix& halo, const std::int32_t* halo_global) {
  if (ranks_ > 1) {  // a new matrix: the halo's columns change from step to step
    offd_columns_.assign(halo_global, halo_global + halo.non_zeros());
    std::sort(offd_columns_.begin(), offd_columns_.end());
    offd_columns_.erase(std::unique(offd_columns_.begin(), offd_columns_.end()), offd_columns_.end());
    destroy_matrix();
    HYPRE_BigInt starts[2] = {first_, first_ + count_};
    const auto offd_columns = static_cast<HYPRE_Int>(offd_columns_.size());
    A_ = hypre_ParCSRMatrixCreate(comm_, n_, n_, starts, starts, offd_columns, 0, halo.non_zeros());
    hypre_ParCSRMatrixInitialize(A_);
    hypre_CSRMatrixSetDataOwner(hypre_ParCSRMatrixDiag(A_), 0);
    copy_halo_block(halo, halo_global);
  }
  view_own_block(own);
  if (ranks_ > 1) hypre_MatvecCommPkgCreate(A_);
}

// hypre's diagonal block is the own block's arrays (no copy); only the row starts are hypre's.
void HypreSystem::view_own_block(const CsrMatrix& own) {
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(A_);
  std::copy_n(own.row_start.data(), count_ + 1, hypre_CSRMatrixI(diag));
  hypre_CSRMatrixJ(diag) = const_cast<HYPRE_Int*>(own.column.data());
  hypre_CSRMatrixData(diag) = const_cast<double*>(own.value.data());
  hypre_CSRMatrixNumNonzeros(diag) = own.non_zeros();
  hypre_ParCSRMatrixSetNumNonzeros(A_);
}

// The off-diagonal block, its columns numbered in the order of their global index (a copy: only the rows
// at the part's boundary have entries there).
void HypreSystem::copy_halo_block(const CsrMatrix& halo, const std::int32_t* halo_global) {
  hypre_CSRMatrix* offd = hypre_ParCSRMatrixOffd(A_);
  HYPRE_Int *oi = hypre_CSRMatrixI(offd), *oj = hypre_CSRMatrixJ(offd);
  double* ov = hypre_CSRMatrixData(offd);
  const bool entries = halo.rows() > 0;  // a halo block without rows has no entries
  for (int i = 0; i <= count_; ++i) oi[i] = entries ? halo.row_start[i] : 0;
  for (int k = 0; k < halo.non_zeros(); ++k) {
    oj[k] = static_cast<HYPRE_Int>(
        std::lower_bound(offd_columns_.begin(), offd_columns_.end(), halo_global[k]) - offd_columns_.begin());
    ov[k] = halo.value[k];
  }
  std::copy(offd_columns_.begin(), offd_columns_.end(), hypre_ParCSRMatrixColMapOffd(A_));
}

void HypreSystem::rebuild_hierarchy(double tolerance, int max_iterations, AmgSmoother smoother) {
  release_solvers();
  amg_ = make_amg_preconditioner(smoother);
  HYPRE_BoomerAMGSetup(amg_, reinterpret_cast<HYPRE_ParCSRMatrix>(A_), reinterpret_cast<HYPRE_ParVector>(b_),
                       reinterpret_cast<HYPRE_ParVector>(x_));
  HYPRE_ParCSRBiCGSTABCreate(comm_, &krylov_);
  HYPRE_ParCSRBiCGSTABSetTol(krylov_, tolerance);
  HYPRE_ParCSRBiCGSTABSetMaxIter(krylov_, max_iterations);
  HYPRE_ParCSRBiCGSTABSetPrecond(krylov_, HYPRE_BoomerAMGSolve, keep_hierarchy, amg_);
}

SolveReport HypreSystem::solve(double tolerance) {
  auto A = reinterpret_cast<HYPRE_ParCSRMatrix>(A_);
  auto b = reinterpret_cast<HYPRE_ParVector>(b_), x = reinterpret_cast<HYPRE_ParVector>(x_);
  HYPRE_ParCSRBiCGSTABSetup(krylov_, A, b, x);
  const HYPRE_Int status = HYPRE_ParCSRBiCGSTABSolve(krylov_, A, b, x);
  HYPRE_Int iterations = 0;
  double residual = 0.0;
  HYPRE_ParCSRBiCGSTABGetNumIterations(krylov_, &iterations);
  HYPRE_ParCSRBiCGSTABGetFinalRelativeResidualNorm(krylov_, &residual);
  HYPRE_ClearAllErrors();
  return {status == 0 && residual <= tolerance, static_cast<int>(iterations), residual};
}

void HypreSystem::precondition() {
  hypre_ParVectorSetConstantValues(x_, 0.0);
  HYPRE_BoomerAMGSolve(amg_, reinterpret_cast<HYPRE_ParCSRMatrix>(A_), reinterpret_cast<HYPRE_ParVector>(b_),
                       reinterpret_cast<HYPRE_ParVector>(x_));
  HYPRE_ClearAllErrors();
}

void HypreSystem::release_solvers() {
  if (mpi_finalised()) return;
  if (krylov_) HYPRE_ParCSRBiCGSTABDestroy(krylov_);
  if (amg_) HYPRE_BoomerAMGDestroy(amg_);
  krylov_ = nullptr;
  amg_ = nullptr;
}

}  // namespace isph

#endif  // ISPH_HAVE_HYPRE
