// A rank's share of a layout (particles/layout.hpp, LayoutShare): the shares of the parts together are the
// whole layout, particle for particle (the same id, position and phase), each particle in one share, part p
// holding the ids p, p + parts, ...: what a distributed run's ranks make alone is what one process makes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/particles/layout.hpp"

namespace isph {
namespace {

template <int D>
Model<D> case_of(const std::string& file, std::vector<std::string> sets) {
  return read_case_file<D>(std::string(ISPH_SOURCE_DIR "/cases/") + file, sets);
}

template <int D>
void expect_shares_make_the_whole(const Model<D>& c, int parts) {
  const ParticleSet<D> whole = make_layout(c);
  std::vector<int> held(whole.size(), 0);
  for (int part = 0; part < parts; ++part) {
    const ParticleSet<D> share = make_layout(c, {}, LayoutShare{part, parts});
    for (std::size_t i = 0; i < share.size(); ++i) {
      const auto id = static_cast<std::size_t>(share.id[i]);
      ASSERT_LT(id, whole.size()) << c.name;
      EXPECT_EQ(share.id[i] % parts, part) << c.name;
      EXPECT_EQ(norm(share.position[i] - whole.position[id]), 0.0) << c.name << ": particle " << id;
      EXPECT_EQ(share.phase[i], whole.phase[id]) << c.name << ": particle " << id;
      ++held[id];
    }
  }
  for (std::size_t id = 0; id < held.size(); ++id) ASSERT_EQ(held[id], 1) << c.name << ": particle " << id;
}

TEST(LayoutShare, TheSharesOf2dLayoutsMakeTheWhole) {
  expect_shares_make_the_whole(case_of<2>("paper/C100.toml", {"numerics.resolution=9"}), 3);  // rings
  expect_shares_make_the_whole(case_of<2>("paper/C100.toml", {"numerics.resolution=8", "numerics.layout=lattice"}), 2);
  expect_shares_make_the_whole(case_of<2>("examples/settling_polygon.toml", {"numerics.resolution=6"}), 3);
}

TEST(LayoutShare, TheSharesOf3dLayoutsMakeTheWhole) {
  expect_shares_make_the_whole(case_of<3>("verification/beltrami.toml", {"numerics.resolution=10"}), 3);
  expect_shares_make_the_whole(case_of<3>("examples/two_spheres_drafting.toml", {"numerics.resolution=4"}), 4);
}

}  // namespace
}  // namespace isph
