// The density term of the pressure source (numerics.density_relaxation, docs/decisions.md): fluid at rest
// in a periodic box whose particles have been pushed out of a disk, leaving a void. The divergence-free
// source alone sees nothing to do (u* = 0): the void stays. With alpha > 0 the pressure pulls particles back
// in and the number density recovers. And the term leaves a rigid body's particles alone: their number
// density is the body's layout, which no flow can change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

double psi_min_after(double alpha, int steps) {
  Simulation<2> sim(read_case_string(
      "[domain]\nwidth = 2.0\nheight = 2.0\n[boundaries]\nleft = \"periodic\"\nright = \"periodic\"\n"
      "bottom = \"periodic\"\ntop = \"periodic\"\n[forcing]\ngravity = [0.0, 0.0]\n[fluid]\nreynolds = 10.0\n"
      "[numerics]\nresolution = 16\nlayout = \"lattice\"\nshifting = 0.0\ndt_max = 0.01\nend_time = 10\n"
      "[output]\nsnapshot_interval = 0\nplots = false\n",
      {"numerics.ppe_solver=bicgstab-ilut",
       "numerics.density_relaxation=" + std::to_string(alpha)},
      "void"));
  // Push the particles within R of the centre outward, r -> R sqrt(r / R): a void of about a third of psi.
  const Vec2 c{1.0, 1.0};
  const double R = 0.3;
  for (Vec2& x : sim.particles().position) {
    const Vec2 d = x - c;
    const double r = norm(d);
    if (r < R && r > 0.0) x = c + (R * std::sqrt(r / R) / r) * d;
  }
  double psi_min = 0.0;
  for (int s = 0; s < steps; ++s) psi_min = sim.advance().psi_min;
  return psi_min;
}

TEST(DensityRelaxation, FillsAVoidThatTheDivergenceFreeSourceLeaves) {
  const double without = psi_min_after(0.0, 1), later_without = psi_min_after(0.0, 30);
  const double with = psi_min_after(0.3, 30);
  EXPECT_NEAR(later_without, without, 1e-9 * without) << "at rest, nothing moves without the density term";
  const double lattice = 256.0;  // 1/dx^2: psi of the square lattice, to a fraction of a percent
  EXPECT_LT(without, 0.8 * lattice) << "the test must start from a void";
  EXPECT_GT(with, without + 0.5 * (lattice - without) * 0.5) << "the density term must fill the void";
}

// The pressure source of the first step about a fixed disk on the body-fitted layout, whose layers' number
// density is not the lattice's, and the particles' phases.
std::pair<Vector, std::vector<std::int32_t>> first_source(double alpha) {
  Simulation<2> sim(read_case_string(
      "[domain]\nwidth = 3.0\nheight = 3.0\n[forcing]\ngravity = [0.0, 0.0]\n[fluid]\nreynolds = 10.0\n"
      "[[bodies]]\ncenter = [1.5, 1.5]\nmotion = \"fixed\"\n[numerics]\nresolution = 8\nend_time = 1\n"
      "[output]\nsnapshot_interval = 0\nplots = false\n",
      {"numerics.ppe_solver=bicgstab-ilut", "numerics.density_relaxation=" + std::to_string(alpha)},
      "fixed"));
  const double dt = 0.01;
  sim.find_neighbours();
  sim.update_phases();
  sim.predict(dt);
  double divergence = 0.0;
  sim.assemble_pressure(dt, divergence);
  return {sim.pressure_source(), sim.particles().phase};
}

TEST(DensityRelaxation, LeavesTheParticlesOfARigidBodyAlone) {
  const auto [with, phase] = first_source(0.5);
  const auto without = first_source(0.0).first;
  // The term less its volume mean: on the body's rows that mean alone (one constant), in the fluid more.
  std::vector<double> solid_shift, fluid_shift;
  for (std::size_t i = 0; i < phase.size(); ++i)
    if (with[i] != 0.0 || without[i] != 0.0)  // not the pinned row
      (phase[i] == fluid_phase ? fluid_shift : solid_shift).push_back(with[i] - without[i]);
  ASSERT_GT(solid_shift.size(), 30u);
  const auto [lo, hi] = std::minmax_element(solid_shift.begin(), solid_shift.end());
  EXPECT_NEAR(*hi, *lo, 1e-9 * std::max(1.0, std::abs(*lo))) << "the density term acted on the body's rows";
  const auto [fluid_lo, fluid_hi] = std::minmax_element(fluid_shift.begin(), fluid_shift.end());
  EXPECT_GT(*fluid_hi - *fluid_lo, 1.0)
      << "the test must have a fluid whose number density the term corrects";
}

}  // namespace
}  // namespace isph
