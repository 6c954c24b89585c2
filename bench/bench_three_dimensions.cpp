// The whole step in 3D (issue "Three dimensions, one code"): the ABC (Beltrami) flow of
// tests/runs/test_three_dimensions.cpp in a triply periodic unit cube on an n^3 lattice, one step taken to
// warm the solver, then STEPS steps timed. Prints one CSV row: particles, pairs per particle, seconds per
// step, particle-steps per second, each phase's seconds per step, and the process's peak resident memory per
// particle (getrusage; run one size per process, as tools/bench.py does, so that the peak is this size's).
//   usage: isph_bench_3d N [STEPS]   (default STEPS = 3)
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "isph/stepping/simulation.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} N [STEPS]\n", argv[0]);
    return 2;
  }
  const int n = std::atoi(argv[1]);
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  isph::Model<3> m;
  m.domain = isph::Domain<3>(1.0, 1.0, 1.0);
  for (auto& side : m.domain.sides) side.kind = isph::SideKind::periodic;
  m.forcing.gravity = {0.0, 0.0, 0.0};
  m.fluid.reynolds = 100.0;
  m.initial.velocity = {"sin(2*_pi*z) + cos(2*_pi*y)", "sin(2*_pi*x) + cos(2*_pi*z)",
                        "sin(2*_pi*y) + cos(2*_pi*x)"};
  m.numerics.layout = isph::Layout::lattice;
  m.numerics.resolution = n;
  m.output.checkpoints = false;  // as a run that writes none: the solver keeps no copy of its set-up's matrix
  isph::Simulation<3> sim(std::move(m));
  sim.advance();
  const isph::PhaseTimes before = sim.times();
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) sim.advance();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / steps;
  const isph::PhaseTimes& t = sim.times();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto particles = static_cast<double>(sim.particles().size());
  fmt::print("{},{:.1f},{:.5f},{:.4g},{:.5f},{:.5f},{:.5f},{:.5f},{:.0f}\n", sim.particles().size(),
             static_cast<double>(sim.neighbour_pairs()) / particles, seconds, particles / seconds,
             (t.neighbours - before.neighbours) / steps, (t.operators - before.operators) / steps,
             (t.assembly - before.assembly) / steps, (t.solve - before.solve) / steps,
             1024.0 * static_cast<double>(usage.ru_maxrss) / particles);
  return 0;
}
