// hypre's BoomerAMG as preconditioner of BiCGSTAB, behind the LinearSolver interface (notes §8). The
// matrix is the assembled PPE's own compressed rows: hypre works on them without a copy.
#include "isph/pressure/hypre_solver.hpp"

#ifdef ISPH_HAVE_HYPRE
#include "isph/pressure/hypre_amg.hpp"
#endif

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

// A hypre ParCSR matrix of n rows on this process (all of it is the "diagonal" block) that works on the
// PPE's compressed rows in place: the block points at their columns and values, which it does not own,
// and keeps its own copy of the row starts only (hypre frees that array itself).
class HypreMatrix {
 public:
  explicit HypreMatrix(int n) {
    static_assert(sizeof(HYPRE_Int) == sizeof(std::int32_t), "hypre built with 32-bit local indices");
    HYPRE_BigInt starts[2] = {0, n};
    par_ = hypre_ParCSRMatrixCreate(MPI_COMM_WORLD, n, n, starts, starts, 0, 0, 0);
    hypre_ParCSRMatrixInitialize(par_);
    hypre_CSRMatrixSetDataOwner(hypre_ParCSRMatrixDiag(par_), 0);
  }
  ~HypreMatrix() {
    if (mpi_finalised()) return;
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(par_);
    hypre_CSRMatrixJ(diag) = nullptr;
    hypre_CSRMatrixData(diag) = nullptr;
    hypre_ParCSRMatrixDestroy(par_);
  }
  HypreMatrix(const HypreMatrix&) = delete;
  HypreMatrix& operator=(const HypreMatrix&) = delete;

  // Point the matrix at A, which must stay unchanged and alive while hypre uses it.
  void view(const CsrMatrix& A) {
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(par_);
    std::copy(A.row_start.begin(), A.row_start.end(), hypre_CSRMatrixI(diag));
    hypre_CSRMatrixJ(diag) = const_cast<HYPRE_Int*>(A.column.data());
    hypre_CSRMatrixData(diag) = const_cast<double*>(A.value.data());
    hypre_CSRMatrixNumNonzeros(diag) = A.non_zeros();
    hypre_ParCSRMatrixSetNumNonzeros(par_);
  }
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

}  // namespace

HYPRE_Solver make_amg_preconditioner() {
  HYPRE_Solver amg = nullptr;
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);  // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);    // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  HYPRE_BoomerAMGSetRelaxType(amg, 6);  // hybrid symmetric Gauss-Seidel
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  return amg;
}

namespace {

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

  SolveReport solve(const CsrMatrix& A, const Vector& b, Vector& x) override {
    const int n = A.rows();
    if (b.norm() == 0.0) {
      x.setZero();
      return {true, 0, 0.0};
    }
    if (n != size_) {
      release();
      matrix_ = std::make_unique<HypreMatrix>(n);
      b_ = std::make_unique<HypreVector>(n);
      x_ = std::make_unique<HypreVector>(n);
    }
    size_ = n;
    matrix_->view(A);
    if (!amg_ || steps_on_hierarchy_ >= max_reuse_) refresh(b, x);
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

  // Build a new BoomerAMG hierarchy on this step's matrix. Its coarse levels are kept; every solve puts
  // the matrix it is given in as the fine level (hypre_BoomerAMGSolve sets A_array[0] = A), so nothing of
  // the matrix of the set-up step is used later.
  void refresh(const Vector& b, Vector& x) {
    release();
    amg_ = make_amg_preconditioner();
    b_->set(b);
    x_->set(x);
    HYPRE_BoomerAMGSetup(amg_, matrix_->parcsr(), b_->par(), x_->par());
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
  }

  double tolerance_;
  int max_iterations_;
  int max_reuse_;  // steps on one AMG hierarchy at the most
  int size_ = 0;
  int steps_on_hierarchy_ = 0, fresh_iterations_ = 0;
  HYPRE_Solver amg_ = nullptr, krylov_ = nullptr;
  std::unique_ptr<HypreMatrix> matrix_;  // a view of the PPE's matrix, reused while the size stays
  std::unique_ptr<HypreVector> b_, x_;   // right-hand side and solution, likewise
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
