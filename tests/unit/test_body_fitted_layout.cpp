// The body-fitted layout (src/isph/particles/body_fitted.hpp): for each kind of shape alone in a walled box,
// for several bodies close to each other and to a wall, and for a body across a periodic seam, at d/dx = 18:
// (a) no two particles closer than 0.7 dx, (b) the number density psi within a few per cent of the square
// lattice's away from the walls, (c) the solid area within 1 % of the shape's; and the paper's box filled
// with one particle per dx^2 (its build time printed for the record).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/model/numerics.hpp"
#include "isph/particles/body_fitted.hpp"
#include "isph/particles/point_hash.hpp"

namespace isph {
namespace {

constexpr double kDx = 1.0 / 18.0;
const double kH = Numerics{}.h_over_dx * kDx;
const QuinticSpline<2> kKernel{kH};
constexpr double kPsiTolerance = 0.03;  // psi / psi of the lattice within 1 -+ this

// psi of the infinite square lattice of spacing dx, the self term included.
double bulk_psi() {
  double psi = 0.0;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) psi += kKernel.W(kDx * std::hypot(i, j));
  return psi;
}

struct Statistics {
  double min_spacing;              // in dx
  double psi_min, psi_max;         // over psi of the bulk lattice, particles one support from every wall
  std::vector<double> area_error;  // (solid count dx^2 - area) / area, per body
  std::size_t count;
};

double wall_distance(const Domain<2>& d, Vec2 p) {
  double w = std::numeric_limits<double>::infinity();
  if (!d.periodic_x()) w = std::min({w, p.x, d.width - p.x});
  if (!d.periodic_y()) w = std::min({w, p.y, d.height - p.y});
  return w;
}

Statistics measure(const Domain<2>& domain, const std::vector<PlacedShape>& bodies, const std::vector<Vec2>& x) {
  Statistics s{
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0.0, {}, x.size()};
  PointHash<2> hash({0.0, 0.0}, {domain.width, domain.height}, domain, kKernel.support());
  for (const Vec2 p : x) hash.add(p);
  const double bulk = bulk_psi();
  for (std::size_t i = 0; i < x.size(); ++i) {
    double psi = 0.0;
    hash.for_each_within(x[i], kKernel.support(), [&](std::size_t k, Vec2 d) {
      psi += kKernel.W(norm(d));
      if (k != i) s.min_spacing = std::min(s.min_spacing, norm(d) / kDx);
    });
    if (wall_distance(domain, x[i]) < kKernel.support()) continue;
    s.psi_min = std::min(s.psi_min, psi / bulk);
    s.psi_max = std::max(s.psi_max, psi / bulk);
  }
  for (const auto& b : bodies) {
    std::size_t solid = 0;
    for (const Vec2 p : x) solid += b.signed_distance(b.centre + domain.separation(p, b.centre)) < 0.0;
    s.area_error.push_back(static_cast<double>(solid) * kDx * kDx / b.shape->area() - 1.0);
  }
  return s;
}

// Build, print the statistics, and check (a), (b) and the walls; (c) by the caller where it applies.
Statistics check_layout(const std::string& name, const Domain<2>& domain, const std::vector<PlacedShape>& bodies,
                        std::vector<Vec2>& x) {
  const auto start = std::chrono::steady_clock::now();
  x = body_fitted_positions(domain, kDx, kKernel.support(), bodies);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Statistics s = measure(domain, bodies, x);
  std::printf("%-22s %6zu particles in %.3f s: min spacing %.4f dx, psi/bulk in [%.4f, %.4f]", name.c_str(),
              s.count, seconds, s.min_spacing, s.psi_min, s.psi_max);
  for (const double e : s.area_error) std::printf(", area error %+.4f %%", 100.0 * e);
  std::printf("\n");
  EXPECT_GE(s.min_spacing, 0.7) << name;
  EXPECT_GE(s.psi_min, 1.0 - kPsiTolerance) << name;
  EXPECT_LE(s.psi_max, 1.0 + kPsiTolerance) << name;
  for (const Vec2 p : x) {
    EXPECT_GE(wall_distance(domain, p), 0.5 * kDx - 1e-12) << name;
    EXPECT_TRUE(!domain.periodic_x() || (p.x >= 0.0 && p.x < domain.width)) << name;
    EXPECT_TRUE(!domain.periodic_y() || (p.y >= 0.0 && p.y < domain.height)) << name;
  }
  return s;
}

std::vector<Vec2> l_vertices() { return {{0, 0}, {1, 0}, {1, 0.4}, {0.4, 0.4}, {0.4, 1}, {0, 1}}; }

// The particles on the level set phi = level of a placed body.
std::size_t on_level(const std::vector<Vec2>& x, const PlacedShape& b, double level) {
  std::size_t n = 0;
  for (const Vec2 p : x) n += std::abs(b.signed_distance(p) - level) < 1e-9 * kDx;
  return n;
}

// The outline's length.
double perimeter(const Shape& s) {
  const auto o = s.outline(1e-3);
  double length = 0.0;
  for (std::size_t i = 0; i < o.size(); ++i) length += norm(o[(i + 1) % o.size()] - o[i]);
  return length;
}

void check_alone(const std::string& name, const Shape& shape, double angle = 0.0) {
  const Domain<2> box{2.5, 2.5};
  const std::vector<PlacedShape> bodies{{&shape, {1.23, 1.27}, angle}};
  std::vector<Vec2> x;
  const Statistics s = check_layout(name, box, bodies, x);
  EXPECT_LE(std::abs(s.area_error[0]), 0.01) << name;
  // Body-fitted: the level sets dx/2 inside and outside the outline carry their points, about one per dx.
  const double per_dx = perimeter(shape) / kDx;
  EXPECT_NEAR(static_cast<double>(on_level(x, bodies[0], -0.5 * kDx)), per_dx - 3.1, 0.1 * per_dx) << name;
  EXPECT_NEAR(static_cast<double>(on_level(x, bodies[0], 0.5 * kDx)), per_dx + 3.1, 0.1 * per_dx) << name;
}

TEST(BodyFittedLayout, Disk) { check_alone("disk d = 1", Shape::disk(1.0)); }
TEST(BodyFittedLayout, Ellipse) { check_alone("ellipse 1 x 0.5", Shape::ellipse({0.5, 0.25})); }
TEST(BodyFittedLayout, RoundedRectangle) {
  check_alone("rounded 1 x 0.6, r 0.15", Shape::rectangle({1.0, 0.6}, 0.15), 0.3);
}
TEST(BodyFittedLayout, Square) { check_alone("square 1 x 1", Shape::rectangle({1.0, 1.0}, 0.0)); }
TEST(BodyFittedLayout, ConcavePolygon) { check_alone("L polygon 1 x 1", Shape::polygon(l_vertices()), 0.2); }

TEST(BodyFittedLayout, SeveralBodiesCloseToEachOtherAndToAWall) {
  const Domain<2> box{4.0, 3.0};
  const Shape disk = Shape::disk(0.8), ellipse = Shape::ellipse({0.5, 0.25}),
              l = Shape::polygon(l_vertices());
  // The disk dx from the left wall, the ellipse 1.5 dx from the disk, the L 1.5 dx from the ellipse.
  const double disk_x = 0.4 + kDx, ellipse_x = disk_x + 0.4 + 1.5 * kDx + 0.5;
  const double l_x = ellipse_x + 0.5 + 1.5 * kDx + l.centroid_offset().x;
  const std::vector<PlacedShape> bodies{{&disk, {disk_x, 1.5}, 0.0},
                                        {&ellipse, {ellipse_x, 1.5}, 0.0},
                                        {&l, {l_x, 1.0 + l.centroid_offset().y}, 0.0}};
  std::vector<Vec2> x;
  const Statistics s = check_layout("disk + ellipse + L", box, bodies, x);
  for (const double e : s.area_error) EXPECT_LE(std::abs(e), 0.01);
}

TEST(BodyFittedLayout, BodyAcrossAPeriodicSeam) {
  Domain<2> channel{3.0, 2.5};
  channel.sides[left_side].kind = channel.sides[right_side].kind = SideKind::periodic;
  const Shape shape = Shape::rectangle({1.0, 0.5}, 0.1);
  const std::vector<PlacedShape> bodies{{&shape, {0.1, 1.3}, 0.4}};
  std::vector<Vec2> x;
  const Statistics s = check_layout("rounded across seam", channel, bodies, x);
  EXPECT_LE(std::abs(s.area_error[0]), 0.01);
}

// The largest distance from the mirror image of a point (about x = mirror_x) to the nearest point, up to dx.
double mirror_mismatch(const std::vector<Vec2>& x, double mirror_x) {
  PointHash<2> hash({-1.0, -1.0}, {2.0 * mirror_x + 1.0, 10.0}, Domain<2>{}, kDx);
  for (const Vec2 p : x) hash.add(p);
  double worst = 0.0;
  for (const Vec2 p : x) {
    double nearest = kDx;
    hash.for_each_within({2.0 * mirror_x - p.x, p.y}, kDx,
                         [&](std::size_t, Vec2 d) { nearest = std::min(nearest, norm(d)); });
    worst = std::max(worst, nearest);
  }
  return worst;
}

// A problem mirror-symmetric about the box's centre line x = W/2 (a shape symmetric about its own axis,
// standing on it) gets a mirror-symmetric layout: the image of every particle is a particle, to 1e-3 dx
// (round-off that the packing's iterations grow: 1e-4 dx for the ellipse, 1e-12 dx for the disk; layers
// sampled from angle 0 and a core filled without regard to the axis were up to 0.6 dx off).
TEST(BodyFittedLayout, IsMirrorSymmetricWhereTheProblemIs) {
  const Domain<2> box{3.0, 3.0};
  const Shape disk = Shape::disk(1.0), ellipse = Shape::ellipse({0.25, 0.5}),
              trapezoid = Shape::polygon({{-0.5, 0.0}, {0.5, 0.0}, {0.25, 0.4}, {-0.25, 0.4}});
  for (const auto& [name, shape] :
       {std::pair{"disk on the axis", &disk}, std::pair{"ellipse on the axis", &ellipse},
        std::pair{"trapezoid on the axis", &trapezoid}}) {
    std::vector<Vec2> x;
    check_layout(name, box, {{shape, {1.5, 1.4}, 0.0}}, x);
    EXPECT_LT(mirror_mismatch(x, 0.5 * box.width), 1e-3 * kDx) << name;
  }
}

// The area comes before the symmetry: an ellipse two spacings thin (the Jeffery case's, b = 2 dx), whose
// mirror-symmetric core cannot reach area / dx^2, keeps its area to within one particle.
TEST(BodyFittedLayout, AThinSymmetricBodyKeepsItsArea) {
  const Domain<2> box{1.0, 1.0};
  const Shape ellipse = Shape::ellipse({4.0 * kDx, 2.0 * kDx});
  std::vector<Vec2> x;
  const Statistics s = check_layout("ellipse 8 x 4 dx", box, {{&ellipse, {0.5, 0.5}, 1.5707963267948966}}, x);
  EXPECT_LE(std::abs(s.area_error[0]) * ellipse.area() / (kDx * kDx), 1.0);
}

TEST(BodyFittedLayout, ThePapersBoxHoldsOneParticlePerDxSquared) {  // its time printed, not tested
  const Domain<2> box{8.0, 24.0};
  const Shape disk = Shape::disk(1.0);
  const std::vector<PlacedShape> bodies{{&disk, {4.0, 16.0}, 0.0}};
  const auto start = std::chrono::steady_clock::now();
  const auto x = body_fitted_positions(box, kDx, kKernel.support(), bodies);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("8 x 24 box, d = 1 disk: %zu particles in %.3f s\n", x.size(), seconds);
  EXPECT_NEAR(static_cast<double>(x.size()), 8.0 * 24.0 / (kDx * kDx), 10.0);
}

}  // namespace
}  // namespace isph
