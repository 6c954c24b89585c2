// Neighbour search with mirror images (notes §7): the cell-list rows against brute force over every point and
// over every mirror image a particle can have, the images of a corner particle, and the reordering by cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>
#include <tuple>
#include <vector>

#include "support.hpp"

namespace isph {
namespace {

constexpr double kWidth = 2.0, kHeight = 3.0, kH = 0.1;  // support 3h = 0.3: several cells each way

struct Entry {
  std::int32_t j;
  double W;
  Vec2 gradW;
};

// Row i by brute force over all points (real and image) with the list's own rule |r_ij| < support.
std::vector<Entry> brute_force_row(const Points<2>& points, const QuinticSpline<2>& k, std::size_t i) {
  std::vector<Entry> row;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const Vec2 rij = points.position[i] - points.position[j];
    const double r = norm(rij);
    if (r >= k.support()) continue;
    row.push_back({static_cast<std::int32_t>(j), k.W(r), r > 0.0 ? (k.dW(r) / r) * rij : Vec2{}});
  }
  return row;
}

std::vector<Entry> list_row(const NeighbourList<2>& list, std::size_t i) {
  std::vector<Entry> row;
  for (auto e = list.begin(i); e < list.end(i); ++e) row.push_back({list.index[e], list.W[e], list.gradient[e]});
  std::sort(row.begin(), row.end(), [](const Entry& a, const Entry& b) { return a.j < b.j; });
  return row;
}

TEST(NeighbourList, RowsMatchBruteForceOverAllPoints) {
  const test::Cloud cloud(test::random_points(600, {0.0, 0.0}, {kWidth, kHeight}, 11), kWidth, kHeight, kH);
  const QuinticSpline<2> k{kH};
  ASSERT_GT(cloud.points.n_images(), 0u);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto expected = brute_force_row(cloud.points, k, i);
    const auto got = list_row(cloud.list, i);
    ASSERT_EQ(got.size(), expected.size()) << "row " << i;
    for (std::size_t m = 0; m < got.size(); ++m) {
      ASSERT_EQ(got[m].j, expected[m].j) << "row " << i;
      // Same formula on the same doubles: equal to the last bit, up to a contracted multiply-add (1 ulp).
      EXPECT_DOUBLE_EQ(got[m].W, expected[m].W);
      EXPECT_DOUBLE_EQ(got[m].gradW.x, expected[m].gradW.x);
      EXPECT_DOUBLE_EQ(got[m].gradW.y, expected[m].gradW.y);
    }
    EXPECT_TRUE(
        std::any_of(got.begin(), got.end(),
                    [&](const Entry& e) { return e.j == static_cast<std::int32_t>(i) && e.W == k.W(0.0); }))
        << "row " << i << " must hold its own particle";
    pairs += got.size();
  }
  EXPECT_GT(pairs, 20 * cloud.size());
}

// Every mirror image a particle of the box can have: through each of the four walls and each of the four
// corners. The rows must hold exactly those within the support, however MirrorBox chooses to make them.
using ImageKey = std::tuple<std::int32_t, double, double>;  // parent and position

std::set<ImageKey> all_mirror_neighbours(const std::vector<Vec2>& real, Vec2 at, double support) {
  std::set<ImageKey> out;
  for (std::size_t j = 0; j < real.size(); ++j) {
    const Vec2 p = real[j];
    for (double x : {p.x, -p.x, 2.0 * kWidth - p.x})
      for (double y : {p.y, -p.y, 2.0 * kHeight - p.y})
        if (norm(at - Vec2{x, y}) < support) out.insert({static_cast<std::int32_t>(j), x, y});
  }
  return out;
}

TEST(NeighbourList, RowsHoldEveryMirrorImageWithinTheSupport) {
  const auto positions = test::random_points(600, {0.0, 0.0}, {kWidth, kHeight}, 12);
  const test::Cloud cloud(positions, kWidth, kHeight, kH);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::set<ImageKey> got;
    for (auto e = cloud.list.begin(i); e < cloud.list.end(i); ++e) {
      const auto j = cloud.list.index[e];
      const Vec2 x = cloud.points.position[j];
      EXPECT_TRUE(got.insert({cloud.points.parent[j], x.x, x.y}).second) << "point listed twice in row " << i;
    }
    EXPECT_EQ(got, all_mirror_neighbours(positions, positions[i], cloud.support())) << "row " << i;
  }
}

// An image's reflection R and velocity sign S must describe the mirror it stands for: position R x_parent
// about the wall, S = -1 through one wall (u' = -u, no-slip), S = +1 through a corner (R = -I).
void expect_image(const Points<2>& points, std::size_t image, std::int32_t parent, Vec2 at, Vec2 reflect,
                  double sign) {
  EXPECT_EQ(points.parent[image], parent);
  EXPECT_DOUBLE_EQ(points.position[image].x, at.x);
  EXPECT_DOUBLE_EQ(points.position[image].y, at.y);
  EXPECT_EQ(points.reflect[image].x, reflect.x);
  EXPECT_EQ(points.reflect[image].y, reflect.y);
  EXPECT_EQ(points.velocity_scale[image].x, sign);
  EXPECT_EQ(points.velocity_scale[image].y, sign);
  EXPECT_EQ(points.velocity_offset[image].x, 0.0);
  EXPECT_EQ(points.velocity_offset[image].y, 0.0);
}

std::vector<std::size_t> images_of(const Points<2>& points, std::int32_t parent) {
  std::vector<std::size_t> out;
  for (std::size_t j = points.n_real; j < points.size(); ++j)
    if (points.parent[j] == parent) out.push_back(j);
  // In a fixed order: x-mirror, y-mirror, corner (by the reflection's signs).
  std::sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) {
    auto rank = [&](std::size_t j) {
      return points.reflect[j].x < 0 && points.reflect[j].y < 0 ? 2 : points.reflect[j].x < 0 ? 0 : 1;
    };
    return rank(a) < rank(b);
  });
  return out;
}

TEST(MirrorBox, CornerParticleHasTwoWallImagesAndOneCornerImage) {
  const double support = 0.3;
  Points<2> points = test::real_points({{0.1, 0.2}, {1.95, 2.9}, {1.0, 0.05}, {1.0, 1.5}});
  MirrorBox<2>(Domain<2>{kWidth, kHeight}).add_images(points, support);

  const auto bottom_left = images_of(points, 0);
  ASSERT_EQ(bottom_left.size(), 3u);
  expect_image(points, bottom_left[0], 0, {-0.1, 0.2}, {-1.0, 1.0}, -1.0);
  expect_image(points, bottom_left[1], 0, {0.1, -0.2}, {1.0, -1.0}, -1.0);
  expect_image(points, bottom_left[2], 0, {-0.1, -0.2}, {-1.0, -1.0}, 1.0);

  const auto top_right = images_of(points, 1);
  ASSERT_EQ(top_right.size(), 3u);
  expect_image(points, top_right[0], 1, {2.0 * kWidth - 1.95, 2.9}, {-1.0, 1.0}, -1.0);
  expect_image(points, top_right[1], 1, {1.95, 2.0 * kHeight - 2.9}, {1.0, -1.0}, -1.0);
  expect_image(points, top_right[2], 1, {2.0 * kWidth - 1.95, 2.0 * kHeight - 2.9}, {-1.0, -1.0}, 1.0);

  const auto bottom = images_of(points, 2);
  ASSERT_EQ(bottom.size(), 1u);
  expect_image(points, bottom[0], 2, {1.0, -0.05}, {1.0, -1.0}, -1.0);

  EXPECT_TRUE(images_of(points, 3).empty()) << "a particle far from the walls has no image";
  EXPECT_EQ(points.n_images(), 7u);

  // The image's fields: u' = S u and G' = S G R.
  const std::vector<Vec2> u{{0.3, -0.7}, {}, {}, {}};
  const Vec2 u_corner = points.velocity_at(u, bottom_left[2]), u_wall = points.velocity_at(u, bottom_left[0]);
  EXPECT_EQ(u_corner.x, 0.3);
  EXPECT_EQ(u_corner.y, -0.7);
  EXPECT_EQ(u_wall.x, -0.3);
  EXPECT_EQ(u_wall.y, 0.7);
  const std::vector<Mat2> G{{1.0, 2.0, 3.0, 4.0}, {}, {}, {}};
  const Mat2 g = points.gradient_at(G, bottom_left[0]);  // S = -1, R = diag(-1, 1): columns x flip twice
  EXPECT_EQ(g(0, 0), 1.0);
  EXPECT_EQ(g(0, 1), -2.0);
  EXPECT_EQ(g(1, 0), 3.0);
  EXPECT_EQ(g(1, 1), -4.0);

  // Rebuilding replaces the images instead of appending.
  MirrorBox<2>(Domain<2>{kWidth, kHeight}).add_images(points, support);
  EXPECT_EQ(points.n_images(), 7u);
}

TEST(CellGrid, OrderByCellIsAPermutationSortedByCellAndStable) {
  const auto positions = test::random_points(500, {-0.3, -0.3}, {kWidth + 0.3, kHeight + 0.3}, 13);
  CellGrid<2> grid;
  test::reset_grid(grid, kWidth, kHeight, 0.3);
  std::vector<std::int32_t> order;
  order_by_cell(grid, positions, order);
  ASSERT_EQ(order.size(), positions.size());
  std::vector<std::int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int32_t> identity(positions.size());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(sorted, identity);
  for (std::size_t k = 1; k < order.size(); ++k) {
    const int before = grid.cell_of(positions[order[k - 1]]), here = grid.cell_of(positions[order[k]]);
    EXPECT_LE(before, here) << "position " << k;
    if (before == here) {
      EXPECT_LT(order[k - 1], order[k]) << "not stable within cell " << here;
    }
  }
  EXPECT_GT(grid.cell_of(positions[order.back()]), grid.cell_of(positions[order.front()]));
}

}  // namespace
}  // namespace isph
