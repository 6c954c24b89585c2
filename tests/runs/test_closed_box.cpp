// The closed box with four still walls after the boundaries became general: a short run of the paper's C100
// at d/dx = 8 (one thread, one rank, 20 steps of dt_max to t = 2) writes a final snapshot byte for byte equal
// to the one the code before the change (a6bb252) wrote, with that code's AMG smoother. The reference is the
// FNV-1a hash of that file,
// printed by the same hash over the file written by a6bb252's build (positions, velocities, pressure, psi,
// colour, density, viscosity as binary doubles: any change of one bit changes it). The nested viscous term
// runs up to the walls here, as it did then (`numerics.viscous_wall_band = "nested"`; the pairwise wall
// band, the default since, changes the rows next to the walls on purpose: docs/validation.md).
#include <gtest/gtest.h>

#include <cstdint>

#include "run_support.hpp"

namespace isph::runs {
namespace {

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char b : bytes) h = (h ^ b) * 0x100000001b3ULL;
  return h;
}

TEST(ClosedBox, StillWallsAreBitIdenticalToThePaperCode) {
  TempDir scratch("closed_box");
  const fs::path out = scratch / "out";
  std::vector<std::string> args = quiet_run_args(
      source_dir() / "cases/paper/C100.toml", out,
      {"numerics.resolution=8", "numerics.end_time=2", "output.snapshot_interval=2",
       "numerics.viscous_wall_band=nested", "numerics.ppe_smoother=symmetric-gauss-seidel"},      /*snapshots=*/true);
  args.insert(args.end(), {"--threads", "1"});
  const RunResult r = run_isph(args, scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r;
  const std::string last = read_file(out / "snapshots/particles_00001.vtu");
  ASSERT_FALSE(last.empty()) << "no snapshot at t = 2";
  EXPECT_EQ(last.size(), 1688753u);
  EXPECT_EQ(fnv1a(last), 0x1686b0cbbb5051a9ULL);
}

}  // namespace
}  // namespace isph::runs
