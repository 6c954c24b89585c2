// The size of a run before its set-up (stepping/run_size.hpp): the particle count against the layouts
// themselves, the memory against its measured form, and the refusals with their keys.
#include <gtest/gtest.h>

#include <string>

#include "isph/cases/case_file.hpp"
#include "isph/core/errors.hpp"
#include "isph/particles/layout.hpp"
#include "isph/stepping/run_size.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

Model<2> case_of(const std::string& file, std::vector<std::string> sets = {}) {
  return read_case_file(std::string(ISPH_SOURCE_DIR "/cases/") + file, sets);
}

std::string refusal(const Model<2>& c, std::optional<double> available) {
  try {
    check_run_size(c, estimate_run_size(c), available);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

// Within 3 % of the particles make_layout makes, for each layout (the rings, the lattice, body-fitted
// layers about two disks and about a polygon).
TEST(RunSize, TheParticleCountIsThatOfTheLayout) {
  for (const Model<2>& c : {case_of("paper/C100.toml", {"numerics.resolution=12"}),
                         case_of("paper/C100.toml", {"numerics.resolution=9", "numerics.layout=lattice"}),
                         case_of("examples/lattice_rest.toml"),
                         case_of("examples/two_disks_drafting.toml", {"numerics.resolution=8"}),
                         case_of("examples/settling_polygon.toml", {"numerics.resolution=8"})}) {
    const double made = static_cast<double>(make_layout(c).size());
    EXPECT_NEAR(layout_size_estimate(c) / made, 1.0, 0.03) << c.name << ": " << made << " made";
  }
}

// The measured form (docs/decisions.md): 20 MiB a process and 1,900 B a particle with bicgstab-amg; within
// 10 % of the measured 807.6 MB of C100 at d/dx = 48.
TEST(RunSize, TheMemoryFollowsTheMeasuredPeaks) {
  const RunSize one =
      estimate_run_size(case_of("paper/C100.toml", {"numerics.resolution=48"}));
  EXPECT_NEAR(one.bytes / (788680.0 * 1024.0), 1.0, 0.10);
  const RunSize ilut = estimate_run_size(
      case_of("paper/C100.toml", {"numerics.resolution=24", "numerics.ppe_solver=bicgstab-ilut"}));
  EXPECT_NEAR(ilut.bytes / (632116.0 * 1024.0), 1.0, 0.10);
}

TEST(RunSize, ACaseBeyondTheMemoryAvailableIsRefusedWithTheEstimateAndTheKey) {
  const Model<2> c100 = case_of("paper/C100.toml");
  EXPECT_EQ(refusal(c100, 1.0 * bytes_per_gib), "");
  EXPECT_EQ(refusal(c100, std::nullopt), "") << "no limit where the memory available is unknown";
  const std::string message = refusal(c100, 0.1 * bytes_per_gib);
  for (const char* part : {"the box 8 x 24 at d/dx = 18 makes about 62,200 particles", "0.13 GiB",
                           "more than the 0.1 GiB this machine has available", "numerics.memory_limit"})
    EXPECT_NE(message.find(part), std::string::npos) << message;
  // The key overrides what the machine has, both ways.
  EXPECT_EQ(refusal(case_of("paper/C100.toml", {"numerics.memory_limit=1"}), 0.1 * bytes_per_gib), "");
  EXPECT_NE(refusal(case_of("paper/C100.toml", {"numerics.memory_limit=0.1"}), 64.0 * bytes_per_gib)
                .find("more than numerics.memory_limit = 0.1 GiB"),
            std::string::npos);
}

// On N MPI ranks a rank takes 20 MiB and 1.2 times the one-process bytes a particle over N (the measured
// 1.13 and 1.16 of Taylor-Green at 1000^2 on 2 and 4 ranks, docs/performance.md); a case too large for
// this machine names the fewest ranks (a power of two) on which a rank would fit, and a rank's need there.
TEST(RunSize, OnRanksARankTakesItsShareAndATooLargeCaseNamesTheRanksItWouldFitOn) {
  const Model<2> c100 = case_of("paper/C100.toml", {"numerics.resolution=48"});
  const RunSize one = estimate_run_size(c100), four = estimate_run_size(c100, 4);
  EXPECT_EQ(four.ranks, 4);
  const double process = 20.0 * 1024 * 1024;
  EXPECT_NEAR((four.bytes - process) / ((one.bytes - process) / 4.0), 1.2, 1e-9);
  EXPECT_NE(describe(four).find("a rank on 4 MPI ranks"), std::string::npos) << describe(four);
  // 0.1 GiB: C100 at d/dx 48 takes about 0.77 GiB on one process, so 16 ranks (0.09 GiB a rank) fit.
  const std::string message = refusal(c100, 0.1 * bytes_per_gib);
  EXPECT_NE(message.find("on 16 MPI ranks with as much memory each (mpirun -np 16"), std::string::npos) << message;
  EXPECT_LT(estimate_run_size(c100, 16).bytes, 0.1 * bytes_per_gib);
  EXPECT_GT(estimate_run_size(c100, 8).bytes, 0.1 * bytes_per_gib);
}

// 32-bit indices: the particle ids, and the pressure matrix's entries (about pi (support/dx)^2 + 1 a row).
TEST(RunSize, ACaseBeyondThe32BitIndicesIsRefusedWhateverTheMemory) {
  const Model<2> wide = case_of("paper/C100.toml", {"numerics.resolution=1000", "numerics.memory_limit=1e6"});
  const RunSize size = estimate_run_size(wide);
  EXPECT_NEAR(size.matrix_entries / size.particles, 3.14159265 * 9.0 + 1.0, 1e-6);  // quintic: 3 h, h = dx
  EXPECT_NE(refusal(wide, std::nullopt).find("more than isph's 32-bit indices hold"), std::string::npos);
}

TEST(RunSize, CountsReadAsAPersonWritesThem) {
  EXPECT_EQ(count_text(7.0), "7");
  EXPECT_EQ(count_text(62208.0), "62,200");
  EXPECT_EQ(count_text(993063.0), "993,000");
  EXPECT_EQ(count_text(2.592e9), "2.59 billion");
  EXPECT_EQ(gib(6.6e12), "6147 GiB");
}

}  // namespace
}  // namespace isph

// Found by make fuzz-runs: a box smaller than one spacing (couette.toml with domain.height = 1e-12) passed
// the checks, laid out no particle and crashed the set-up; it is refused naming the keys.
TEST(RunSize, ABoxSmallerThanOneSpacingIsRefused) {
  const isph::Model<2> c = isph::read_case_string(
      "[domain]\nwidth = 0.7\nheight = 1e-12\n[boundaries]\nleft = \"periodic\"\nright = \"periodic\"\n"
      "[numerics]\nresolution = 40\nlayout = \"lattice\"\n",
      {}, "zero_height");
  try {
    isph::Simulation<2> sim(c);
    FAIL() << "a box without a particle was accepted";
  } catch (const isph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("domain.height"), std::string::npos) << e.what();
  }
}
