// hypre's BoomerAMG as preconditioner of BiCGSTAB, behind the LinearSolver interface (notes §8). The
// matrix is handed to hypre row by row straight from the compressed rows of the assembled PPE.
#include "isph/pressure/hypre_solver.hpp"

#ifdef ISPH_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <numeric>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace isph {

namespace {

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
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
      });
    }
    HYPRE_Init();
    return true;
  }();
  (void)ready;
}

class HypreBiCGSTAB final : public LinearSolver {
 public:
  HypreBiCGSTAB(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {
    ensure_mpi();
  }

  SolveReport solve(const SparseMatrix& A, const Vector& b, Vector& x) override {
    const int n = static_cast<int>(A.rows());
    if (b.norm() == 0.0) {
      x.setZero();
      return {true, 0, 0.0};
    }
    rows_.resize(n);
    std::iota(rows_.begin(), rows_.end(), 0);
    counts_.resize(n);
    for (int i = 0; i < n; ++i) counts_[i] = A.outerIndexPtr()[i + 1] - A.outerIndexPtr()[i];

    HYPRE_IJMatrix ij;
    HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, n - 1, 0, n - 1, &ij);
    HYPRE_IJMatrixSetObjectType(ij, HYPRE_PARCSR);
    HYPRE_IJMatrixSetRowSizes(ij, counts_.data());
    HYPRE_IJMatrixInitialize(ij);
    HYPRE_IJMatrixSetValues(ij, n, counts_.data(), rows_.data(), A.innerIndexPtr(), A.valuePtr());
    HYPRE_IJMatrixAssemble(ij);
    HYPRE_ParCSRMatrix parcsr;
    HYPRE_IJMatrixGetObject(ij, reinterpret_cast<void**>(&parcsr));

    HYPRE_IJVector ib = make_vector(n, b.data()), ix = make_vector(n, x.data());
    HYPRE_ParVector pb, px;
    HYPRE_IJVectorGetObject(ib, reinterpret_cast<void**>(&pb));
    HYPRE_IJVectorGetObject(ix, reinterpret_cast<void**>(&px));

    HYPRE_Solver amg, krylov;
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
    HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_WORLD, &krylov);
    HYPRE_ParCSRBiCGSTABSetTol(krylov, tolerance_);
    HYPRE_ParCSRBiCGSTABSetMaxIter(krylov, max_iterations_);
    HYPRE_ParCSRBiCGSTABSetPrecond(krylov, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, amg);
    HYPRE_ParCSRBiCGSTABSetup(krylov, parcsr, pb, px);
    const HYPRE_Int status = HYPRE_ParCSRBiCGSTABSolve(krylov, parcsr, pb, px);
    HYPRE_Int iterations = 0;
    double residual = 0.0;
    HYPRE_ParCSRBiCGSTABGetNumIterations(krylov, &iterations);
    HYPRE_ParCSRBiCGSTABGetFinalRelativeResidualNorm(krylov, &residual);
    HYPRE_IJVectorGetValues(ix, n, rows_.data(), x.data());

    HYPRE_ParCSRBiCGSTABDestroy(krylov);
    HYPRE_BoomerAMGDestroy(amg);
    HYPRE_IJVectorDestroy(ib);
    HYPRE_IJVectorDestroy(ix);
    HYPRE_IJMatrixDestroy(ij);
    HYPRE_ClearAllErrors();
    const bool converged = status == 0 && residual <= tolerance_ && x.allFinite();
    return {converged, static_cast<int>(iterations), residual};
  }

 private:
  HYPRE_IJVector make_vector(int n, const double* values) {
    HYPRE_IJVector v;
    HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n - 1, &v);
    HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(v);
    HYPRE_IJVectorSetValues(v, n, rows_.data(), values);
    HYPRE_IJVectorAssemble(v);
    return v;
  }

  double tolerance_;
  int max_iterations_;
  std::vector<HYPRE_BigInt> rows_;
  std::vector<HYPRE_Int> counts_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_hypre_solver(double tolerance, int max_iterations) {
  return std::make_unique<HypreBiCGSTAB>(tolerance, max_iterations);
}

}  // namespace isph

#else

#include "isph/core/errors.hpp"

namespace isph {
std::unique_ptr<LinearSolver> make_hypre_solver(double, int) {
  throw InputError("numerics.ppe_solver = \"bicgstab-amg\": this isph was built without hypre (libhypre-dev)");
}
}  // namespace isph

#endif
