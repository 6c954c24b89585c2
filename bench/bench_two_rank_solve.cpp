// hypre's own BiCGSTAB + BoomerAMG (isph's set-up) on the paper box's PPE matrix, on as many MPI ranks
// as it is started with: `mpirun -np 1` against `mpirun -np 2` measures what a second core would give the
// pressure solve. Every rank builds the same scene (two steps after release, as bench_phases does) and
// takes its block of rows; rank 0 prints one line per resolution.
//   usage: mpirun -np R isph_two_rank_solve [d/dx ...]     (default 18; run with OMP_NUM_THREADS=1)
#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "isph/cases/case.hpp"
#include "isph/pressure/hypre_system.hpp"
#include "isph/stepping/simulation.hpp"

namespace {

constexpr double tolerance = 1e-8;
constexpr int repetitions = 5;

struct Timing {
  double setup = 0.0, solve = 0.0, transfer = 0.0;
  int iterations = 0;
  double residual = 0.0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The PPE of the paper box at this resolution; the scene steps with Eigen's solver, so that hypre is
// used here only, on all ranks.
std::unique_ptr<isph::Simulation> scene(int resolution) {
  isph::Case c;
  c.name = "bench";
  c.bodies.push_back(isph::BodyConfig{});
  c.numerics.resolution = resolution;
  c.numerics.ppe_solver = isph::LinearSolverKind::bicgstab_jacobi;
  c.output.snapshot_interval = 0.0;
  c.output.plots = false;
  auto sim = std::make_unique<isph::Simulation>(c);
  for (int s = 0; s < 2; ++s) sim->advance();
  sim->find_neighbours();
  sim->update_phases();
  sim->predict(0.05);
  double divergence = 0.0;
  sim->assemble_pressure(0.05, divergence);
  return sim;
}

Timing measure(int resolution, int rank, int ranks) {
  const auto sim = scene(resolution);
  const isph::CsrMatrix& A = sim->pressure_system().matrix();
  const auto& source = sim->pressure_source();
  const int n = A.rows(), lo = static_cast<int>(std::int64_t{n} * rank / ranks),
            hi = static_cast<int>(std::int64_t{n} * (rank + 1) / ranks) - 1;

  // What handing rank 1 its rows would cost in a run: rank 0 sends them (columns and values).
  Timing t;
  if (ranks > 1) {
    const int first = A.row_start[n / ranks], count = A.non_zeros() - first;
    std::vector<int> columns(static_cast<std::size_t>(count));
    std::vector<double> values(static_cast<std::size_t>(count));
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    if (rank == 0) {
      MPI_Send(A.column.data() + first, count, MPI_INT, 1, 0, MPI_COMM_WORLD);
      MPI_Send(A.value.data() + first, count, MPI_DOUBLE, 1, 1, MPI_COMM_WORLD);
    } else if (rank == 1) {
      MPI_Recv(columns.data(), count, MPI_INT, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Recv(values.data(), count, MPI_DOUBLE, 0, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    t.transfer = MPI_Wtime() - start;
  }

  HYPRE_IJMatrix ij;
  HYPRE_IJMatrixCreate(MPI_COMM_WORLD, lo, hi, lo, hi, &ij);
  HYPRE_IJMatrixSetObjectType(ij, HYPRE_PARCSR);
  HYPRE_IJMatrixInitialize(ij);
  for (int i = lo; i <= hi; ++i) {
    int row = i, entries = A.row_start[i + 1] - A.row_start[i];
    HYPRE_IJMatrixSetValues(ij, 1, &entries, &row, A.column.data() + A.row_start[i], A.value.data() + A.row_start[i]);
  }
  HYPRE_IJMatrixAssemble(ij);
  HYPRE_ParCSRMatrix parcsr;
  HYPRE_IJMatrixGetObject(ij, reinterpret_cast<void**>(&parcsr));

  std::vector<int> rows(static_cast<std::size_t>(hi - lo + 1));
  for (int i = lo; i <= hi; ++i) rows[static_cast<std::size_t>(i - lo)] = i;
  std::vector<double> zero(rows.size(), 0.0);
  HYPRE_IJVector b, x;
  for (HYPRE_IJVector* v : {&b, &x}) {
    HYPRE_IJVectorCreate(MPI_COMM_WORLD, lo, hi, v);
    HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(*v);
  }
  HYPRE_IJVectorSetValues(b, static_cast<int>(rows.size()), rows.data(), source.data() + lo);
  HYPRE_IJVectorAssemble(b);
  HYPRE_ParVector par_b, par_x;
  HYPRE_IJVectorGetObject(b, reinterpret_cast<void**>(&par_b));

  std::vector<double> setups, solves;
  for (int r = 0; r < repetitions; ++r) {
    HYPRE_IJVectorSetValues(x, static_cast<int>(rows.size()), rows.data(), zero.data());
    HYPRE_IJVectorAssemble(x);
    HYPRE_IJVectorGetObject(x, reinterpret_cast<void**>(&par_x));
    HYPRE_Solver amg = isph::make_amg_preconditioner(), krylov;
    HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_WORLD, &krylov);
    HYPRE_ParCSRBiCGSTABSetTol(krylov, tolerance);
    HYPRE_ParCSRBiCGSTABSetMaxIter(krylov, 1000);
    HYPRE_ParCSRBiCGSTABSetPrecond(krylov, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, amg);
    MPI_Barrier(MPI_COMM_WORLD);
    double start = MPI_Wtime();
    HYPRE_ParCSRBiCGSTABSetup(krylov, parcsr, par_b, par_x);
    MPI_Barrier(MPI_COMM_WORLD);
    setups.push_back(MPI_Wtime() - start);
    start = MPI_Wtime();
    HYPRE_ParCSRBiCGSTABSolve(krylov, parcsr, par_b, par_x);
    MPI_Barrier(MPI_COMM_WORLD);
    solves.push_back(MPI_Wtime() - start);
    HYPRE_ParCSRBiCGSTABGetNumIterations(krylov, &t.iterations);
    HYPRE_ParCSRBiCGSTABGetFinalRelativeResidualNorm(krylov, &t.residual);
    HYPRE_ParCSRBiCGSTABDestroy(krylov);
    HYPRE_BoomerAMGDestroy(amg);
  }
  t.setup = median(setups);
  t.solve = median(solves);
  HYPRE_IJVectorDestroy(b);
  HYPRE_IJVectorDestroy(x);
  HYPRE_IJMatrixDestroy(ij);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  HYPRE_Init();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::vector<int> resolutions;
  for (int a = 1; a < argc; ++a) resolutions.push_back(std::atoi(argv[a]));
  if (resolutions.empty()) resolutions.push_back(18);
  if (rank == 0) std::printf("ranks,d_over_dx,amg_setup_ms,bicgstab_ms,iterations,residual,rows_to_rank1_ms\n");
  for (int resolution : resolutions) {
    const Timing t = measure(resolution, rank, ranks);
    if (rank == 0)
      std::printf("%d,%d,%.2f,%.2f,%d,%.3g,%.2f\n", ranks, resolution, 1e3 * t.setup, 1e3 * t.solve, t.iterations,
                  t.residual, 1e3 * t.transfer);
  }
  HYPRE_Finalize();
  MPI_Finalize();
  return 0;
}
