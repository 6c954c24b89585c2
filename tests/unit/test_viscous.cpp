// The viscous term of Eq. (2)-(3) (notes §4) and its backward-Euler update (notes §10).
//
// Theory, the nested form. G = grad u by Eq. (18), then the corrected divergence of tau = mu (G + G^T).
// For constant mu the continuum value is mu (lap u + grad div u). On the lattice a particle whose support
// and whose neighbours' supports are all interior sees a symmetric support with equal volumes, so Eq. (18)
// is exact for quadratics (the quadratic remainder is even, grad W odd): G is exact and linear, tau is
// linear, and its corrected divergence is exact. On any layout a linear u gives a constant G at every
// interior particle, so with a linear mu the term is (grad mu) . (G + G^T), again to rounding.
//
// Theory, backward Euler. (I - s V) u* = b with s = dt / (rho Re). Against forward Euler, u*_implicit -
// u*_explicit = s^2 V(V b) + O(s^3): halving dt quarters the difference. For the shear mode u = (sin k y, 0)
// (divergence free, no-slip at y = 0 and y = H when k = pi / H) the continuum V is -mu k^2 u, so one step
// damps it by 1 / (1 + s mu k^2) -- the exact value of the implicit update, at any dt -- away from the side
// walls, where no-slip adds a layer of width sqrt(s mu). A particle-scale noise far beyond the explicit
// limit (s mu / h^2 = 50 where the limit is about 0.125) is amplified by forward Euler and not by backward
// Euler, the wall band included.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include "isph/operators/viscous.hpp"
#include "isph/stepping/implicit_viscosity.hpp"
#include "support.hpp"

namespace isph {
namespace {

constexpr double kDetMin = 0.6;  // the default guard

double smoothing_length(const test::Cloud& cloud) { return cloud.support() / 3.0; }  // the quintic's 3h
double eta2(const test::Cloud& cloud) { return 0.01 * std::pow(smoothing_length(cloud), 2); }  // Eq. (20)

double max_norm(const std::vector<Vec2>& u, const std::vector<std::size_t>& at) {
  double m = 0.0;
  for (std::size_t i : at) m = std::max(m, norm(u[i]));
  return m;
}

// V(u) of the given form at every particle of the cloud.
std::vector<Vec2> viscous_term(const test::Cloud& cloud, ViscousOperator form, const std::vector<Vec2>& u,
                               const std::vector<double>& mu, WallBand band = WallBand::pairwise) {
  ViscousTerm term{form, Blending::harmonic, eta2(cloud), band};
  term.find_wall_band(cloud.nb());
  ViscousWorkspace<2> G;
  std::vector<Vec2> out(cloud.size());
  term.apply(cloud.nb(), cloud.correction, u, mu, G, out);
  return out;
}

TEST(NestedViscousTerm, ExactForQuadraticVelocitiesOnTheLatticeInterior) {
  const double res = 12.0, box = 4.0;
  const test::Cloud cloud(test::layout_positions(test::box_case(box, box, res, Layout::lattice)), box, box,
                          1.0 / res, KernelKind::quintic, kDetMin);
  // u = (x^2 + 3xy, 2y^2 - x y): lap u = (2, 4), grad div u = grad(2x + 3y + 4y - x) = (1, 7).
  const auto u = test::sample(cloud.points, [](Vec2 p) {
    return Vec2{p.x * p.x + 3.0 * p.x * p.y, 2.0 * p.y * p.y - p.x * p.y};
  });
  const double mu = 2.5;
  const Vec2 exact = mu * (Vec2{2.0, 4.0} + Vec2{1.0, 7.0});
  const auto V = viscous_term(cloud, ViscousOperator::nested, u, std::vector<double>(cloud.size(), mu));
  const auto deep = cloud.select([&](std::size_t i) { return cloud.wall_distance(i) >= 2.0 * cloud.support(); });
  ASSERT_GT(deep.size(), 100u);
  double worst = 0.0;
  for (std::size_t i : deep) worst = std::max(worst, norm(V[i] - exact) / norm(exact));
  std::cout << "nested term, quadratic u, lattice interior: max relative error " << worst << "\n";
  EXPECT_LT(worst, 1e-9);
}

TEST(NestedViscousTerm, LinearVelocityWithLinearViscosityOnRings) {
  const double res = 12.0, box = 4.0;
  const test::Cloud cloud(
      test::layout_positions(test::box_case(box, box, res, Layout::rings, test::disk({1.7, 2.2}, 1.0))), box,
      box, 1.0 / res, KernelKind::quintic, kDetMin);
  const Mat2 G{0.3, -1.2, 0.7, 0.5};  // u = u0 + G x
  const auto u = test::sample(cloud.points, [&](Vec2 p) { return Vec2{0.1, -0.2} + G * p; });
  const Vec2 grad_mu{0.4, -0.25};
  const auto mu = test::sample(cloud.points, [&](Vec2 p) { return 3.0 + dot(grad_mu, p); });
  const Mat2 strain = G + G.transpose();
  const Vec2 exact = strain * grad_mu;  // (div tau)^m = d_k mu (G + G^T)^{mk}
  const auto V = viscous_term(cloud, ViscousOperator::nested, u, mu);
  const auto deep = cloud.select([&](std::size_t i) { return cloud.wall_distance(i) >= 2.0 * cloud.support(); });
  double worst = 0.0;
  for (std::size_t i : deep) worst = std::max(worst, norm(V[i] - exact) / norm(exact));
  std::cout << "nested term, linear u and mu, rings interior: max relative error " << worst << "\n";
  EXPECT_LT(worst, 1e-9);
}

// The spectrum of V on a small cloud, V assembled column by column: V(e_c) - V(0), the linear part (a
// moving wall makes V affine). The pairwise form is dissipative: every eigenvalue has Re < 0. The nested
// form up to the walls is not: it has growing modes (Re lambda > 0), and they live in the band next to the
// mirrored walls -- the wall instability of small explicit steps (docs/validation.md). With the wall band
// in the pairwise form (the default) no mode grows, for every kind of wall.
struct Spectrum {
  double max_real = 0.0;        // times h^2 / mu
  double min_wall_share = 1.0;  // of the modes growing faster than 0.05 mu / h^2: energy within a support of a wall
  int growing = 0;              // Re lambda h^2 / mu > 1e-3
};

// The walls of the spectrum's 2 x 2 box: all four still, the top one moving, all four slip, or a channel
// periodic in x (on the body-fitted layout: rings do not tile a periodic side).
enum class Walls { still, moving, slip, channel };

Domain<2> walled_box(Walls walls) {
  Domain<2> d{2.0, 2.0};
  for (Side<2>& side : d.sides) side.kind = walls == Walls::slip ? SideKind::slip : SideKind::wall;
  if (walls == Walls::moving) d.sides[top_side].velocity = {1.0, 0.0};
  if (walls == Walls::channel) d.sides[left_side].kind = d.sides[right_side].kind = SideKind::periodic;
  return d;
}

// with_modes: also the eigenvectors, for the wall share (the costly part, slow in a sanitizer build).
// disk_mu: the viscosity of the particles within the central disk (the rest have 1). The paper's ring layout
// unless the layout is given.
Spectrum spectrum(ViscousOperator form, WallBand band, double det_min, bool with_modes, Walls walls = Walls::still,
                  double disk_mu = 1.0, Layout layout = Layout::rings) {
  const double res = 8.0, h = 1.0 / res;
  Model<2> m = test::box_case(2.0, 2.0, res, layout, test::disk({1.0, 1.0}, 1.0));
  m.domain = walled_box(walls);
  const test::Cloud cloud(test::layout_positions(m), m.domain, h, KernelKind::quintic, det_min);
  const std::size_t n = cloud.size();
  std::vector<double> mu(n, 1.0);
  for (std::size_t i = 0; i < n; ++i)
    if (norm(cloud.points.position[i] - Vec2{1.0, 1.0}) < 0.5) mu[i] = disk_mu;
  Eigen::MatrixXd A(2 * n, 2 * n);
  std::vector<Vec2> u(n);
  const auto V0 = viscous_term(cloud, form, u, mu, band);
  for (std::size_t c = 0; c < 2 * n; ++c) {
    std::fill(u.begin(), u.end(), Vec2{});
    (c % 2 == 0 ? u[c / 2].x : u[c / 2].y) = 1.0;
    const auto V = viscous_term(cloud, form, u, mu, band);
    for (std::size_t r = 0; r < n; ++r) {
      A(2 * r, c) = V[r].x - V0[r].x;
      A(2 * r + 1, c) = V[r].y - V0[r].y;
    }
  }
  const double scale = h * h / disk_mu;  // eigenvalues in units of the largest mu / h^2
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, with_modes);
  const Eigen::VectorXcd lambda = solver.eigenvalues();
  const Eigen::MatrixXcd vectors = with_modes ? solver.eigenvectors() : Eigen::MatrixXcd();
  Spectrum s;
  s.max_real = -1e300;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    s.max_real = std::max(s.max_real, lambda[k].real() * scale);
    if (lambda[k].real() * scale < 1e-3) continue;  // above rounding: a growing mode
    ++s.growing;
    if (!with_modes || lambda[k].real() * scale < 0.05) continue;  // the share: on the modes that matter
    double total = 0.0, wall = 0.0;
    for (std::size_t r = 0; r < n; ++r) {
      const double e = std::norm(vectors(2 * r, k)) + std::norm(vectors(2 * r + 1, k));
      total += e;
      if (cloud.wall_distance(r) < cloud.support()) wall += e;
    }
    s.min_wall_share = std::min(s.min_wall_share, wall / total);
  }
  return s;
}

TEST(ViscousSpectrum, PairwiseFormIsDissipative) {
  const Spectrum s = spectrum(ViscousOperator::pairwise, WallBand::pairwise, kDetMin, false);
  std::cout << "pairwise: max Re lambda h^2 / mu = " << s.max_real << "\n";
  EXPECT_LT(s.max_real, 0.0);
}

// The defect the wall band removes, kept as the record of why (numerics.viscous_wall_band = "nested").
TEST(ViscousSpectrum, NestedFormUpToTheWallsGrowsInTheWallBand) {
  const Spectrum s = spectrum(ViscousOperator::nested, WallBand::nested, kDetMin, true);
  std::cout << "nested up to the walls: max Re lambda h^2 / mu = " << s.max_real << ", " << s.growing
            << " growing modes, the least wall-bound with " << s.min_wall_share << " of its energy in the band\n";
  EXPECT_GT(s.growing, 0);
  EXPECT_LT(s.max_real, 0.5);  // measured 0.29
  EXPECT_GT(s.min_wall_share, 0.9);
  // The guard 0.6 against the notes' 0.05: the reason for that default while the band was nested.
  const Spectrum loose = spectrum(ViscousOperator::nested, WallBand::nested, 0.05, false);
  std::cout << "nested up to the walls with det_min = 0.05: max Re lambda h^2 / mu = " << loose.max_real << "\n";
  EXPECT_LT(s.max_real, 0.6 * loose.max_real);  // measured 0.29 against 0.69
}

struct BandCase {
  Walls walls;
  Layout layout;
  double det_min;
  double disk_mu;
  const char* name;
};

class NestedFormWithAPairwiseWallBand : public ::testing::TestWithParam<BandCase> {};

// Every eigenvalue <= 0 (to rounding) for every kind of wall. On the rings the same cases up to the walls
// grow (the defect above); on the body-fitted layout, whose lattice meets the walls in whole rows, they
// barely do (measured +1.8e-4 at most, below the threshold).
TEST_P(NestedFormWithAPairwiseWallBand, HasNoGrowingMode) {
  const BandCase c = GetParam();
  const Spectrum s =
      spectrum(ViscousOperator::nested, WallBand::pairwise, c.det_min, false, c.walls, c.disk_mu, c.layout);
  const Spectrum before =
      spectrum(ViscousOperator::nested, WallBand::nested, c.det_min, false, c.walls, c.disk_mu, c.layout);
  std::cout << c.name << ": max Re lambda h^2 / mu = " << s.max_real << " (" << s.growing
            << " growing modes); nested up to the walls " << before.max_real << " (" << before.growing << ")\n";
  EXPECT_EQ(s.growing, 0);
  EXPECT_LT(s.max_real, 1e-6);
  if (c.layout == Layout::rings) {
    EXPECT_GT(before.growing, 0);  // each ring case had the defect
  }
}

INSTANTIATE_TEST_SUITE_P(
    ViscousSpectrum, NestedFormWithAPairwiseWallBand,
    ::testing::Values(BandCase{Walls::still, Layout::rings, kDetMin, 1.0, "still"},
                      BandCase{Walls::moving, Layout::rings, kDetMin, 1.0, "moving"},
                      BandCase{Walls::slip, Layout::rings, kDetMin, 1.0, "slip"},
                      BandCase{Walls::still, Layout::rings, 0.05, 1.0, "still_det_min_0_05"},
                      BandCase{Walls::still, Layout::rings, kDetMin, 100.0, "still_disk_mu_100"},
                      BandCase{Walls::still, Layout::body_fitted, 0.05, 1.0, "still_body_fitted"},
                      BandCase{Walls::slip, Layout::body_fitted, 0.05, 1.0, "slip_body_fitted"},
                      BandCase{Walls::channel, Layout::body_fitted, 0.05, 1.0, "channel_body_fitted"}),
    [](const auto& info) { return std::string(info.param.name); });

// A box of width x height at d/dx = 8 with uniform mu = 1, rho = 1, Re = 1: s = dt.
struct ImplicitCase {
  ImplicitCase(double width, double height, Layout layout)
      : cloud(test::layout_positions(
                  test::box_case(width, height, 8.0, layout, test::disk({0.5 * width, 0.5 * height}, 1.0))),
              width, height, 1.0 / 8.0, KernelKind::quintic, kDetMin),
        mu(cloud.size(), 1.0) {}

  // Backward Euler from b with s = dt at every particle; u* returned, the report kept.
  std::vector<Vec2> implicit_step(ViscousOperator form, const std::vector<Vec2>& b, double dt,
                                  ViscousPreconditioner preconditioner = ViscousPreconditioner::jacobi) {
    ViscousTerm term{form, Blending::harmonic, eta2(cloud)};
    term.find_wall_band(cloud.nb());
    ViscousWorkspace<2> G;
    std::vector<double> scale(cloud.size(), dt);
    const ImplicitViscosity<2>::Term V = [&](std::vector<Vec2>& v, std::vector<Vec2>& out) {
      term.apply(cloud.nb(), cloud.correction, v, mu, G, out);
    };
    std::vector<Vec2> u = b;
    const double h = smoothing_length(cloud);
    ImplicitViscosity<2> solver(preconditioner, make_operator_bicgstab(1e-10, 1000), h * h, 3000);
    solver.prepare(cloud.nb(), cloud.correction, term, mu, scale);
    report = solver.solve(V, scale, b, u);
    return u;
  }
  std::vector<Vec2> explicit_step(ViscousOperator form, const std::vector<Vec2>& b, double dt) {
    const auto V = viscous_term(cloud, form, b, mu);
    std::vector<Vec2> u(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) u[i] = b[i] + dt * V[i];
    return u;
  }
  std::vector<std::size_t> all() const { return cloud.select([](std::size_t) { return true; }); }

  test::Cloud cloud;
  std::vector<double> mu;
  ViscousSolveReport report;
};

class BackwardEuler : public ::testing::TestWithParam<ViscousOperator> {};

TEST_P(BackwardEuler, SolvesItsEquationAndDiffersFromForwardEulerAtSecondOrder) {
  ImplicitCase c(3.0, 3.0, Layout::rings);
  const double pi = std::numbers::pi;
  const auto b = test::sample(c.cloud.points, [&](Vec2 p) {
    return Vec2{std::sin(pi * p.x / 3.0) * std::sin(pi * p.y / 3.0),
                0.5 * std::sin(2.0 * pi * p.x / 3.0) * std::sin(pi * p.y / 3.0)};
  });
  double difference[2];
  for (int k = 0; k < 2; ++k) {
    const double dt = k == 0 ? 2e-4 : 1e-4;  // s / h^2 = 0.0128 and 0.0064
    const auto u = c.implicit_step(GetParam(), b, dt);
    ASSERT_TRUE(c.report.converged) << c.report.iterations << " iterations, residual " << c.report.residual;
    // The equation itself, with V applied anew: b - (u - s V u).
    const auto Vu = viscous_term(c.cloud, GetParam(), u, c.mu);
    double r2 = 0.0, b2 = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      r2 += norm2(b[i] - (u[i] - dt * Vu[i]));
      b2 += norm2(b[i]);
    }
    EXPECT_LT(std::sqrt(r2 / b2), 1e-9);
    const auto e = c.explicit_step(GetParam(), b, dt);
    double d2 = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) d2 += norm2(u[i] - e[i]);
    difference[k] = std::sqrt(d2);
  }
  const double ratio = difference[0] / difference[1];
  std::cout << "|implicit - explicit| at dt and dt/2: " << difference[0] << ", " << difference[1] << " (ratio "
            << ratio << ")\n";
  EXPECT_GT(difference[1], 0.0);
  EXPECT_NEAR(ratio, 4.0, 0.4);
}

TEST_P(BackwardEuler, DampsAShearModeByTheExactFactor) {
  const double width = 12.0, height = 3.0, pi = std::numbers::pi, k = pi / height;
  ImplicitCase c(width, height, Layout::lattice);
  const auto b = test::sample(c.cloud.points, [&](Vec2 p) { return Vec2{std::sin(k * p.y), 0.0}; });
  const double dt = 1.0 / (k * k);  // s mu k^2 = 1: the mode halves; s / h^2 = 58
  const auto u = c.implicit_step(GetParam(), b, dt);
  ASSERT_TRUE(c.report.converged);
  // Away from the side walls (the no-slip layer is sqrt(s mu) = 0.95 wide) and from the y-walls' band.
  const auto middle = c.cloud.select([&](std::size_t i) {
    const Vec2 p = c.cloud.points.position[i];
    return std::abs(p.x - 0.5 * width) < 1.0 && p.y > 0.5 && p.y < height - 0.5;
  });
  ASSERT_GT(middle.size(), 100u);
  double worst = 0.0, lateral = 0.0;
  for (std::size_t i : middle) {
    worst = std::max(worst, std::abs(u[i].x / b[i].x - 0.5));
    lateral = std::max(lateral, std::abs(u[i].y));
  }
  std::cout << "shear mode after one step at s mu k^2 = 1: max |u/b - 1/2| " << worst << ", max |u_y| "
            << lateral << ", " << c.report.iterations << " iterations\n";
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(lateral, 0.01);
}

// The stiff region is a disk of mu = 100 (the solid of C100A) in fluid of mu = 1. Backward Euler is
// solvable at any step for a dissipative V; the nested form is that with its wall band in the pairwise form
// (ViscousSpectrum above; up to the walls it had growing modes of about +0.3 mu / h^2, and I - s V turned
// singular where s mu reached about 3 h^2 at a wall). The step here is the realistic one: s mu / h^2 = 0.5
// at the walls, 50 in the disk.
TEST_P(BackwardEuler, DampsParticleNoiseThatForwardEulerAmplifies) {
  ImplicitCase c(3.0, 3.0, Layout::rings);
  for (std::size_t i = 0; i < c.cloud.size(); ++i)
    if (norm(c.cloud.points.position[i] - Vec2{1.5, 1.5}) < 0.5) c.mu[i] = 100.0;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::vector<Vec2> b(c.cloud.size());
  for (auto& v : b) v = {noise(gen), noise(gen)};
  const double h = smoothing_length(c.cloud), dt = 0.5 * h * h;
  const auto u = c.implicit_step(GetParam(), b, dt);
  ASSERT_TRUE(c.report.converged) << c.report.iterations << " iterations, residual " << c.report.residual;
  const auto e = c.explicit_step(GetParam(), b, dt);
  // Gains in max norm, away from the walls and in the wall band (where the nested form up to the walls,
  // with its growing modes, gave up to 1 / (1 - s mu lambda) = 1 / (1 - 0.5 * 0.3) = 1.2; measured 1.20;
  // with the pairwise band 0.76).
  const auto inner = c.cloud.interior();
  const auto band = c.cloud.select([&](std::size_t i) { return c.cloud.wall_distance(i) < c.cloud.support(); });
  const double start = max_norm(b, c.all());
  const double implicit_gain = max_norm(u, inner) / start, explicit_gain = max_norm(e, inner) / start;
  const double band_gain = max_norm(u, band) / start;
  std::cout << "noise at s mu / h^2 = 50 in the disk: explicit gain " << explicit_gain << ", implicit gain "
            << implicit_gain << " (wall band " << band_gain << "; " << c.report.iterations << " iterations)\n";
  EXPECT_GT(explicit_gain, 10.0);
  EXPECT_LT(implicit_gain, 1.0);  // nested: 0.92, its two passes barely see particle-scale noise; pairwise 0.5
  EXPECT_LT(band_gain, 1.0);
}

// The preconditioner's matrix is I - s V_pairwise itself: its product with any u is u - s (V(u) - V(0)) of the
// pairwise form, on every kind of wall (a slip wall scales the components differently), with a Dirichlet row
// (s = 0) the identity; each row starts with its diagonal.
TEST(PairwiseStepMatrix, IsTheBackwardEulerOperatorOfThePairwiseForm) {
  Model<2> m = test::box_case(2.0, 2.0, 8.0, Layout::rings, test::disk({1.0, 1.0}, 1.0));
  m.domain = walled_box(Walls::slip);
  m.domain.sides[top_side].kind = SideKind::wall;
  m.domain.sides[top_side].velocity = {0.5, 0.0};
  const test::Cloud cloud(test::layout_positions(m), m.domain, 1.0 / 8.0, KernelKind::quintic, kDetMin);
  const std::size_t n = cloud.size();
  std::vector<double> mu(n, 1.0), scale(n, 0.01);
  for (std::size_t i = 0; i < n; ++i)
    if (norm(cloud.points.position[i] - Vec2{1.0, 1.0}) < 0.5) mu[i] = 100.0;
  scale[7] = 0.0;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> random(-1.0, 1.0);
  std::vector<Vec2> u(n), zero(n);
  for (auto& v : u) v = {random(gen), random(gen)};
  for (const Blending blending : {Blending::harmonic, Blending::arithmetic}) {
    const ViscousTerm term{ViscousOperator::pairwise, blending, eta2(cloud)};
    PairwiseStepMatrix<2> matrix;
    matrix.assemble(cloud.nb(), cloud.correction, term, mu, scale);
    const CsrMatrix& A = matrix.A;
    ASSERT_EQ(A.rows(), static_cast<std::int32_t>(2 * n));
    ViscousWorkspace<2> G;
    std::vector<Vec2> Vu(n), V0(n);
    term.apply(cloud.nb(), cloud.correction, u, mu, G, Vu);
    term.apply(cloud.nb(), cloud.correction, zero, mu, G, V0);
    double worst = 0.0;
    for (std::size_t r = 0; r < 2 * n; ++r) {
      EXPECT_EQ(A.column[static_cast<std::size_t>(A.row_start[r])], static_cast<std::int32_t>(r));
      double Au = 0.0;
      for (auto k = A.row_start[r]; k < A.row_start[r + 1]; ++k) {
        const auto col = static_cast<std::size_t>(A.column[static_cast<std::size_t>(k)]);
        Au += A.value[static_cast<std::size_t>(k)] * (col % 2 == 0 ? u[col / 2].x : u[col / 2].y);
      }
      const std::size_t i = r / 2;
      const double ui = r % 2 == 0 ? u[i].x : u[i].y;
      const double Vi = r % 2 == 0 ? Vu[i].x - V0[i].x : Vu[i].y - V0[i].y;
      worst = std::max(worst, std::abs(Au - (ui - scale[i] * Vi)));
    }
    EXPECT_LT(worst, 1e-12);
    for (auto k = A.row_start[14]; k < A.row_start[16]; ++k)  // the Dirichlet rows of particle 7: identity
      EXPECT_EQ(A.value[static_cast<std::size_t>(k)], k == A.row_start[14] || k == A.row_start[15] ? 1.0 : 0.0);
  }
}

// The stiff block with every row in it (threshold 0) is I - s V itself, for both forms: its product with any
// u is u - s (V(u) - V(0)), the nested form's two-support rows (and its pairwise wall band) included, on
// slip, moving and still walls.
TEST(StiffBlock, WithEveryRowIsTheBackwardEulerOperator) {
  Model<2> m = test::box_case(2.0, 2.0, 8.0, Layout::rings, test::disk({1.0, 1.0}, 1.0));
  m.domain = walled_box(Walls::slip);
  m.domain.sides[top_side].kind = SideKind::wall;
  m.domain.sides[top_side].velocity = {0.5, 0.0};
  m.domain.sides[left_side].kind = SideKind::wall;
  const test::Cloud cloud(test::layout_positions(m), m.domain, 1.0 / 8.0, KernelKind::quintic, kDetMin);
  const std::size_t n = cloud.size();
  std::vector<double> mu(n, 1.0), scale(n, 0.01);
  for (std::size_t i = 0; i < n; ++i)
    if (norm(cloud.points.position[i] - Vec2{1.0, 1.0}) < 0.5) mu[i] = 100.0;
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> random(-1.0, 1.0);
  std::vector<Vec2> u(n), zero(n);
  for (auto& v : u) v = {random(gen), random(gen)};
  for (const ViscousOperator form : {ViscousOperator::nested, ViscousOperator::pairwise}) {
    ViscousTerm term{form, Blending::harmonic, eta2(cloud)};
    term.find_wall_band(cloud.nb());
    StiffBlock<2> block;
    block.assemble(cloud.nb(), cloud.correction, term, mu, scale, 0.0, n);
    ASSERT_TRUE(block.usable());
    ASSERT_EQ(block.members().size(), n);
    Eigen::VectorXd x(2 * n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 v = u[static_cast<std::size_t>(block.members()[k])];
      x[2 * k] = v.x;
      x[2 * k + 1] = v.y;
    }
    const Eigen::VectorXd Ax = block.matrix() * x;
    ViscousWorkspace<2> G;
    std::vector<Vec2> Vu(n), V0(n);
    term.apply(cloud.nb(), cloud.correction, u, mu, G, Vu);
    term.apply(cloud.nb(), cloud.correction, zero, mu, G, V0);
    double worst = 0.0, size = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(block.members()[k]);
      const Vec2 expected = u[i] - scale[i] * (Vu[i] - V0[i]);
      worst = std::max(worst, norm(Vec2{Ax[2 * k], Ax[2 * k + 1]} - expected));
      size = std::max(size, norm(expected));
    }
    std::cout << (form == ViscousOperator::nested ? "nested" : "pairwise") << ": max |A u - (u - s V u)| = " << worst
              << " of " << size << ", " << block.matrix().nonZeros() / (2 * n) << " entries a row\n";
    EXPECT_LT(worst, 1e-12 * size);
  }
}

// The block takes at most its size, the stiffest rows first: of a disk of mu = 100 in fluid that is itself
// stiff, the rows that see the disk; rows tied at the cut are all left out, so a uniformly stiff box (a
// fluid at low Re) gets no block at all, not a huge one.
TEST(StiffBlock, HoldsAtMostItsSizeTheStiffestRowsFirst) {
  const test::Cloud cloud(test::layout_positions(test::box_case(2.0, 2.0, 8.0, Layout::rings,
                                                                test::disk({1.0, 1.0}, 1.0))),
                          2.0, 2.0, 1.0 / 8.0, KernelKind::quintic, kDetMin);
  const std::size_t n = cloud.size();
  const double h2 = std::pow(smoothing_length(cloud), 2);
  std::vector<double> mu(n, 1.0), scale(n, 10.0 * h2);  // s mu / h^2 = 10 in the fluid
  std::size_t disk = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (norm(cloud.points.position[i] - Vec2{1.0, 1.0}) < 0.5) {
      mu[i] = 100.0;
      ++disk;
    }
  ViscousTerm term{ViscousOperator::nested, Blending::harmonic, eta2(cloud)};
  term.find_wall_band(cloud.nb());
  StiffBlock<2> block;
  block.assemble(cloud.nb(), cloud.correction, term, mu, scale, h2, n);
  EXPECT_EQ(block.members().size(), n);  // every row is stiff
  block.assemble(cloud.nb(), cloud.correction, term, mu, scale, h2, n / 2);
  ASSERT_TRUE(block.usable());
  EXPECT_LE(block.members().size(), n / 2);
  EXPECT_GT(block.members().size(), disk);  // the disk and its shell
  for (const auto i : block.members()) {  // each sees the disk's viscosity
    double mu_max = 0.0;
    for (auto k = cloud.list.begin(static_cast<std::size_t>(i)); k < cloud.list.end(static_cast<std::size_t>(i)); ++k)
      mu_max = std::max(mu_max, mu[static_cast<std::size_t>(cloud.points.parent[cloud.list.index[k]])]);
    EXPECT_EQ(mu_max, 100.0);
  }
  std::fill(mu.begin(), mu.end(), 1.0);
  block.assemble(cloud.nb(), cloud.correction, term, mu, scale, h2, n / 2);
  EXPECT_TRUE(block.members().empty());
  EXPECT_FALSE(block.usable());
}

// The implicit solve of the nested form reaches the same u* with every preconditioner, and with the stiff
// block its iteration count does not grow with the viscosity ratio: a disk of mu = M in fluid of mu = 1 at
// the realistic step s / h^2 = 0.5 (s mu / h^2 = 0.5 M in the disk).
TEST(BackwardEulerPreconditioners, AgreeAndTheStiffBlockKeepsTheIterationsFlatInTheViscosityRatio) {
  int first = 0;
  for (const double M : {10.0, 100.0, 1000.0}) {
    ImplicitCase c(3.0, 3.0, Layout::rings);
    for (std::size_t i = 0; i < c.cloud.size(); ++i)
      if (norm(c.cloud.points.position[i] - Vec2{1.5, 1.5}) < 0.5) c.mu[i] = M;
    const double pi = std::numbers::pi;
    const auto b = test::sample(c.cloud.points, [&](Vec2 p) {
      return Vec2{std::sin(pi * p.x / 3.0) * std::sin(pi * p.y / 3.0), 0.5 * std::sin(2.0 * pi * p.y / 3.0)};
    });
    const double h = smoothing_length(c.cloud), dt = 0.5 * h * h;
    const auto block = c.implicit_step(ViscousOperator::nested, b, dt, ViscousPreconditioner::stiff_block);
    ASSERT_TRUE(c.report.converged) << c.report.iterations << " iterations, residual " << c.report.residual;
    const int block_iterations = c.report.iterations;
    // The equation itself, with V applied anew: |b - (u - s V u)| / |b|, the solve's tolerance 1e-10.
    const auto Vu = viscous_term(c.cloud, ViscousOperator::nested, block, c.mu);
    double r2 = 0.0, bb = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      r2 += norm2(b[i] - (block[i] - dt * Vu[i]));
      bb += norm2(b[i]);
    }
    EXPECT_LT(std::sqrt(r2 / bb), 1e-9);
    std::cout << "M = " << M << ": BiCGSTAB iterations, stiff-block " << block_iterations;
    for (const auto other : {ViscousPreconditioner::jacobi, ViscousPreconditioner::amg}) {
      const auto u = c.implicit_step(ViscousOperator::nested, b, dt, other);
      std::cout << (other == ViscousPreconditioner::jacobi ? ", jacobi " : ", amg ") << c.report.iterations
                << (c.report.converged ? "" : " (not converged)");
      if (!c.report.converged) continue;
      double d2 = 0.0, b2 = 0.0;
      for (std::size_t i = 0; i < b.size(); ++i) {
        d2 += norm2(u[i] - block[i]);
        b2 += norm2(b[i]);
      }
      EXPECT_LT(std::sqrt(d2 / b2), 1e-8);
      EXPECT_LT(block_iterations, c.report.iterations);
    }
    std::cout << "\n";
    if (first == 0) first = block_iterations;
    EXPECT_LE(block_iterations, first + 5);
  }
}

INSTANTIATE_TEST_SUITE_P(Forms, BackwardEuler, ::testing::Values(ViscousOperator::nested, ViscousOperator::pairwise),
                         [](const auto& info) {
                           return info.param == ViscousOperator::nested ? std::string("nested")
                                                                        : std::string("pairwise");
                         });

}  // namespace
}  // namespace isph
