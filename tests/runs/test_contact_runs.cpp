// Contact in whole runs of isph::Simulation at a coarse resolution (issue "Many bodies in contact"): a disk
// dropped onto the floor comes to rest on it, and two disks dropped in a narrow column come to rest one on
// the other with a positive gap, for both contact models; the fluid films are then one or two particle
// spacings thick and the step goes on working. A bed of three disks comes to rest at a fluid step longer
// than the contact's period.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

constexpr double kDx = 1.0 / 8.0;

// A closed box `width` x 4 at d/dx = 8, gravity along -y, Re = 20, the bodies' TOML appended, and `extra`
// settings (key=value).
Model<2> box_with(const std::string& bodies, const std::string& contact_model, double width = 3.0,
               std::vector<std::string> extra = {}) {
  extra.insert(extra.end(), {"numerics.ppe_solver=bicgstab-ilut"});
  return read_case_string(
      "[domain]\nwidth = " + std::to_string(width) +
          "\nheight = 4.0\n[fluid]\nreynolds = 20.0\n[numerics]\nresolution = 8\n"
          "end_time = 100\n[output]\nsnapshot_interval = 0\nplots = false\n[contact]\nmodel = \"" +
          contact_model + "\"\n" + bodies,
      extra, "contact_box");
}

struct Settled {
  double final_speed;              // of the last body
  double final_gap;                // gap_min of the last step
  double smallest_gap;             // over every step: to the walls and between the bodies
  double smallest_pair_gap = 1e9;  // between bodies 0 and 1, from their centres (disks of diameter 1)
  int steps_in_contact = 0;
};

Settled settle(Simulation<2>& sim, double duration) {
  Settled s{0.0, 0.0, 1e9};
  while (sim.time() < duration) {
    const StepRecord<2> r = sim.advance();
    s.smallest_gap = std::min(s.smallest_gap, r.gap_min);
    s.final_gap = r.gap_min;
    s.steps_in_contact += r.contacts > 0;
    if (r.bodies.size() == 2)
      s.smallest_pair_gap =
          std::min(s.smallest_pair_gap, norm(r.bodies[0].centre - r.bodies[1].centre) - 1.0);
  }
  const BodyState<2>& b = sim.bodies().back().state;
  s.final_speed = norm(b.velocity) + std::abs(b.omega) * 0.5;
  return s;
}

// The model, and the speed below which its disk counts as at rest after t = 12 (it lands at about t = 2.7
// at 0.25). The repulsion holds the disk 0.97 dx off the floor, one fluid layer, and it creeps sideways there
// (docs/decisions.md, "Contact"); the spring-dashpot holds it 2 dx off.
struct Rest {
  const char* model;
  double speed;
};

void PrintTo(const Rest& r, std::ostream* os) { *os << r.model; }

class DropOntoTheFloor : public ::testing::TestWithParam<Rest> {};

TEST_P(DropOntoTheFloor, ADiskComesToRestInContactWithoutTheRunFailing) {
  Simulation<2> sim(box_with("[[bodies]]\ncenter = [1.5, 1.2]\ndensity_ratio = 2.0\nviscosity_ratio = 100\n",
                          GetParam().model));
  const Settled s = settle(sim, 12.0);
  EXPECT_GT(s.steps_in_contact, 10);
  EXPECT_LT(s.final_speed, GetParam().speed) << "the disk must come to rest";
  EXPECT_GT(s.smallest_gap, 0.0) << "the disk must never reach the floor";
  EXPECT_LT(s.final_gap, 2.0 * kDx) << "at rest within the contact's range";
}

// Two free disks dropped in a column 2 wide, so that the upper one cannot fall beside the lower: the
// walls, the floor and the pair in contact at once.
TEST_P(DropOntoTheFloor, TwoDisksPushedTogetherKeepAPositiveGap) {
  Simulation<2> sim(
      box_with("[[bodies]]\ncenter = [1.0, 0.9]\ndensity_ratio = 2.0\nviscosity_ratio = 100\n"
               "[[bodies]]\ncenter = [1.0, 2.3]\ndensity_ratio = 2.0\nviscosity_ratio = 100\n",
               GetParam().model, 2.0));
  const Settled s = settle(sim, 12.0);
  EXPECT_GT(s.steps_in_contact, 10);
  EXPECT_GT(s.smallest_pair_gap, 0.0) << "two disks pushed together must keep a positive gap";
  EXPECT_GT(s.smallest_gap, 0.0) << "nor reach a wall";
  EXPECT_LT(s.smallest_pair_gap, 2.0 * kDx) << "they must have come into the contact's range";
  // The upper disk lands on top of the lower one and slides off it, slowly, into the wedge between the lower
  // disk and a wall: it stays above it.
  EXPECT_GT(sim.bodies()[1].state.centre.y, sim.bodies()[0].state.centre.y + 1.0);
}

// A bed of three disks, two on the floor and one on them, at the fluid step of the CFL number alone (no
// viscous limit: at rest it reaches dt_max = 0.1, longer than the spring's period of 0.09-0.12). The bed
// must come to rest. Moving the bodies by the trapezoidal rule of the contact's impulse alone, not where the
// sub-steps put them (Eq. C5), kept it churning at up to 0.23 sqrt(gd) (docs/decisions.md, "Contact").
TEST(ABed, ComesToRestAtTheLongestFluidStep) {
  const std::string disk = "density_ratio = 2.0\nviscosity_ratio = 100\n";
  Simulation<2> sim(box_with("[[bodies]]\ncenter = [0.9, 0.9]\n" + disk + "[[bodies]]\ncenter = [2.3, 0.9]\n" +
                              disk + "[[bodies]]\ncenter = [1.6, 2.4]\n" + disk,
                          "spring_dashpot", 3.2, {"numerics.viscous_limit=false"}));
  double fastest = 0.0, longest_step = 0.0;
  while (sim.time() < 30.0) {
    const StepRecord<2> r = sim.advance();
    if (sim.time() < 15.0) continue;
    longest_step = std::max(longest_step, r.dt);
    for (const auto& body : sim.bodies())
      fastest = std::max(fastest, norm(body.state.velocity) + 0.5 * std::abs(body.state.omega));
  }
  EXPECT_GT(longest_step, 0.09) << "the step must reach the contact's period";
  EXPECT_LT(fastest, 0.02) << "the bed must be at rest from t = 15 to 30";
}

INSTANTIATE_TEST_SUITE_P(Models, DropOntoTheFloor,
                         ::testing::Values(Rest{"repulsive", 0.05}, Rest{"spring_dashpot", 2e-3}),
                         [](const auto& info) { return std::string(info.param.model); });

}  // namespace
}  // namespace isph
