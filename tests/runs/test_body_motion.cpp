// Motion per body and the force the fluid exerts (issue "Any rigid body"), on whole steps of
// isph::Simulation at a coarse resolution: a fixed body stays put; a prescribed one follows its
// expressions exactly; the force on a body at rest in fluid at rest is zero; the load is the sum of the
// SPH forces on the body's particles, so that for a free body with mass weights it is M dU/dt less the
// body force (the rigid projection conserves the momentum).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

// A 4 x 4 closed box at d/dx = 8 with the keys of one body given, gravity along -y, no output.
Model<2> box_with(const std::string& body_keys, const std::vector<std::string>& sets = {}) {
  std::vector<std::string> all = {"numerics.ppe_solver=bicgstab-ilut"};
  all.insert(all.end(), sets.begin(), sets.end());
  return read_case_string(
      "[domain]\nwidth = 4.0\nheight = 4.0\n[fluid]\nreynolds = 20.0\n[numerics]\n"
      "resolution = 8\nlayout = \"lattice\"\nviscous_operator = \"pairwise\"\n"
      "[output]\nsnapshot_interval = 0\nplots = false\n[[bodies]]\ncenter = [2.0, 2.0]\n" +
          body_keys,
      all, "box");
}

TEST(BodyMotion, AFixedBodyStaysPut) {
  Simulation<2> sim(box_with("density_ratio = 2.0\nmotion = \"fixed\"\n"));
  const BodyState<2> start = sim.bodies()[0].state;
  for (int s = 0; s < 20; ++s) sim.advance();
  const BodyState<2> end = sim.bodies()[0].state;
  EXPECT_EQ(end.centre.x, start.centre.x);
  EXPECT_EQ(end.centre.y, start.centre.y);
  EXPECT_EQ(end.orientation, start.orientation);
  EXPECT_EQ(end.velocity.x, 0.0);
  EXPECT_EQ(end.velocity.y, 0.0);
  EXPECT_EQ(end.omega, 0.0);
  for (auto j : sim.bodies()[0].members) EXPECT_EQ(norm(sim.particles().velocity[j]), 0.0);
  // Held against its weight, the fluid pushes on it (the heavier shell of the blended band sinks past it):
  // the load is finite and far below the weight it does not carry, (R - 1) pi/4.
  EXPECT_LT(norm(sim.loads()[0].force), 0.25 * (2.0 - 1.0) * std::acos(-1.0) / 4.0);
}

TEST(BodyMotion, APrescribedBodyFollowsItsExpressions) {
  Simulation<2> sim(
      box_with("motion = \"prescribed\"\nvelocity = [\"0.1\", \"0.05 * t\"]\n"
               "angular_velocity = \"0.5\"\n"));
  const BodyState<2> start = sim.bodies()[0].state;
  EXPECT_EQ(start.velocity.x, 0.1);
  EXPECT_EQ(start.velocity.y, 0.0);
  EXPECT_EQ(start.omega, 0.5);
  for (int s = 0; s < 20; ++s) {
    const StepRecord<2> r = sim.advance();
    const BodyState<2>& b = r.bodies[0];
    EXPECT_DOUBLE_EQ(b.velocity.x, 0.1);
    EXPECT_NEAR(b.velocity.y, 0.05 * r.t, 1e-15);
    EXPECT_DOUBLE_EQ(b.omega, 0.5);
    // The trapezoidal rule (Eq. 17) is exact for a velocity linear in t.
    EXPECT_NEAR(b.centre.x, start.centre.x + 0.1 * r.t, 1e-12);
    EXPECT_NEAR(b.centre.y, start.centre.y + 0.025 * r.t * r.t, 1e-12);
    EXPECT_NEAR(b.orientation, 0.5 * r.t, 1e-12);
  }
  // Every particle of the body moves rigidly with it: its velocity is the rigid one at its place before the
  // move, which differs from that at its new place by omega x (the turn of its offset in the step).
  const StepRecord<2> r = sim.advance();
  const RigidBody<2>& body = sim.bodies()[0];
  for (auto j : body.members) {
    const Vec2 s = sim.particles().position[j] - body.state.centre;
    const Vec2 rigid = body.state.velocity + body.state.omega * perp(s);
    EXPECT_LE(norm(sim.particles().velocity[j] - rigid), 1.01 * 0.5 * (0.5 * r.dt) * norm(s) + 1e-12);
  }
}

TEST(BodyMotion, NoForceOnABodyAtRestInFluidAtRest) {
  Simulation<2> sim(box_with("density_ratio = 1.0\n"));  // neutrally buoyant: nothing drives any flow
  for (int s = 0; s < 10; ++s) {
    const StepRecord<2> r = sim.advance();
    ASSERT_EQ(r.loads.size(), 1u);
    EXPECT_LT(norm(r.loads[0].force), 1e-9);
    EXPECT_LT(std::abs(r.loads[0].torque), 1e-9);
  }
}

TEST(BodyMotion, TheLoadOnAFreeBodyIsItsMomentumChangeLessTheBodyForce) {
  Simulation<2> sim(box_with("density_ratio = 1.5\n", {"numerics.rigid_weights=mass"}));
  sim.advance();  // the first step reorders the particles by cell; the next 19 keep their order
  for (int s = 0; s < 10; ++s) {
    const std::vector<Vec2> before = sim.particles().velocity;
    const StepRecord<2> r = sim.advance();
    const RigidBody<2>& body = sim.bodies()[0];
    const auto& p = sim.particles();
    Vec2 gained, weight;
    for (auto j : body.members) {
      const double m = p.density[j] / p.number_density[j];
      gained += (m / r.dt) * (p.velocity[j] - before[static_cast<std::size_t>(j)]);
      weight += m * sim.model().forcing.acceleration(p.density[j]);
    }
    const Vec2 expected = gained - weight;
    EXPECT_NEAR(r.loads[0].force.x, expected.x, 1e-9 * (1.0 + norm(expected)));
    EXPECT_NEAR(r.loads[0].force.y, expected.y, 1e-9 * (1.0 + norm(expected)));
  }
}

}  // namespace
}  // namespace isph
