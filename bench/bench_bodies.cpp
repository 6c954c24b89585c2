// The body phases of a step at 1, 10, 100 and 1,000 bodies in a 250k-particle box (issue "Many bodies in
// contact"), and at 1, 10 and 100 spheres in a 262k-particle cube (issue "Bodies in three dimensions"): the
// rigid projection, the contact (pair search, sub-stepped dynamics, the impulse given to the particles), the
// overlap check and the body update, beside the whole step they are part of. The bodies (disks, spheres of
// diameter 1) sit 1.5 dx apart on a square (cubic) lattice, so that every neighbouring pair is within the
// contact's range. The 3D benchmarks are named with a "3d" suffix.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "cached_start.hpp"

namespace {

constexpr double bench_dt = 0.02;
constexpr int resolution = 8;  // d/dx

// The scene of each dimension: the box, and where body k sits on the lattice.
template <int D>
struct Scene;
template <>
struct Scene<2> {  // a 62.5 x 62.5 box holds 250,000 particles; 32 disks a row
  static isph::Domain<2> box() { return {62.5, 62.5}; }
  static isph::Vec<2> site(int k) { return {double(k % 32), double(k / 32)}; }
};
template <>
struct Scene<3> {  // an 8^3 cube holds 262,144 particles; 5 x 5 spheres a layer, 4 layers for 100
  static isph::Domain<3> box() { return {8.0, 8.0, 8.0}; }
  static isph::Vec<3> site(int k) { return {double(k % 5), double(k / 5 % 5), double(k / 25)}; }
};

// The start of each body count's scene: one step after release.
template <int D>
const Start<D>& scene(int bodies) {
  return cached_start(bodies, 1, [bodies] {
    isph::Model<D> c;
    c.name = "bench_bodies";
    c.domain = Scene<D>::box();
    c.numerics.resolution = resolution;
    c.numerics.layout = isph::Layout::lattice;
    c.output.snapshot_interval = 0.0;
    c.output.plots = false;
    const double spacing = 1.0 + 1.5 / resolution;
    for (int k = 0; k < bodies; ++k) {
      isph::BodySpec<D> body;
      body.center = isph::filled<D>(1.5) + spacing * Scene<D>::site(k);
      body.density_ratio = 2.0;
      c.bodies.push_back(body);
    }
    return c;
  });
}

// A simulation of the scene in the middle of a step, where the body phases run: neighbours, phases and the
// predictor (with its projection and contact) done.
template <int D>
std::unique_ptr<isph::Simulation<D>> mid_step(const benchmark::State& state) {
  const Start<D>& s = scene<D>(static_cast<int>(state.range(0)));
  auto sim = std::make_unique<isph::Simulation<D>>(s.model, s.state);
  sim->find_neighbours();
  sim->update_phases();
  sim->predict(bench_dt);
  return sim;
}

template <int D>
void count(benchmark::State& state, const isph::Simulation<D>& sim) {
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sim.particles().size()));
  state.counters["particles"] = static_cast<double>(sim.particles().size());
  std::int64_t solid = 0;
  for (const auto& b : sim.bodies()) solid += static_cast<std::int64_t>(b.members.size());
  state.counters["solid_particles"] = static_cast<double>(solid);
}

// Each call below starts from the same inputs (the state before the step and the predictor's motions), so
// that repeating it times the same work.
template <int D>
void BM_RigidProjection(benchmark::State& state) {  // Eq. (9)-(11) for every body
  const auto sim = mid_step<D>(state);
  for (auto _ : state) sim->project_bodies_at_u_star(sim->time() + bench_dt);
  count(state, *sim);
}

template <int D>
void BM_Contact(benchmark::State& state) {  // pair search, sub-stepped contact, impulse to the particles
  const auto sim = mid_step<D>(state);
  for (auto _ : state) sim->apply_contact(bench_dt);
  count(state, *sim);
}

template <int D>
void BM_OverlapCheck(benchmark::State& state) {
  const auto sim = mid_step<D>(state);
  for (auto _ : state) benchmark::DoNotOptimize(sim->closest_approach());
  count(state, *sim);
}

// A body update moves the bodies on from where the last one left them (by the step and the contact's
// displacement), so the bodies are put back, untimed, before each.
template <int D>
void BM_BodyUpdate(benchmark::State& state) {  // Eq. (17) for the bodies, their particles placed rigidly
  const auto sim = mid_step<D>(state);
  std::vector<isph::BodyState<D>> start;
  for (const auto& b : sim->bodies()) start.push_back(b.state);
  for (auto _ : state) {
    state.PauseTiming();
    for (std::size_t b = 0; b < start.size(); ++b) sim->bodies()[b].state = start[b];
    state.ResumeTiming();
    sim->move_bodies(1e-9);  // a vanishing step
  }
  count(state, *sim);
}

template <int D>
void BM_WholeStep(benchmark::State& state) {  // everything, for the share of the body phases
  const Start<D>& s = scene<D>(static_cast<int>(state.range(0)));
  isph::Simulation<D> sim(s.model, s.state);
  for (auto _ : state) sim.advance();
  count(state, sim);
}

// Each phase at 1, 10, 100 and 1,000 disks, and at 1, 10 and 100 spheres (named with "3d").
template <int D>
void body_counts(benchmark::internal::Benchmark* b) {
  for (int n : {1, 10, 100, 1000})
    if (D == 2 || n <= 100) b->Arg(n);
  b->ArgName("bodies")->Unit(benchmark::kMillisecond)->UseRealTime();
}

template <int D>
void register_phases() {
  const std::string suffix = D == 2 ? "" : "3d";
  benchmark::RegisterBenchmark(("BM_RigidProjection" + suffix).c_str(), BM_RigidProjection<D>)->Apply(body_counts<D>);
  benchmark::RegisterBenchmark(("BM_Contact" + suffix).c_str(), BM_Contact<D>)->Apply(body_counts<D>);
  benchmark::RegisterBenchmark(("BM_OverlapCheck" + suffix).c_str(), BM_OverlapCheck<D>)->Apply(body_counts<D>);
  benchmark::RegisterBenchmark(("BM_BodyUpdate" + suffix).c_str(), BM_BodyUpdate<D>)->Apply(body_counts<D>);
  benchmark::RegisterBenchmark(("BM_WholeStep" + suffix).c_str(), BM_WholeStep<D>)
      ->Apply(body_counts<D>)
      ->Iterations(2);
}

}  // namespace

int main(int argc, char** argv) {
  register_phases<2>();
  register_phases<3>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
