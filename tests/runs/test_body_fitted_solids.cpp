// The body-fitted 3D layout of the solids other than spheres (particles/body_fitted_solids.hpp; spheres take
// their shells, test_sphere_layout.cpp) at D/dx = 10, what the issue ("Bodies in three dimensions") asks of
// it: the solid's points stand for the body's volume (N dx^3 within 0.5 %), no two points closer than
// 0.75 dx, and the number density of every particle within 3 % of the cubic lattice's psi_0; for each kind of
// solid alone, two bodies 1.5 dx apart and a body across a periodic seam. psi is
// measured as the solver's first step sees it: the quintic kernel at the case's h, summed over the real
// points and their images through the walls (mirrored) and the periodic sides (shifted), the self term
// included; psi_0 = lattice_number_density of that kernel.
// With the runs (label "run") rather than the unit tests: the five layouts take about 80 s in the release
// build, too long for the sanitizers' debug build that runs the unit tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "isph/boundaries/points.hpp"
#include "isph/boundaries/walls.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/particles/layout.hpp"
#include "isph/particles/point_hash.hpp"

namespace isph {
namespace {

constexpr double kResolution = 10.0;  // D/dx

Model<3> box(Vec3 size, std::vector<BodySpec<3>> bodies) {
  Model<3> m;
  m.domain.width = size.x;
  m.domain.height = size.y;
  m.domain.depth = size.z;
  m.numerics.resolution = kResolution;
  m.numerics.layout = Layout::body_fitted;
  m.bodies = std::move(bodies);
  return m;
}

// An ellipsoid of semi-axes 0.5, 0.35, 0.25 (largest diameter D = 1), turned about (1, 1, 0) by 0.4 rad.
BodySpec<3> ellipsoid(Vec3 centre) {
  BodySpec<3> b;
  b.shape = SolidKind::ellipsoid;
  b.semi_axes = {0.5, 0.35, 0.25};
  b.center = centre;
  b.orientation = {1.0, 1.0, 0.0, 0.4};
  return b;
}

struct Measures {
  std::vector<double> volume_error;  // N_b dx^3 / volume - 1, per body
  double closest = 1e300;            // in dx
  double psi_min = 1e300, psi_max = 0.0;  // psi / psi_0 over every particle
  double seconds = 0.0;              // of make_layout
};

Measures measure(const Model<3>& m) {
  const auto start = std::chrono::steady_clock::now();
  const ParticleSet<3> p = make_layout(m);
  Measures out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double dx = m.dx();
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const auto n = std::count(p.phase.begin(), p.phase.end(), static_cast<std::int32_t>(b));
    out.volume_error.push_back(static_cast<double>(n) * dx * dx * dx / shape_of(m.bodies[b], b).volume() - 1.0);
  }
  const QuinticSpline<3> kernel(m.h());
  const double support = kernel.support(), psi_0 = lattice_number_density(kernel, dx);
  Points<3> points;
  points.reset(p.position);
  MirrorBox<3>(m.domain).add_images(points, support);
  const Vec3 lo = filled<3>(-support), hi{m.domain.width + support, m.domain.height + support, m.domain.depth + support};
  PointHash<3> hash(lo, hi, Domain<3>{}, support);
  for (const Vec3 x : points.position) hash.add(x);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double psi = 0.0;
    hash.for_each_within(p.position[i], support, [&](std::size_t j, Vec3 d) {
      psi += kernel.W(norm(d));
      if (j != i) out.closest = std::min(out.closest, norm(d) / dx);
    });
    out.psi_min = std::min(out.psi_min, psi / psi_0);
    out.psi_max = std::max(out.psi_max, psi / psi_0);
  }
  return out;
}

void expect_holds(const Model<3>& model, const char* what) {
  const Measures m = measure(model);
  std::cout << what << ": solid volume error";
  for (double e : m.volume_error) std::cout << " " << 100.0 * e << " %";
  std::cout << ", closest pair " << m.closest << " dx, psi / psi_0 " << m.psi_min << " - " << m.psi_max << " ("
            << m.seconds << " s)\n";
  for (double e : m.volume_error) EXPECT_LE(std::abs(e), 0.005) << what;
  EXPECT_GE(m.closest, 0.75) << what;
  EXPECT_GE(m.psi_min, 0.97) << what;
  EXPECT_LE(m.psi_max, 1.03) << what;
}

TEST(BodyFittedSolids, AnEllipsoidTurnedOnAndOffTheLattice) {
  expect_holds(box({2.6, 2.6, 2.6}, {ellipsoid({1.3, 1.3, 1.3})}), "ellipsoid 1 x 0.7 x 0.5, turned");
  expect_holds(box({2.6, 2.6, 2.6}, {ellipsoid({1.27, 1.334, 1.318})}), "the same off the lattice");
}

TEST(BodyFittedSolids, ABoxWithRoundedEdgesTurned) {
  BodySpec<3> b;
  b.shape = SolidKind::box;
  b.size = {1.0, 0.6, 0.8};
  b.corner_radius = 0.1;
  b.center = {1.3, 1.3, 1.3};
  b.orientation = {0.0, 1.0, 1.0, 0.3};
  expect_holds(box({2.6, 2.6, 2.6}, {b}), "box 1 x 0.6 x 0.8, corners 0.1, turned");
}

TEST(BodyFittedSolids, ACylinderTurned) {
  BodySpec<3> b;
  b.shape = SolidKind::cylinder;
  b.diameter = 0.8;
  b.length = 1.0;
  b.center = {1.3, 1.3, 1.3};
  b.orientation = {1.0, 0.0, 0.0, 0.5};
  expect_holds(box({2.6, 2.6, 2.6}, {b}), "cylinder d 0.8 x l 1, turned");
}

TEST(BodyFittedSolids, TwoBodiesOneAndAHalfSpacingsApart) {
  // Two unturned ellipsoids along x, their tips 1.5 dx apart.
  const double gap = 1.5 / kResolution;
  BodySpec<3> a = ellipsoid({1.3, 1.3, 1.3}), b = ellipsoid({2.3 + gap, 1.3, 1.3});
  a.orientation = b.orientation = {0.0, 0.0, 1.0, 0.0};
  expect_holds(box({3.8, 2.6, 2.6}, {a, b}), "two ellipsoids 1.5 dx apart");
}

TEST(BodyFittedSolids, ABodyAcrossAPeriodicSeam) {
  Model<3> m = box({2.6, 2.6, 2.6}, {ellipsoid({0.07, 1.31, 1.3})});
  m.domain.sides[left_side].kind = m.domain.sides[right_side].kind = SideKind::periodic;
  expect_holds(m, "ellipsoid across the periodic seam in x");
}

}  // namespace
}  // namespace isph
