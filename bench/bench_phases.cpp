// Micro-benchmarks of each phase of a time step, on the paper's box at four resolutions
// (d/dx = 9, 18, 36, 72: about 16k, 62k, 250k and 1M particles), on a state two steps after release.
#include <benchmark/benchmark.h>

#include <memory>

#include "cached_start.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/stepping/simulation.hpp"

namespace {

using Simulation = isph::Simulation<2>;

constexpr double bench_dt = 0.05;

// The scenes: the paper's C100 (explicit), and C100A (WAM with the implicit viscous step) with each
// preconditioner of that step.
enum class Scene { c100, c100a_stiff_block, c100a_jacobi, c100a_amg };

// The start of each resolution and scene: two steps after release.
const Start<2>& start(int resolution, Scene kind) {
  return cached_start(std::pair{resolution, kind}, 2, [resolution, kind] {
    isph::Model<2> c;
    c.name = "bench";
    c.bodies.push_back(isph::BodySpec<2>{});
    if (kind != Scene::c100) {
      c.numerics.viscosity_blending = c.numerics.density_blending = isph::Blending::arithmetic;
      c.numerics.viscous_step = isph::ViscousStep::backward_euler;
      c.numerics.viscous_preconditioner = kind == Scene::c100a_jacobi ? isph::ViscousPreconditioner::jacobi
                                          : kind == Scene::c100a_amg
                                              ? isph::ViscousPreconditioner::amg
                                              : isph::ViscousPreconditioner::stiff_block;
    }
    c.numerics.resolution = resolution;
    c.output.snapshot_interval = 0.0;
    c.output.plots = false;
    return c;
  });
}

// A simulation of the scene at the benchmark's resolution in the middle of its third step, with every
// phase's inputs in place: neighbours, phases, the predictor and the pressure system.
std::unique_ptr<Simulation> scene(const benchmark::State& state, Scene kind = Scene::c100) {
  const Start<2>& s = start(static_cast<int>(state.range(0)), kind);
  auto sim = std::make_unique<Simulation>(s.model, s.state);
  sim->find_neighbours();
  sim->update_phases();
  sim->predict(bench_dt);
  double divergence = 0.0;
  sim->assemble_pressure(bench_dt, divergence);
  return sim;
}

void count(benchmark::State& state, const Simulation& sim) {
  const auto n = static_cast<std::int64_t>(sim.particles().size());
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["particles"] = static_cast<double>(n);
}

void BM_NeighbourBuild(benchmark::State& state) {
  const auto sim = scene(state);
  for (auto _ : state) sim->find_neighbours();
  count(state, *sim);
  state.counters["pairs_per_particle"] =
      static_cast<double>(sim->neighbour_pairs()) / sim->particles().size();
}

void BM_DensityColourCorrection(benchmark::State& state) {  // psi, Eq. (6)-(8), corrective tensor
  const auto sim = scene(state);
  for (auto _ : state) sim->update_phases();
  count(state, *sim);
}

// One predictor of the third step. The implicit one starts its solve from the last step's div tau, which a
// predictor overwrites with its own: that is put back, untimed, before each call, so that every call solves
// what the third step solves (else all but the first would start from the answer).
isph::ViscousSolveReport time_predictor(benchmark::State& state, Scene kind) {
  const auto sim = scene(state, kind);
  const auto& last_step = start(static_cast<int>(state.range(0)), kind).state.particles.div_tau;
  isph::ViscousSolveReport report;
  for (auto _ : state) {
    state.PauseTiming();
    sim->particles().div_tau = last_step;
    state.ResumeTiming();
    report = sim->predict(bench_dt);
  }
  count(state, *sim);
  return report;
}

void BM_ViscousPredictor(benchmark::State& state) {  // Eq. (13) with the nested viscous term
  time_predictor(state, Scene::c100);
}

// The predictor of C100A: the implicit viscous solve (its preconditioner set up anew) and the rigid
// projection; against BM_ViscousPredictor, the explicit step's.
void BM_ImplicitViscousPredictor(benchmark::State& state, Scene kind) {
  const isph::ViscousSolveReport report = time_predictor(state, kind);
  state.counters["iterations"] = report.iterations;
  if (!report.converged) state.SkipWithError("the viscous solve did not converge");
}

void BM_PressureAssembly(benchmark::State& state) {  // div u*, Eq. (15) in CSR
  const auto sim = scene(state);
  double divergence = 0.0;
  for (auto _ : state) sim->assemble_pressure(bench_dt, divergence);
  count(state, *sim);
}

void BM_PressureCorrection(benchmark::State& state) {  // Eq. (16) and the rigid projection
  const auto sim = scene(state);
  for (auto _ : state) sim->correct(bench_dt);
  count(state, *sim);
}

// The PPE solve from a zero initial guess (a cold start: the run itself warm-starts).
void BM_PressureSolve(benchmark::State& state, isph::LinearSolverKind kind) {
  const auto sim = scene(state);
  const auto& A = sim->pressure_system().matrix();
  const auto& b = sim->pressure_source();
  auto solver = isph::make_linear_solver(kind, 1e-8, 5000);
  isph::SolveReport report;
  for (auto _ : state) {
    isph::Vector x = isph::Vector::Zero(b.size());
    report = solver->solve(A, b, x);
  }
  count(state, *sim);
  state.counters["iterations"] = report.iterations;
  state.counters["residual"] = report.residual;
  state.counters["nonzeros_per_row"] = static_cast<double>(A.non_zeros()) / A.rows();
  if (!report.converged) state.SkipWithError("the solve did not converge");
}

void resolutions(benchmark::internal::Benchmark* b) {
  for (int r : {9, 18, 36, 72}) b->Arg(r);
  b->ArgName("d_over_dx")->Unit(benchmark::kMillisecond)->UseRealTime();
}
void resolutions_to_250k(benchmark::internal::Benchmark* b) {  // the Eigen solvers take minutes at 1M
  for (int r : {9, 18, 36}) b->Arg(r);
  b->ArgName("d_over_dx")->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_NeighbourBuild)->Apply(resolutions);
BENCHMARK(BM_DensityColourCorrection)->Apply(resolutions);
BENCHMARK(BM_ViscousPredictor)->Apply(resolutions);
BENCHMARK_CAPTURE(BM_ImplicitViscousPredictor, stiff_block, Scene::c100a_stiff_block)->Apply(resolutions);
BENCHMARK_CAPTURE(BM_ImplicitViscousPredictor, jacobi, Scene::c100a_jacobi)->Apply(resolutions_to_250k);
BENCHMARK_CAPTURE(BM_ImplicitViscousPredictor, amg, Scene::c100a_amg)->Apply(resolutions_to_250k);
BENCHMARK(BM_PressureAssembly)->Apply(resolutions);
BENCHMARK(BM_PressureCorrection)->Apply(resolutions);
BENCHMARK_CAPTURE(BM_PressureSolve, amg, isph::LinearSolverKind::bicgstab_amg)->Apply(resolutions);
BENCHMARK_CAPTURE(BM_PressureSolve, ilut, isph::LinearSolverKind::bicgstab_ilut)->Apply(resolutions_to_250k);
BENCHMARK_CAPTURE(BM_PressureSolve, jacobi, isph::LinearSolverKind::bicgstab_jacobi)
    ->Apply(resolutions_to_250k);

}  // namespace

BENCHMARK_MAIN();
