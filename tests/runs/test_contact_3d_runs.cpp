// Contact in a whole 3D run of isph::Simulation<3> at a coarse resolution (docs/decisions.md "Bodies in three
// dimensions"): a sphere dropped in a closed box lands on the floor and comes to rest on it, never touching
// it (no overlap stop), at the gap where the repulsion holds its buoyant weight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "isph/cases/case_file.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

// A closed 2 x 2 x 2 box at d/dx = 6, Re = 20, gravity along -y, a sphere of diameter 1 and density 1.5 let
// go 0.3 above the floor; the default contact (the repulsion, range 2 dx, stiffness 1e-3).
TEST(Contact3dRuns, ASphereDroppedOnTheFloorComesToRestAtTheRepulsionsGap) {
  const std::string text =
      "[domain]\ndimension = 3\nwidth = 2.0\nheight = 2.0\ndepth = 2.0\n[forcing]\ngravity = [0.0, -1.0, 0.0]\n"
      "[fluid]\nreynolds = 20.0\n[numerics]\nresolution = 6\nlayout = \"lattice\"\nend_time = 100\n"
      "[output]\nsnapshot_interval = 0\nplots = false\n[[bodies]]\nshape = \"sphere\"\n"
      "center = [1.0, 0.8, 1.0]\ndensity_ratio = 1.5\n";
  const Model<3> model = read_case_string<3>(text, {}, "drop");
  Simulation<3> sim(model);
  const double dx = model.dx(), rho = model.contact.range * dx;
  double smallest = 1e9;
  int in_contact = 0;
  while (sim.time() < 5.0) {  // it lands at t = 1.8
    const StepRecord<3> r = sim.advance();  // throws NumericalFailure on an overlap deeper than 0.5 dx
    smallest = std::min(smallest, r.gap_min);
    in_contact += r.contacts > 0;
  }
  const BodyState<3>& b = sim.bodies()[0].state;
  // The wall as a mirror body: (1/eps)(1 - 2 h/rho)^2 = W, the buoyant weight (1.5 - 1) pi/6 g d^3.
  const double weight = 0.5 * std::numbers::pi / 6.0;
  const double expected = 0.5 * rho * (1.0 - std::sqrt(model.contact.stiffness * weight));
  EXPECT_GT(in_contact, 10);
  EXPECT_GT(smallest, 0.5 * dx) << "the sphere must never come near touching the floor";
  EXPECT_NEAR(b.centre.y - 0.5, expected, 0.02 * expected) << "at rest where the law holds its weight";
  EXPECT_LT(norm(b.velocity), 2e-3) << "at rest (it settled at 0.095)";
  EXPECT_NEAR(b.centre.x, 1.0, 1e-3);
  EXPECT_NEAR(b.centre.z, 1.0, 1e-3);
}

}  // namespace
}  // namespace isph
