// The smoothing kernels (notes §4): normalisation in 2D, dW the derivative of W, compact support, positivity,
// the antisymmetry of grad_i W_ij as the neighbour list stores it, and the run-time Kernel wrapper.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "support.hpp"

namespace isph {
namespace {

template <class K>
constexpr KernelKind kind_of();
template <>
constexpr KernelKind kind_of<QuinticSpline<2>>() {
  return KernelKind::quintic;
}
template <>
constexpr KernelKind kind_of<CubicSpline<2>>() {
  return KernelKind::cubic;
}
template <>
constexpr KernelKind kind_of<WendlandC2<2>>() {
  return KernelKind::wendland_c2;
}

// Smoothing lengths: a unit one, a typical dx = 1/12, and one that is not a round number.
const std::vector<double> kLengths{1.0, 1.0 / 12.0, 0.37};

template <class K>
class KernelTest : public ::testing::Test {};
using KernelTypes = ::testing::Types<QuinticSpline<2>, CubicSpline<2>, WendlandC2<2>>;
TYPED_TEST_SUITE(KernelTest, KernelTypes);

// Composite Simpson rule of 2 pi r W(r) over [0, support], with a node on every multiple of h (the kernels
// are polynomials between those), so that its error is O(step^4 max|d^4 (rW)/dr^4|): observed 2e-12
// (quintic), 7e-12 (cubic), 1e-11 (Wendland) at 400 intervals per h, for every h.
template <class K>
double integral_2d(const K& k) {
  const int per_h = 400;
  const int n = static_cast<int>(std::lround(k.support() / k.h)) * per_h;
  const double step = k.support() / n;
  auto f = [&](double r) { return 2.0 * std::numbers::pi * r * k.W(r); };
  double sum = f(0.0) + f(k.support());
  for (int m = 1; m < n; ++m) sum += (m % 2 == 1 ? 4.0 : 2.0) * f(m * step);
  return sum * step / 3.0;
}

// Radii spread over the whole support, avoiding r = 0.
template <class K>
std::vector<double> radii_inside(const K& k, int count = 97) {
  std::vector<double> r;
  for (int m = 1; m < count; ++m) r.push_back(k.support() * m / count);
  return r;
}

TYPED_TEST(KernelTest, IntegratesToOneOverThePlane) {
  for (double h : kLengths) {
    const TypeParam k{h};
    // The quadrature is accurate to ~1e-11; 1e-6 leaves room only for an exact normalisation constant.
    EXPECT_NEAR(integral_2d(k), 1.0, 1e-6) << "h = " << h;
  }
}

TYPED_TEST(KernelTest, DerivativeMatchesFiniteDifferences) {
  for (double h : kLengths) {
    const TypeParam k{h};
    const double delta = 1e-5 * h;
    // Central differences: error delta^2/6 |W'''| ~ 1e-10 sigma/h, plus rounding eps W/delta ~ 1e-11 sigma/h
    // (the kernels are at least C2, so the jumps of W''' at the knots keep that bound); 1e-7 of the largest
    // |W'| catches any wrong coefficient or sign. Observed: 2e-10 (quintic, Wendland), 9e-11 (cubic).
    double scale = 0.0;
    for (double r : radii_inside(k)) scale = std::max(scale, std::abs(k.dW(r)));
    for (double r : radii_inside(k)) {
      const double fd = (k.W(r + delta) - k.W(r - delta)) / (2.0 * delta);
      EXPECT_NEAR(k.dW(r), fd, 1e-7 * scale) << "h = " << h << ", r/h = " << r / h;
    }
    EXPECT_EQ(k.dW(0.0), 0.0) << "a smooth radial kernel has W'(0) = 0";
  }
}

TYPED_TEST(KernelTest, VanishesAtAndBeyondTheSupportAndIsPositiveInside) {
  for (double h : kLengths) {
    const TypeParam k{h};
    const double s = k.support();
    // At r = support, q = r/h may be off the knot by one ulp: (1e-16)^3 relative at worst (cubic), so 1e-30.
    // Observed: exactly 0, except the quintic at h = 0.37 (q = 3 - 1 ulp): W = 6e-79.
    EXPECT_LE(std::abs(k.W(s)), 1e-30 * k.W(0.0)) << "h = " << h;
    EXPECT_LE(std::abs(k.dW(s)), 1e-30 * k.W(0.0) / h) << "h = " << h;
    for (double beyond : {1.0 + 1e-9, 1.01, 1.5, 3.0, 100.0}) {
      EXPECT_EQ(k.W(beyond * s), 0.0) << "h = " << h << ", r = " << beyond << " support";
      EXPECT_EQ(k.dW(beyond * s), 0.0) << "h = " << h << ", r = " << beyond << " support";
    }
    EXPECT_GT(k.W(0.0), 0.0);
    for (double r : radii_inside(k)) {
      EXPECT_GT(k.W(r), 0.0) << "h = " << h << ", r/h = " << r / h;
      EXPECT_LT(k.dW(r), 0.0) << "W decreases with r: h = " << h << ", r/h = " << r / h;
    }
    EXPECT_GT(k.W((1.0 - 1e-3) * s), 0.0);
  }
}

TYPED_TEST(KernelTest, RuntimeWrapperGivesTheConcreteValues) {
  for (double h : kLengths) {
    const TypeParam k{h};
    const Kernel<2> wrapped(kind_of<TypeParam>(), h);
    EXPECT_EQ(wrapped.support(), k.support());
    for (double r : radii_inside(k, 31)) {
      EXPECT_EQ(wrapped.W(r), k.W(r)) << "r = " << r;
      EXPECT_EQ(wrapped.dW(r), k.dW(r)) << "r = " << r;
    }
    wrapped.visit([&](const auto& inner) {
      EXPECT_TRUE((std::is_same_v<std::decay_t<decltype(inner)>, TypeParam>));
      EXPECT_EQ(inner.h, h);
    });
  }
}

// grad_i W_ij as stored in the neighbour list: W'(r) r_ij / r, hence antisymmetric in (i, j) with W
// symmetric, pointing from i towards j (W' < 0), and equal to the gradient of W(|x_i - x_j|) in x_i.
TYPED_TEST(KernelTest, PairGradientIsAntisymmetric) {
  const double h = 0.1, width = 1.0, height = 1.0;
  const Kernel<2> kernel(kind_of<TypeParam>(), h);
  const TypeParam k{h};
  Points<2> points = test::real_points(test::random_points(200, {0.0, 0.0}, {width, height}, 7));  // no images
  CellGrid<2> grid;
  test::reset_grid(grid, width, height, kernel.support());
  NeighbourList<2> list;
  list.build(points, kernel, grid);

  auto entry = [&](std::size_t i, std::int32_t j) -> std::int64_t {
    for (auto e = list.begin(i); e < list.end(i); ++e)
      if (list.index[e] == j) return e;
    return -1;
  };
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < points.n_real; ++i) {
    for (auto e = list.begin(i); e < list.end(i); ++e) {
      const auto j = list.index[e];
      if (j == static_cast<std::int32_t>(i)) {
        EXPECT_EQ(list.gradient[e].x, 0.0);
        EXPECT_EQ(list.gradient[e].y, 0.0);
        continue;
      }
      const auto back = entry(static_cast<std::size_t>(j), static_cast<std::int32_t>(i));
      ASSERT_GE(back, 0) << "pair (" << i << ", " << j << ") is not symmetric";
      // The same r enters both rows (|x_i - x_j| is computed from negated differences): bitwise equal.
      EXPECT_EQ(list.W[back], list.W[e]);
      EXPECT_EQ(list.gradient[back].x, -list.gradient[e].x);
      EXPECT_EQ(list.gradient[back].y, -list.gradient[e].y);
      const Vec2 rij = points.position[i] - points.position[j];
      EXPECT_LT(dot(list.gradient[e], rij), 0.0) << "grad_i W_ij must point from i towards j";
      // Central differences of W(|x_i + d - x_j|) in x_i: error ~ delta^2 |W'''|, rounding eps W / delta.
      const double delta = 1e-6 * h;
      auto w_at = [&](Vec2 d) { return k.W(norm(rij + d)); };
      const Vec2 fd{(w_at({delta, 0.0}) - w_at({-delta, 0.0})) / (2.0 * delta),
                    (w_at({0.0, delta}) - w_at({0.0, -delta})) / (2.0 * delta)};
      const double tol = 1e-6 * k.norm / h;
      EXPECT_NEAR(list.gradient[e].x, fd.x, tol);
      EXPECT_NEAR(list.gradient[e].y, fd.y, tol);
      ++pairs;
    }
  }
  EXPECT_GT(pairs, 1000u) << "the test needs many pairs";
}

}  // namespace
}  // namespace isph
