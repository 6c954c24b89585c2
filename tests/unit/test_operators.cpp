// The corrected operators of Eq. (18) and the PPE Laplacian of Eq. (20) (notes §4) on a square lattice and
// on the concentric-ring layout, in the interior and next to a mirrored wall.
//
// Theory, Eq. (18). With b^l = sum_j V_j (f_j - f_i) dW/dx^l and a^{kl} = sum_j V_j (x_j - x_i)^k dW/dx^l, a
// linear field f = f_0 + g.x gives b = g a exactly, on any point set, so Eq. (18) returns g to rounding
// (1e-10 relative leaves 10^5 ulps for sums of ~100 terms of size |g|). Next to a mirrored wall the images
// carry their parent's value, so the identity holds only for fields that are even about the wall (they take
// at the image position the value the parent carries): near x = 0 that is a field of y alone. A vector image
// carries S u = -u (wall), so a velocity odd about the wall, u = x v, is exact there.
//
// Theory, Eq. (20). For a quadratic, f_i - f_j = g_i.r_ij - (1/2) r_ij^T H r_ij, so
//   lap_h f_i = g_i . m_i + 8/(2 + tr a) sum_j V_j (1/2) r^T H r (-W'/r) r^2/(r^2 + eta^2),
// with m_i = 8/(2 + tr a) sum_j V_j grad W_ij r^2/(r^2 + eta^2) (a zeroth kernel moment). Eq. (20) has no
// first-order correction: m_i = 0 only on a symmetric support (lattice), on rings it is O(disorder / h). The
// second term is (8/(2 + tr a)) (H : a*) / 2 with a* the tensor weighted by r^2/(r^2 + eta^2); it is tr H if
// a = I and eta = 0, and eta^2 = 0.01 h^2 lowers it by about eta^2 <1/r^2> (continuum estimate for the
// quintic at h = dx: 0.97%). So: 1% for quadratics on the lattice (interior and mirrored walls), 1% for the
// isotropic quadratic centred at the particle (g_i = 0) on the ring interior, and, checked to rounding, the
// identities above, which show where the rings' larger errors come from (m_i; the anisotropy of a; the
// half-empty band next to the walls).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include "isph/operators/operators.hpp"
#include "support.hpp"

namespace isph {
namespace {

constexpr double kBox = 4.0, kResolution = 12.0, kDetMin = 0.05;
constexpr double kH = 1.0 / kResolution, kEta2 = 0.01 * kH * kH;

// The two layouts of notes §2 in a 4 x 4 box: a lattice, and rings about a disk of diameter 1 placed off
// centre so that the clipped rings meet the walls at several curvatures. All particles are plain points.
std::vector<Vec2> layout(Layout kind) {
  return test::layout_positions(test::box_case(kBox, kBox, kResolution, kind, test::disk({1.7, 2.2}, 1.0)));
}

struct LayoutCase {
  const char* name;
  Layout kind;
};
const LayoutCase kLayouts[] = {{"lattice", Layout::lattice}, {"rings", Layout::rings}};

// Eq. (20): lap f_i = sum_j w_ij (f_i - f_j), images carrying their parent's value.
double laplacian(const test::Cloud& cloud, const std::vector<double>& f, std::size_t i, double eta2) {
  const Neighbourhood<2> nb = cloud.nb();
  double lap = 0.0;
  for (auto k = cloud.list.begin(i); k < cloud.list.end(i); ++k)
    lap += laplacian_weight(nb, cloud.correction, i, k, eta2) *
           (f[i] - f[cloud.points.parent[cloud.list.index[k]]]);
  return lap;
}

// max(worst, e) that keeps a NaN (std::max would drop it and let a broken operator pass).
double worse(double worst, double e) { return e <= worst ? worst : e; }

// Largest |grad f_i - g| / |g| over the particles `at`, for the linear field f = f0 + g.x.
double linear_gradient_error(const test::Cloud& cloud, const std::vector<std::size_t>& at, double f0,
                             Vec2 g) {
  const auto f = test::sample(cloud.points, [&](Vec2 x) { return f0 + dot(g, x); });
  double worst = 0.0;
  for (std::size_t i : at)
    worst = worse(worst, norm(gradient(cloud.nb(), cloud.correction, f, i) - g) / norm(g));
  return worst;
}

// Largest |grad u_i - G| / |G| over `at`, for the linear velocity u = u0 + G x.
double linear_vector_gradient_error(const test::Cloud& cloud, const std::vector<std::size_t>& at, Vec2 u0,
                                    const Mat2& G) {
  const auto u = test::sample(cloud.points, [&](Vec2 x) { return u0 + G * x; });
  double worst = 0.0;
  for (std::size_t i : at)
    worst = worse(worst, test::max_abs_entry(vector_gradient(cloud.nb(), cloud.correction, u, i) - G) /
                             test::max_abs_entry(G));
  return worst;
}

// Largest |lap f_i - exact| / scale over `at`, for a field f(x).
template <class F>
double laplacian_error(const test::Cloud& cloud, const std::vector<std::size_t>& at, F&& f, double exact,
                       double scale, double eta2) {
  const auto values = test::sample(cloud.points, f);
  double worst = 0.0;
  for (std::size_t i : at) worst = worse(worst, std::abs(laplacian(cloud, values, i, eta2) - exact) / scale);
  return worst;
}

// The same for a quadratic centred at each particle, q_i(x) = (1/2)(x - x_i)^T H (x - x_i), whose gradient
// vanishes at x_i; exact value tr H. Only for particles without images in their support.
// Fills q_i over row i of `values` (the entries Eq. (20) reads at i).
void fill_local_quadratic(const test::Cloud& cloud, std::size_t i, const Mat2& H,
                          std::vector<double>& values) {
  const Vec2 xi = cloud.points.position[i];
  for (auto k = cloud.list.begin(i); k < cloud.list.end(i); ++k) {
    const Vec2 d = cloud.points.position[cloud.list.index[k]] - xi;
    values[cloud.list.index[k]] = 0.5 * dot(d, H * d);
  }
}

double local_laplacian_error(const test::Cloud& cloud, const std::vector<std::size_t>& at, const Mat2& H,
                             double scale, double eta2) {
  std::vector<double> values(cloud.size());
  double worst = 0.0;
  for (std::size_t i : at) {
    fill_local_quadratic(cloud, i, H, values);
    worst = worse(worst, std::abs(laplacian(cloud, values, i, eta2) - H.trace()) / scale);
  }
  return worst;
}

// Hessians of |x|^2, x^2 and xy.
const Mat2 kRadial{2.0, 0.0, 0.0, 2.0}, kAlongX{2.0, 0.0, 0.0, 0.0}, kSaddle{0.0, 1.0, 1.0, 0.0};

// Particles next to the wall x = 0 (images through it in their support) but clear of the other walls.
std::vector<std::size_t> next_to_left_wall(const test::Cloud& cloud) {
  const double s = cloud.support();
  return cloud.select([&](std::size_t i) {
    const Vec2 p = cloud.points.position[i];
    return p.x < s && p.y >= s && p.y <= kBox - s;
  });
}
// Particles in the support of both x = 0 and y = 0 (wall and corner images).
std::vector<std::size_t> in_bottom_left_corner(const test::Cloud& cloud) {
  const double s = cloud.support();
  return cloud.select(
      [&](std::size_t i) { return cloud.points.position[i].x < s && cloud.points.position[i].y < s; });
}

// One cloud per layout, shared by the tests below (they only read it).
const test::Cloud& cloud_of(Layout kind) {
  static const test::Cloud lattice(layout(Layout::lattice), kBox, kBox, kH);
  static const test::Cloud rings(layout(Layout::rings), kBox, kBox, kH);
  return kind == Layout::lattice ? lattice : rings;
}

class Operators : public ::testing::TestWithParam<LayoutCase> {
 protected:
  const test::Cloud& cloud_ = cloud_of(GetParam().kind);
};

// Observed max relative errors: see the printed line (all near 1e-15).
TEST_P(Operators, CorrectedGradientIsExactForLinearFields) {
  const auto interior = cloud_.interior(), wall = next_to_left_wall(cloud_);
  ASSERT_GT(interior.size(), 1000u);
  ASSERT_GT(wall.size(), 50u);
  const double general = linear_gradient_error(cloud_, interior, 3.0, {0.7, -1.3});
  const double along_y = linear_gradient_error(cloud_, interior, -1.0, {0.0, 2.0});
  // Even about x = 0: a field of y alone (the image at (-x, y) carries the value that belongs there).
  const double at_wall = linear_gradient_error(cloud_, wall, 3.0, {0.0, -1.3});
  std::cout << "[ " << GetParam().name << " ] Eq. (18) linear fields, max rel. error: interior " << general
            << ", " << along_y << "; next to x = 0 " << at_wall << "\n";
  EXPECT_LT(general, 1e-10);
  EXPECT_LT(along_y, 1e-10);
  EXPECT_LT(at_wall, 1e-10);
}

TEST_P(Operators, CorrectedGradientSeesTheMirrorOfAFieldOddAboutTheWall) {
  // f = x is odd about x = 0, the image carries +x_parent instead of -x_parent: the mirror imposes df/dn = 0,
  // so the gradient must be wrong at the wall. This shows the exactness above is not vacuous.
  const auto wall = next_to_left_wall(cloud_);
  const double odd = linear_gradient_error(cloud_, wall, 0.0, {1.0, 0.0});
  std::cout << "[ " << GetParam().name << " ] f = x next to x = 0 (odd, mirrored as even): max rel. error "
            << odd << "\n";
  EXPECT_GT(odd, 0.1);
}

TEST_P(Operators, VectorGradientIsExactForLinearVelocities) {
  const auto interior = cloud_.interior(), wall = next_to_left_wall(cloud_);
  const Mat2 G{0.4, -1.1, 2.3, -0.4};
  const double inside = linear_vector_gradient_error(cloud_, interior, {0.5, -0.2}, G);
  // Odd about x = 0 (images carry -u): u = x v, a shear along the wall plus a normal stretch.
  const double at_wall = linear_vector_gradient_error(cloud_, wall, {0.0, 0.0}, Mat2{0.6, 0.0, -1.7, 0.0});
  std::cout << "[ " << GetParam().name << " ] Eq. (18) linear velocity, max rel. error: interior " << inside
            << ", next to x = 0 " << at_wall << "\n";
  EXPECT_LT(inside, 1e-10);
  EXPECT_LT(at_wall, 1e-10);
  // The divergence is its trace.
  const auto u = test::sample(cloud_.points, [&](Vec2 x) { return Vec2{0.5, -0.2} + G * x; });
  for (std::size_t i : interior)
    EXPECT_NEAR(divergence(cloud_.nb(), cloud_.correction, u, i), G.trace(), 1e-10);
}

// ---- Eq. (20) on the lattice

// Fields centred in the box; exact values 4, 2 and 0 (xy measured against the scale 2).
// Observed: 0.65% (the eta bias), 0.65%, 1e-13.
TEST(LatticeLaplacian, QuadraticsWithinOnePercentInTheInterior) {
  const test::Cloud& cloud = cloud_of(Layout::lattice);
  const auto interior = cloud.interior();
  const Vec2 c{0.5 * kBox, 0.5 * kBox};
  const double radial = laplacian_error(
      cloud, interior, [&](Vec2 x) { return norm2(x - c); }, 4.0, 4.0, kEta2);
  const double along_x = laplacian_error(
      cloud, interior, [&](Vec2 x) { return (x.x - c.x) * (x.x - c.x); }, 2.0, 2.0, kEta2);
  const double saddle = laplacian_error(
      cloud, interior, [&](Vec2 x) { return (x.x - c.x) * (x.y - c.y); }, 0.0, 2.0, kEta2);
  std::cout << "lattice interior, Eq. (20) max rel. error: |x|^2 " << radial << ", x^2 " << along_x << ", xy "
            << saddle << "\n";
  EXPECT_LT(radial, 0.01);
  EXPECT_LT(along_x, 0.01);
  EXPECT_LT(saddle, 0.01);
}

// With eta -> 0 what is left is the lattice quadrature error of a (|a - I| ~ 7e-4, so 8 tr a/(2 + tr a) is
// 4 (1 + 3.7e-4)): observed 3.7e-4. With eta^2 = 0.01 h^2: 0.65%, below the continuum estimate 0.97%.
TEST(LatticeLaplacian, TheOnePercentIsTheEtaBias) {
  const test::Cloud& cloud = cloud_of(Layout::lattice);
  const auto interior = cloud.interior();
  auto radial = [](Vec2 x) { return norm2(x - Vec2{2.0, 2.0}); };
  const double no_eta = laplacian_error(cloud, interior, radial, 4.0, 4.0, 1e-12 * kH * kH);
  const double with_eta = laplacian_error(cloud, interior, radial, 4.0, 4.0, kEta2);
  std::cout << "lattice |x|^2: eta -> 0 " << no_eta << ", eta^2 = 0.01 h^2 " << with_eta << "\n";
  EXPECT_LT(no_eta, 1e-3);
  EXPECT_GT(with_eta, 0.003);
  EXPECT_LT(with_eta, 0.01);
}

// Next to the walls x = 0 and y = 0, fields even about them: |x|^2 -> 4, x^2 -> 2, y^2 -> 2; the images at
// (-x, y), (x, -y), (-x, -y) carry exactly these fields' values. The mirrored lattice continues the lattice,
// so the error is the interior one. Observed 0.65% for each.
TEST(LatticeLaplacian, EvenQuadraticsWithinOnePercentNextToMirroredWalls) {
  const test::Cloud& cloud = cloud_of(Layout::lattice);
  const auto wall = next_to_left_wall(cloud), corner = in_bottom_left_corner(cloud);
  ASSERT_GT(wall.size(), 50u);
  ASSERT_GT(corner.size(), 5u);
  auto r2 = [](Vec2 x) { return norm2(x); };
  auto x2 = [](Vec2 x) { return x.x * x.x; };
  auto y2 = [](Vec2 x) { return x.y * x.y; };
  const double wall_r2 = laplacian_error(cloud, wall, r2, 4.0, 4.0, kEta2);
  const double wall_x2 = laplacian_error(cloud, wall, x2, 2.0, 2.0, kEta2);
  const double corner_r2 = laplacian_error(cloud, corner, r2, 4.0, 4.0, kEta2);
  const double corner_y2 = laplacian_error(cloud, corner, y2, 2.0, 2.0, kEta2);
  std::cout << "lattice next to walls, Eq. (20) max rel. error: wall |x|^2 " << wall_r2 << ", x^2 " << wall_x2
            << "; corner |x|^2 " << corner_r2 << ", y^2 " << corner_y2 << "\n";
  EXPECT_LT(wall_r2, 0.01);
  EXPECT_LT(wall_x2, 0.01);
  EXPECT_LT(corner_r2, 0.01);
  EXPECT_LT(corner_y2, 0.01);
}

// ---- Eq. (20) on rings

// Eq. (20) of the local quadratic q_i as the theory at the top predicts it: (8/(2 + tr a)) (H : a*) / 2,
// a*_kl = sum_j V_j (-r^k) dW/dx^l r^2/(r^2 + eta^2), summed over the row as it is (images included).
double predicted_local_laplacian(const test::Cloud& cloud, std::size_t i, const Mat2& H, double eta2) {
  const Neighbourhood<2> nb = cloud.nb();
  Mat2 a_star;
  for (auto k = cloud.list.begin(i); k < cloud.list.end(i); ++k) {
    const auto j = cloud.list.index[k];
    const Vec2 rij = nb.r_ij(i, j);
    a_star += (nb.volume(j) * norm2(rij) / (norm2(rij) + eta2)) * Mat2::outer(-rij, cloud.list.gradient[k]);
  }
  const double contraction = H(0, 0) * a_star(0, 0) + H(0, 1) * a_star(0, 1) + H(1, 0) * a_star(1, 0) + H(1, 1) * a_star(1, 1);
  return cloud.correction.laplacian_factor[i] * 0.5 * contraction;
}

// Quadratics centred at each particle (g_i = 0): only the second-order part, which is exactly the prediction
// above (checked to rounding, sums of ~100 terms of size 1). Eq. (20) normalises only the trace of a, so the
// isotropic |x - x_i|^2 is within the eta bias while x^2 and xy see the anisotropy of a on rings. Observed
// max rel. error, bulk (beyond 3h from the ring centre) / core (within 3h, rings of 3, 9, 16 particles):
// |x|^2 0.76% / 2.2%, x^2 1.8% / 4.3%, xy 0.71% / 3.6% (against the scale 2).
TEST(RingsLaplacian, LocalQuadraticsInTheInterior) {
  const test::Cloud& cloud = cloud_of(Layout::rings);
  const Vec2 centre{1.7, 2.2};
  std::vector<std::size_t> bulk, core;
  for (std::size_t i : cloud.interior())
    (norm(cloud.points.position[i] - centre) < cloud.support() ? core : bulk).push_back(i);
  ASSERT_GT(core.size(), 20u);
  for (const Mat2& H : {kRadial, kAlongX, kSaddle}) {
    const double scale = H.trace() > 0.0 ? H.trace() : 2.0;  // xy: against the scale 2
    const double e_bulk = local_laplacian_error(cloud, bulk, H, scale, kEta2);
    const double e_core = local_laplacian_error(cloud, core, H, scale, kEta2);
    std::cout << "rings interior, Eq. (20) of (x - x_i)^T H (x - x_i) / 2, H = [" << H(0, 0) << " " << H(0, 1)
              << "; " << H(1, 0) << " " << H(1, 1) << "]: max rel. error bulk " << e_bulk << ", core " << e_core
              << "\n";
    std::vector<double> q(cloud.size());
    for (std::size_t i : cloud.interior()) {
      fill_local_quadratic(cloud, i, H, q);
      ASSERT_NEAR(laplacian(cloud, q, i, kEta2), predicted_local_laplacian(cloud, i, H, kEta2), 1e-10);
    }
    if (H(0, 0) == H(1, 1) && H(0, 1) == 0.0) {  // isotropic: the 1% of the PPE
      EXPECT_LT(e_bulk, 0.01);
      EXPECT_LT(e_core, 0.03);
    } else {  // the anisotropy of a on this layout
      EXPECT_LT(e_bulk, 0.025);
      EXPECT_LT(e_core, 0.05);
    }
  }
}

// A linear field: Eq. (20) returns g . m_i (see the top), computed here independently from the kernel
// gradients, to rounding. On the lattice m_i = 0 (symmetric supports); on rings |m_i| reaches ~1/h x 0.09,
// which is why a quadratic centred in the box (|g| up to 5.7) is off by up to 65% at ring-interior particles.
// (Subtracting r_ij . grad f_i with the corrected gradient of Eq. (18) would bring that to 2%.)
// Both layouts assert the identity lap_h f_i = g . m_i to rounding (sums of ~100 terms of size |g|/h:
// observed h |lap_h f_i - g . m_i| <= 1.2e-14 lattice, 1.9e-14 rings) and, for the quadratic q = |x - c|^2,
// the split of the theory at the top: lap_h q_i = g_i . m_i + lap_h of the local quadratic |x - x_i|^2 (g_i =
// 2 (x_i - c)), to rounding as well (observed residual x h <= 3.1e-14). Measured bounds, asserted with a
// margin: on the lattice h |m_i| <= 6e-15 (bound 1e-10) and the quadratic within the eta bias, 0.65% (bound
// 1%); on rings max h |m_i| = 0.090 (asserted in [0.03, 0.12]: the m_i term is there, O(disorder / h), and
// bounded), max h |lap_h f_i| / |g| = 0.083 (asserted <= max h |m_i|, the Cauchy-Schwarz bound that follows
// from the identity, and <= 0.12), and the quadratic's 65% error (asserted in [0.3, 0.8]) is all m_i: what is
// left, lap_h q_i - g_i . m_i - 4, is the local quadratic's error, within the 3% of
// RingsLaplacian.LocalQuadraticsInTheInterior (observed 2.2%).
TEST_P(Operators, LaplacianOfALinearFieldIsItsZerothMomentTerm) {
  const auto interior = cloud_.interior();
  const Vec2 g{0.8, -0.6};
  const auto f = test::sample(cloud_.points, [&](Vec2 x) { return 1.0 + dot(g, x); });
  const Vec2 c{0.5 * kBox, 0.5 * kBox};
  const auto q = test::sample(cloud_.points, [&](Vec2 x) { return norm2(x - c); });
  std::vector<double> local(cloud_.size());
  const Neighbourhood<2> nb = cloud_.nb();
  double m_max = 0.0, lap_max = 0.0, identity_residual = 0.0, split_residual = 0.0, local_error = 0.0;
  for (std::size_t i : interior) {
    Vec2 m;
    for (auto k = cloud_.list.begin(i); k < cloud_.list.end(i); ++k) {
      const double r2 = norm2(nb.r_ij(i, cloud_.list.index[k]));
      m += (nb.volume(cloud_.list.index[k]) * r2 / (r2 + kEta2)) * cloud_.list.gradient[k];
    }
    m = cloud_.correction.laplacian_factor[i] * m;
    m_max = std::max(m_max, norm(m) * kH);
    const double lap = laplacian(cloud_, f, i, kEta2);
    lap_max = worse(lap_max, std::abs(lap) * kH / norm(g));
    identity_residual = worse(identity_residual, std::abs(lap - dot(g, m)) * kH);
    // Sums of ~100 terms of size 1/h: rounding ~1e-14 / h.
    ASSERT_NEAR(lap, dot(g, m), 1e-10 / kH) << "particle " << i;
    // The quadratic centred in the box: its gradient at x_i times m_i, plus the local quadratic's Laplacian.
    const Vec2 gi = 2.0 * (cloud_.points.position[i] - c);
    fill_local_quadratic(cloud_, i, kRadial, local);
    const double lap_local = laplacian(cloud_, local, i, kEta2);
    const double lap_q = laplacian(cloud_, q, i, kEta2);
    split_residual = worse(split_residual, std::abs(lap_q - dot(gi, m) - lap_local) * kH);
    ASSERT_NEAR(lap_q, dot(gi, m) + lap_local, 1e-10 / kH) << "particle " << i;
    local_error = worse(local_error, std::abs(lap_local - 4.0) / 4.0);
  }
  const double global = laplacian_error(
      cloud_, interior, [&](Vec2 x) { return norm2(x - c); }, 4.0, 4.0, kEta2);
  std::cout << "[ " << GetParam().name << " ] interior: max h |m_i| " << m_max << ", max h |lap f_i| / |g| "
            << lap_max << "; h |lap f_i - g . m_i| <= " << identity_residual
            << "; Eq. (20) of |x - (2, 2)|^2, max rel. error " << global
            << ", of which the local quadratic's " << local_error << " (split residual x h " << split_residual
            << ")\n";
  EXPECT_LE(lap_max, m_max * (1.0 + 1e-12) + 1e-12);  // |g . m| <= |g| |m|
  EXPECT_LT(local_error, 0.03);
  if (GetParam().kind == Layout::lattice) {
    EXPECT_LT(m_max, 1e-10);
    EXPECT_LT(lap_max, 1e-10);
    EXPECT_LT(global, 0.01);
  } else {
    EXPECT_GT(m_max, 0.03) << "rings: the zeroth moment of Eq. (20) is expected not to vanish";
    EXPECT_LT(m_max, 0.12);
    EXPECT_LT(lap_max, 0.12);
    EXPECT_GT(global, 0.3);
    EXPECT_LT(global, 0.8);
  }
}

// Next to a wall on rings, the initial layout leaves a half-empty band (notes §2) and a departs from I. The
// tangential local quadratic (y - y_i)^2 is even about x = 0 (so its images carry the right values) with zero
// gradient at x_i: Eq. (20) gives the prediction above, with the images in a*; checked to rounding, which
// also checks the images' values. Exact would be 2; observed up to 40% off in the band (tr a in [1.35, 2.11])
// and the interior's 0.7% three spacings in. The lattice (above) shows that the walls themselves cost
// nothing.
TEST(RingsLaplacian, NextToAWallItIsSetByTheCorrectiveTensor) {
  const test::Cloud& cloud = cloud_of(Layout::rings);
  const auto wall = next_to_left_wall(cloud);
  ASSERT_GT(wall.size(), 50u);
  const Mat2 H{0.0, 0.0, 0.0, 2.0};
  double worst = 0.0, trace_min = 1e300, trace_max = 0.0;
  for (std::size_t i : wall) {
    const double yi = cloud.points.position[i].y;
    const auto q = test::sample(cloud.points, [&](Vec2 x) { return (x.y - yi) * (x.y - yi); });
    const double lap = laplacian(cloud, q, i, kEta2);
    ASSERT_NEAR(lap, predicted_local_laplacian(cloud, i, H, kEta2), 1e-10) << "particle " << i;
    worst = worse(worst, std::abs(lap - 2.0) / 2.0);
    const double tr = corrective_tensor(cloud.nb(), i).trace();
    trace_min = std::min(trace_min, tr);
    trace_max = std::max(trace_max, tr);
  }
  std::cout << "rings next to x = 0: Eq. (20) of (y - y_i)^2, max rel. error " << worst << "; tr a in ["
            << trace_min << ", " << trace_max << "]\n";
  EXPECT_GT(worst, 0.01) << "the half-empty band of the initial ring layout is expected to show";
}

// ---- The corrective tensor

// On the lattice the mirrored images continue the lattice, so every support is a full lattice support, walls
// included: a -> I and psi -> 1/dx^2. The lattice sums are a quadrature of the radial kernel's moments, whose
// error falls fast with h/dx. Observed |a - I|: 7.3e-4 at h = dx, 1.5e-6 at h = 1.5 dx; |psi dx^2 - 1|:
// 6.3e-5 and 1.6e-4.
TEST(CorrectiveTensor, TendsToIdentityOnTheLattice) {
  auto deviations = [](double h_over_dx) {
    const test::Cloud cloud(layout(Layout::lattice), kBox, kBox, h_over_dx * kH);
    double a_error = 0.0, psi_error = 0.0, factor_error = 0.0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      a_error = worse(a_error, test::max_abs_entry(corrective_tensor(cloud.nb(), i) - Mat2::identity()));
      psi_error = worse(psi_error, std::abs(cloud.psi[i] * kH * kH - 1.0));
      factor_error = worse(factor_error, std::abs(cloud.correction.laplacian_factor[i] - 2.0));
    }
    std::cout << "lattice h/dx = " << h_over_dx << ": max |a - I| " << a_error << ", max |psi dx^2 - 1| "
              << psi_error << ", max |8/(2 + tr a) - 2| " << factor_error << "\n";
    return std::tuple{a_error, psi_error, factor_error};
  };
  const auto [a1, psi1, factor1] = deviations(1.0);
  EXPECT_LT(a1, 2e-3);
  EXPECT_LT(psi1, 1e-3);
  EXPECT_LT(factor1, 2e-3);
  const auto [a15, psi15, factor15] = deviations(1.5);
  EXPECT_LT(a15, 1e-4);
  EXPECT_LT(a15, a1);
  EXPECT_LT(psi15, 1e-3);
  (void)factor15;
}

// On rings the tensor departs from I but stays clear of the guard det a < 0.05: observed min det 0.94 in the
// interior, 0.16 in the half-empty band next to the walls. A support that holds only the particle itself
// (a = 0) falls back to a = I, with the Laplacian factor 8 / (2 + 2) = 2.
TEST(CorrectiveTensor, StaysRegularOnRingsAndFallsBackToIdentityWhenSingular) {
  const test::Cloud& cloud = cloud_of(Layout::rings);
  double det_interior = 1e300, det_all = 1e300;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double det = corrective_tensor(cloud.nb(), i).det();
    det_all = std::min(det_all, det);
    if (cloud.wall_distance(i) >= cloud.support()) det_interior = std::min(det_interior, det);
  }
  std::cout << "rings: min det a " << det_interior << " (interior), " << det_all << " (all)\n";
  EXPECT_GT(det_interior, 0.9);
  EXPECT_GT(det_all, 2.0 * kDetMin);

  const test::Cloud lone({{1.0, 1.0}, {3.0, 3.0}}, kBox, kBox, kH, KernelKind::quintic, kDetMin);
  for (std::size_t i = 0; i < lone.size(); ++i) {
    EXPECT_EQ(test::max_abs_entry(lone.correction.a_inverse[i] - Mat2::identity()), 0.0);
    EXPECT_EQ(lone.correction.laplacian_factor[i], 2.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, Operators, ::testing::ValuesIn(kLayouts),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace isph
