// hypre's BoomerAMG as preconditioner of BiCGSTAB, behind the LinearSolver interface (notes §8). The
// matrix is handed to hypre row by row straight from the compressed rows of the assembled PPE.
#include "isph/pressure/hypre_solver.hpp"

#ifdef ISPH_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <algorithm>
#include <memory>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace isph {

namespace {

// After MPI_Finalize no hypre object may be destroyed: one that outlives MPI (a static at exit) is left to
// the ending process.
bool mpi_finalised() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  return finalised != 0;
}

// MPI and hypre are process-wide libraries: initialised once, on first use, finalised at exit.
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

// A hypre ParCSR matrix filled straight from the compressed rows of A (one process: all of it is the
// "diagonal" block). hypre wants each row's diagonal entry first.
class HypreMatrix {
 public:
  explicit HypreMatrix(const SparseMatrix& A) {
    const auto n = static_cast<HYPRE_Int>(A.rows());
    const auto nnz = static_cast<HYPRE_Int>(A.nonZeros());
    HYPRE_BigInt starts[2] = {0, n};
    par_ = hypre_ParCSRMatrixCreate(MPI_COMM_WORLD, n, n, starts, starts, 0, nnz, 0);
    hypre_ParCSRMatrixInitialize(par_);
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(par_);
    HYPRE_Int* row = hypre_CSRMatrixI(diag);
    HYPRE_Int* col = hypre_CSRMatrixJ(diag);
    double* value = hypre_CSRMatrixData(diag);
    const std::int32_t* outer = A.outerIndexPtr();
    std::copy_n(outer, n + 1, row);
#pragma omp parallel for schedule(static)
    for (HYPRE_Int i = 0; i < n; ++i) {
      std::copy(A.innerIndexPtr() + outer[i], A.innerIndexPtr() + outer[i + 1], col + outer[i]);
      std::copy(A.valuePtr() + outer[i], A.valuePtr() + outer[i + 1], value + outer[i]);
      for (HYPRE_Int k = outer[i]; k < outer[i + 1]; ++k)
        if (col[k] == i) {
          std::swap(col[k], col[outer[i]]);
          std::swap(value[k], value[outer[i]]);
          break;
        }
    }
    hypre_ParCSRMatrixSetNumNonzeros(par_);
  }
  ~HypreMatrix() {
    if (!mpi_finalised()) hypre_ParCSRMatrixDestroy(par_);
  }
  HypreMatrix(const HypreMatrix&) = delete;
  HypreMatrix& operator=(const HypreMatrix&) = delete;
  HYPRE_ParCSRMatrix parcsr() const { return reinterpret_cast<HYPRE_ParCSRMatrix>(par_); }

 private:
  hypre_ParCSRMatrix* par_;
};

// A hypre ParVector of n values on this process, created once and filled in place.
class HypreVector {
 public:
  explicit HypreVector(int n) {
    HYPRE_BigInt starts[2] = {0, n};
    par_ = hypre_ParVectorCreate(MPI_COMM_WORLD, n, starts);
    hypre_ParVectorInitialize(par_);
  }
  ~HypreVector() {
    if (!mpi_finalised()) hypre_ParVectorDestroy(par_);
  }
  HypreVector(const HypreVector&) = delete;
  HypreVector& operator=(const HypreVector&) = delete;
  HYPRE_ParVector par() const { return reinterpret_cast<HYPRE_ParVector>(par_); }
  double* data() { return hypre_VectorData(hypre_ParVectorLocalVector(par_)); }
  void set(const Vector& v) { std::copy_n(v.data(), v.size(), data()); }
  void get(Vector& v) { std::copy_n(data(), v.size(), v.data()); }

 private:
  hypre_ParVector* par_;
};

// The Krylov solver calls this instead of BoomerAMG's setup: the hierarchy is set up by refresh() and
// reused while it keeps the iteration count low (the matrix changes little from one step to the next).
HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

class HypreBiCGSTAB final : public LinearSolver {
 public:
  HypreBiCGSTAB(double tolerance, int max_iterations, int reuse)
      : tolerance_(tolerance), max_iterations_(max_iterations), max_reuse_(reuse) {
    ensure_mpi();
  }
  ~HypreBiCGSTAB() override { release(); }

  SolveReport solve(const SparseMatrix& A, const Vector& b, Vector& x) override {
    const int n = static_cast<int>(A.rows());
    if (b.norm() == 0.0) {
      x.setZero();
      return {true, 0, 0.0};
    }
    if (n != size_) {
      release();
      b_ = std::make_unique<HypreVector>(n);
      x_ = std::make_unique<HypreVector>(n);
    }
    size_ = n;
    matrix_ = std::make_shared<HypreMatrix>(A);
    if (!hierarchy_matrix_ || steps_on_hierarchy_ >= max_reuse_) refresh(b, x);
    guess_ = x;
    SolveReport report = run(b, x);
    // A hierarchy that has aged (more iterations than right after its setup, or no convergence: BiCGSTAB
    // can break down with a stale preconditioner) is rebuilt on this step's matrix and the solve repeated
    // from the same initial guess.
    if (steps_on_hierarchy_ > 0 && (!report.converged || report.iterations > fresh_iterations_ + 2)) {
      x = guess_;
      refresh(b, x);
      report = run(b, x);
    }
    if (steps_on_hierarchy_ == 0) fresh_iterations_ = report.iterations;
    ++steps_on_hierarchy_;
    return report;
  }

 private:

  // Build a new BoomerAMG hierarchy on this step's matrix (hypre keeps a pointer to its fine level, so the
  // matrix is kept alive with the hierarchy).
  void refresh(const Vector& b, Vector& x) {
    release();
    hierarchy_matrix_ = matrix_;
    HYPRE_BoomerAMGCreate(&amg_);
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10);  // HMIS
    HYPRE_BoomerAMGSetInterpType(amg_, 6);    // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.25);
    HYPRE_BoomerAMGSetRelaxType(amg_, 6);  // hybrid symmetric Gauss-Seidel
    HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    b_->set(b);
    x_->set(x);
    HYPRE_BoomerAMGSetup(amg_, hierarchy_matrix_->parcsr(), b_->par(), x_->par());
    HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_WORLD, &krylov_);
    HYPRE_ParCSRBiCGSTABSetTol(krylov_, tolerance_);
    HYPRE_ParCSRBiCGSTABSetMaxIter(krylov_, max_iterations_);
    HYPRE_ParCSRBiCGSTABSetPrecond(krylov_, HYPRE_BoomerAMGSolve, keep_hierarchy, amg_);
    steps_on_hierarchy_ = 0;
  }

  SolveReport run(const Vector& b, Vector& x) {
    b_->set(b);
    x_->set(x);
    HYPRE_ParCSRBiCGSTABSetup(krylov_, matrix_->parcsr(), b_->par(), x_->par());
    const HYPRE_Int status = HYPRE_ParCSRBiCGSTABSolve(krylov_, matrix_->parcsr(), b_->par(), x_->par());
    HYPRE_Int iterations = 0;
    double residual = 0.0;
    HYPRE_ParCSRBiCGSTABGetNumIterations(krylov_, &iterations);
    HYPRE_ParCSRBiCGSTABGetFinalRelativeResidualNorm(krylov_, &residual);
    x_->get(x);
    HYPRE_ClearAllErrors();
    return {status == 0 && residual <= tolerance_ && x.allFinite(), static_cast<int>(iterations), residual};
  }

  void release() {
    if (mpi_finalised()) return;
    if (krylov_) HYPRE_ParCSRBiCGSTABDestroy(krylov_);
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    krylov_ = nullptr;
    amg_ = nullptr;
    hierarchy_matrix_.reset();
  }

  double tolerance_;
  int max_iterations_;
  int max_reuse_;  // steps on one AMG hierarchy at the most
  int size_ = 0;
  int steps_on_hierarchy_ = 0, fresh_iterations_ = 0;
  HYPRE_Solver amg_ = nullptr, krylov_ = nullptr;
  std::shared_ptr<HypreMatrix> hierarchy_matrix_, matrix_;
  std::unique_ptr<HypreVector> b_, x_;  // right-hand side and solution, reused while the size stays
  Vector guess_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_hypre_solver(double tolerance, int max_iterations, int amg_reuse) {
  return std::make_unique<HypreBiCGSTAB>(tolerance, max_iterations, amg_reuse);
}

}  // namespace isph

#else

#include "isph/core/errors.hpp"

namespace isph {
std::unique_ptr<LinearSolver> make_hypre_solver(double, int, int) {
  throw InputError("numerics.ppe_solver = \"bicgstab-amg\": this isph was built without hypre (libhypre-dev)");
}
}  // namespace isph

#endif
