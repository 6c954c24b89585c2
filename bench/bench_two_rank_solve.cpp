// hypre's own BiCGSTAB + BoomerAMG (isph's set-up) on the paper box's PPE matrix, on as many MPI ranks
// as it is started with: `mpirun -np 1` against `mpirun -np 2` measures what a second core would give the
// pressure solve. Every rank builds the same scene (two steps after release, as bench_phases does) and
// takes its block of rows into isph's HypreSystem, as a run does; rank 0 prints one line per resolution.
//   usage: mpirun -np R isph_two_rank_solve [d/dx ...]     (default 18; run with OMP_NUM_THREADS=1)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "isph/model/model.hpp"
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
std::unique_ptr<isph::Simulation<2>> scene(int resolution) {
  isph::Model<2> c;
  c.name = "bench";
  c.bodies.push_back(isph::BodySpec<2>{});
  c.numerics.resolution = resolution;
  c.numerics.ppe_solver = isph::LinearSolverKind::bicgstab_jacobi;
  c.output.snapshot_interval = 0.0;
  c.output.plots = false;
  auto sim = std::make_unique<isph::Simulation<2>>(c);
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
  const int n = A.rows(), first = static_cast<int>(std::int64_t{n} * rank / ranks),
            count = static_cast<int>(std::int64_t{n} * (rank + 1) / ranks) - first;

  // What handing rank 1 its rows would cost in a run: rank 0 sends them (columns and values).
  Timing t;
  if (ranks > 1) {
    const int from = A.row_start[n / ranks], entries = A.non_zeros() - from;
    std::vector<int> columns(static_cast<std::size_t>(entries));
    std::vector<double> values(static_cast<std::size_t>(entries));
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    if (rank == 0) {
      MPI_Send(A.column.data() + from, entries, MPI_INT, 1, 0, MPI_COMM_WORLD);
      MPI_Send(A.value.data() + from, entries, MPI_DOUBLE, 1, 1, MPI_COMM_WORLD);
    } else if (rank == 1) {
      MPI_Recv(columns.data(), entries, MPI_INT, 0, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      MPI_Recv(values.data(), entries, MPI_DOUBLE, 0, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    t.transfer = MPI_Wtime() - start;
  }

  // This rank's rows in isph's own HypreSystem, as a run hands them over: its own block (columns of its
  // rows, counted from its first) and its halo block (the other columns, kept global beside).
  isph::CsrMatrix own, halo;
  std::vector<std::int32_t> halo_global;
  own.row_start.assign(1, 0);
  halo.row_start.assign(1, 0);
  for (int i = first; i < first + count; ++i) {
    for (std::int32_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k) {
      const std::int32_t c = A.column[k];
      const bool mine = c >= first && c < first + count;
      (mine ? own : halo).column.push_back(mine ? c - first : count);
      (mine ? own : halo).value.push_back(A.value[k]);
      if (!mine) halo_global.push_back(c);
    }
    own.row_start.push_back(static_cast<std::int32_t>(own.column.size()));
    halo.row_start.push_back(static_cast<std::int32_t>(halo.column.size()));
  }
  isph::HypreSystem system(MPI_COMM_WORLD, n, first, count);
  system.set_rows(own, halo, halo_global.data());
  std::copy_n(source.data() + first, count, system.b());

  std::vector<double> setups, solves;
  for (int r = 0; r < repetitions; ++r) {
    std::fill_n(system.x(), count, 0.0);
    MPI_Barrier(MPI_COMM_WORLD);
    double start = MPI_Wtime();
    system.rebuild_hierarchy(tolerance, 1000, isph::AmgSmoother::l1_gauss_seidel);
    MPI_Barrier(MPI_COMM_WORLD);
    setups.push_back(MPI_Wtime() - start);
    start = MPI_Wtime();
    const isph::SolveReport report = system.solve(tolerance);
    MPI_Barrier(MPI_COMM_WORLD);
    solves.push_back(MPI_Wtime() - start);
    t.iterations = report.iterations;
    t.residual = report.residual;
  }
  t.setup = median(setups);
  t.solve = median(solves);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  isph::ensure_mpi();  // MPI and hypre, finalised at exit
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::vector<int> resolutions;
  for (int a = 1; a < argc; ++a) resolutions.push_back(std::atoi(argv[a]));
  if (resolutions.empty()) resolutions.push_back(18);
  if (rank == 0)
    std::printf("ranks,d_over_dx,amg_setup_ms,bicgstab_ms,iterations,residual,rows_to_rank1_ms\n");
  for (int resolution : resolutions) {
    const Timing t = measure(resolution, rank, ranks);
    if (rank == 0)
      std::printf("%d,%d,%.2f,%.2f,%d,%.3g,%.2f\n", ranks, resolution, 1e3 * t.setup, 1e3 * t.solve,
                  t.iterations, t.residual, 1e3 * t.transfer);
  }
  return 0;
}
