// The dimension-templated core in 3D: kernels normalised in 3D, the images of a box of six sides (faces,
// edges, corners) and the neighbour search against brute force with wall and periodic axes, and the corrected
// operators of Eq. (18) and (20) on a cubic lattice in the interior, next to every face, edge and corner of a
// walled box, and across periodic seams. The theory of each tolerance is that of test_kernels.cpp and
// test_operators.cpp, which check the same identities in 2D.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "isph/boundaries/points.hpp"
#include "isph/boundaries/walls.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/neighbours/cell_grid.hpp"
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/operators/operators.hpp"
#include "isph/operators/viscous.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/pressure/ppe.hpp"
#include "isph/stepping/implicit_viscosity.hpp"

namespace isph {
namespace {

using V = Vec<3>;

// ---- Kernels ---------------------------------------------------------------------------------------------

// Composite Simpson rule of 4 pi r^2 W(r) over [0, support], a node on every multiple of h (the kernels are
// polynomials between those): its error is O(step^4), about 1e-11 at 400 intervals per h.
template <class K>
double integral_3d(const K& k) {
  const int n = static_cast<int>(std::lround(k.support() / k.h)) * 400;
  const double step = k.support() / n;
  auto f = [&](double r) { return 4.0 * std::numbers::pi * r * r * k.W(r); };
  double sum = f(0.0) + f(k.support());
  for (int m = 1; m < n; ++m) sum += (m % 2 == 1 ? 4.0 : 2.0) * f(m * step);
  return sum * step / 3.0;
}

TEST(Kernels3d, IntegrateToOneOverSpace) {
  for (double h : {1.0, 1.0 / 12.0, 0.37}) {
    for (KernelKind kind : {KernelKind::quintic, KernelKind::cubic, KernelKind::wendland_c2}) {
      Kernel<3>(kind, h).visit([&](const auto& k) {
        EXPECT_NEAR(integral_3d(k), 1.0, 1e-6) << "h = " << h << ", kernel " << static_cast<int>(kind);
      });
      // The 2D and 3D kernels differ only by their normalisation: W_3(r) / W_2(r) = sigma_3 / (sigma_2 h).
      const Kernel<2> k2(kind, h);
      const Kernel<3> k3(kind, h);
      EXPECT_DOUBLE_EQ(k3.support(), k2.support());
      EXPECT_NEAR(k3.W(0.3 * h) / k2.W(0.3 * h), k3.W(1.1 * h) / k2.W(1.1 * h), 1e-12 * k3.W(0.3 * h) / k2.W(0.3 * h));
    }
  }
}

// On a cubic lattice of spacing dx = h, sum_j W_ij dx^3 is 1 to the lattice's quadrature error (a smooth
// kernel sampled on a lattice: observed -2.0e-5 quintic, -2.8e-5 cubic, +3.4e-2 Wendland C2 at h = dx, whose
// support of 2h holds few points), and sum_j grad W_ij vanishes by symmetry to rounding.
TEST(Kernels3d, LatticeSumsAreOneAndZero) {
  const double dx = 0.1;
  const struct {
    KernelKind kind;
    double tolerance;
  } cases[] = {{KernelKind::quintic, 1e-4}, {KernelKind::cubic, 1e-4}, {KernelKind::wendland_c2, 5e-2}};
  for (const auto& c : cases) {
    const Kernel<3> k(c.kind, dx);
    std::cout << "kernel " << static_cast<int>(c.kind) << ": lattice sum - 1 = "
              << lattice_number_density(k, dx) * dx * dx * dx - 1.0 << "\n";
    EXPECT_NEAR(lattice_number_density(k, dx) * dx * dx * dx, 1.0, c.tolerance) << static_cast<int>(c.kind);
    const int n = static_cast<int>(std::ceil(k.support() / dx));
    V grad;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = -n; l <= n; ++l) {
          const V r{dx * i, dx * j, dx * l};
          const double d = norm(r);
          if (d > 0.0) grad += (k.dW(d) / d) * r;
        }
    EXPECT_LT(norm(grad), 1e-12 * std::abs(k.dW(k.support() / 3.0)));
  }
}

// ---- Images and neighbours -------------------------------------------------------------------------------

constexpr double kL = 1.0, kH = 0.1;  // quintic support 0.3: a box of three supports and more each way

std::vector<V> random_points(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, kL);
  std::vector<V> out(n);
  for (auto& p : out) p = {u(gen), u(gen), u(gen)};
  return out;
}

Domain<3> box(bool periodic_x, bool periodic_z) {
  Domain<3> d(kL, kL, kL);
  if (periodic_x) d.sides[left_side].kind = d.sides[right_side].kind = SideKind::periodic;
  if (periodic_z) d.sides[front_side].kind = d.sides[back_side].kind = SideKind::periodic;
  return d;
}

// Particles in a box with their images and neighbour rows, as Simulation builds them.
struct Cloud3 {
  Cloud3(const std::vector<V>& real, const Domain<3>& d, double h = kH, double det_min = 0.05)
      : walls(d), kernel(KernelKind::quintic, h) {
    points.reset(real);
    walls.add_images(points, kernel.support());
    const double s = kernel.support();
    grid.reset(filled<3>(-s), make_vec<3>([&](int k) { return d.length(k) + s; }), s);
    list.build(points, kernel, grid);
    psi.assign(points.n_real, 0.0);
    for (std::size_t i = 0; i < points.n_real; ++i) psi[i] = number_density(nb(), i);
    point_volumes(points, psi, volumes);
    compute_correction(nb(), det_min, correction);
  }
  Neighbourhood<3> nb() const { return {list, points, psi, volumes}; }

  MirrorBox<3> walls;
  Kernel<3> kernel;
  Points<3> points;
  CellGrid<3> grid;
  NeighbourList<3> list;
  std::vector<double> psi, volumes;
  Correction<3> correction;
};

using Key = std::tuple<std::int32_t, double, double, double>;  // parent and position

// Every point a particle can see through the sides by brute force: along each axis the particle itself, its
// mirror images in both walls (wall axis) or its copies one period away (periodic axis), in every
// combination; those within the support of `at`.
std::set<Key> brute_force_neighbours(const std::vector<V>& real, const Domain<3>& d, V at, double support) {
  std::set<Key> out;
  for (std::size_t j = 0; j < real.size(); ++j) {
    std::array<std::array<double, 3>, 3> along;
    for (int k = 0; k < 3; ++k) {
      const double v = real[j][k], L = d.length(k);
      along[k] = d.periodic(k) ? std::array<double, 3>{v, v - L, v + L} : std::array<double, 3>{v, -v, 2.0 * L - v};
    }
    for (double x : along[0])
      for (double y : along[1])
        for (double z : along[2])
          if (norm(at - V{x, y, z}) < support) out.insert({static_cast<std::int32_t>(j), x, y, z});
  }
  return out;
}

void expect_rows_match_brute_force(const Domain<3>& d) {
  const auto real = random_points(700, 5);
  const Cloud3 cloud(real, d);
  const QuinticSpline<3> k{kH};
  const double support = k.support();
  std::size_t images_seen = 0;
  for (std::size_t i = 0; i < real.size(); ++i) {
    std::set<Key> got;
    for (auto e = cloud.list.begin(i); e < cloud.list.end(i); ++e) {
      const auto j = cloud.list.index[e];
      const V p = cloud.points.position[j];
      got.insert({cloud.points.parent[j], p.x, p.y, p.z});
      images_seen += j >= static_cast<std::int32_t>(real.size());
      // The stored kernel values are those of the pair's distance.
      const V rij = cloud.points.position[i] - p;
      const double r = norm(rij);
      EXPECT_FLOAT_EQ(cloud.list.W[e], static_cast<float>(k.W(r)));  // stored in single precision in 3D
      EXPECT_FLOAT_EQ(cloud.list.gradient[e], static_cast<float>(r > 0.0 ? k.dW(r) / r : 0.0));
    }
    ASSERT_EQ(got, brute_force_neighbours(real, d, real[i], support)) << "row " << i;
  }
  EXPECT_GT(images_seen, 1000u);
}

TEST(Images3d, RowsHoldEveryImageThroughFacesEdgesAndCornersOfAWalledBox) {
  expect_rows_match_brute_force(box(false, false));
}

TEST(Images3d, RowsHoldEveryCopyAcrossPeriodicSeamsBesideWalls) {
  expect_rows_match_brute_force(box(true, true));
}

// A point next to three walls has 7 images: 3 through the faces, 3 through the edges, 1 through the corner,
// with u' = S u + b composed side by side: still no-slip walls give S = -1 through a face, +1 through an
// edge, -1 through the corner; a lid moving along x at the top composes its offset 2 u_w symmetrically.
TEST(Images3d, ACornerPointHasSevenImagesWithComposedVelocityMaps) {
  Domain<3> d(kL, kL, kL);
  d.sides[top_side].velocity = {1.0, 0.0, 0.0};
  Points<3> points;
  points.reset({{0.05, 0.96, 0.02}});
  MirrorBox<3>(d).add_images(points, 0.3);
  ASSERT_EQ(points.n_images(), 7u);
  const V u{0.3, -0.7, 0.2};
  const std::vector<V> field{u};
  const V faces[] = {{-0.05, 0.96, 0.02}, {0.05, 1.04, 0.02}, {0.05, 0.96, -0.02}};
  for (std::size_t m = 0; m < points.n_images(); ++m) {
    const std::size_t j = points.n_real + m;
    const V p = points.position[j];
    int crossed = 0;
    for (int k = 0; k < 3; ++k) crossed += p[k] != points.position[0][k];
    const V s = points.velocity_scale[j];
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s[k], crossed % 2 == 1 ? -1.0 : 1.0) << "image " << m;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(points.reflect[j][k], p[k] != points.position[0][k] ? -1.0 : 1.0);
    const bool through_top = p.y > kL;
    if (crossed == 1) {
      EXPECT_TRUE(std::find_if(std::begin(faces), std::end(faces), [&](V f) { return norm(f - p) < 1e-15; }) !=
                  std::end(faces));
      // The lid's face image: u' = 2 u_w - u.
      const V expected = through_top ? V{2.0 - u.x, -u.y, -u.z} : -u;
      EXPECT_LT(norm(points.velocity_at(field, j) - expected), 1e-15) << "face image " << m;
    }
    if (!through_top) {
      EXPECT_EQ(norm(points.velocity_offset[j]), 0.0) << "image " << m;
    }
  }
  EXPECT_TRUE(points.affine);
}

// The cell grid of a 3D box bins every point into the cell of its coordinates, x fastest, and the block of
// 3^3 cells about a point holds every point within one cell side of it.
TEST(CellGrid3d, BlockHoldsEveryPointWithinTheSearchRadius) {
  const auto real = random_points(2000, 9);
  CellGrid<3> grid;
  grid.reset({0.0, 0.0, 0.0}, {kL, kL, kL}, 0.15);
  grid.bin(real);
  EXPECT_EQ(grid.cells(0) * grid.cells(1) * grid.cells(2), 6 * 6 * 6);
  for (std::size_t i = 0; i < real.size(); i += 37) {
    std::set<std::int32_t> near;
    grid.for_each_near(real[i], [&](std::int32_t j) { near.insert(j); });
    for (std::size_t j = 0; j < real.size(); ++j)
      if (norm(real[i] - real[j]) < 0.15) {
        EXPECT_TRUE(near.count(static_cast<std::int32_t>(j))) << i << " " << j;
      }
  }
}

// ---- Operators on a cubic lattice ------------------------------------------------------------------------

// The cubic lattice of spacing dx in [0, kL]^3, the first layer dx/2 from each side: mirrored in a wall it is
// a full lattice, shifted across a periodic seam likewise.
std::vector<V> cubic_lattice(double dx, double length = kL) {
  const int n = static_cast<int>(std::lround(length / dx));
  std::vector<V> out;
  for (int l = 0; l < n; ++l)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) out.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx});
  return out;
}

constexpr double kDx = 1.0 / 12.0, kEta2 = 0.01 * kDx * kDx;

// Which sides lie within the support of p: bit 2k for the low side of axis k, 2k + 1 for the high side.
unsigned sides_near(V p, double support) {
  unsigned s = 0;
  for (int k = 0; k < 3; ++k) {
    if (p[k] < support) s |= 1u << (2 * k);
    if (p[k] > kL - support) s |= 1u << (2 * k + 1);
  }
  return s;
}

// Eq. (18) on a walled box. Images carry their parent's value, so the identity grad f = g holds for a linear
// field even about every wall near the particle, f = g . x with g_k = 0 along the axes of those walls: the full
// gradient in the interior, two components next to a face, one next to an edge (test_operators.cpp, theory).
TEST(Operators3d, CorrectedGradientIsExactForLinearFieldsNextToEveryFaceEdgeAndCorner) {
  const auto real = cubic_lattice(kDx);
  const Cloud3 cloud(real, box(false, false), kDx);
  const double support = cloud.kernel.support();
  const V g_full{0.7, -1.3, 2.1};
  std::set<unsigned> kinds_seen;
  for (std::size_t i = 0; i < real.size(); ++i) {
    const unsigned near = sides_near(real[i], support);
    kinds_seen.insert(near);
    V g = g_full;
    for (int k = 0; k < 3; ++k)
      if (near & (3u << (2 * k))) g[k] = 0.0;
    std::vector<double> f(real.size());
    for (std::size_t j = 0; j < real.size(); ++j) f[j] = 0.4 + dot(g, real[j]);
    const V got = gradient(cloud.nb(), cloud.correction, f, i);
    ASSERT_LT(norm(got - g), 1e-10 * norm(g_full)) << "particle " << i << ", sides near " << near;
  }
  EXPECT_EQ(kinds_seen.size(), 27u) << "interior, 6 faces, 12 edges and 8 corners";
}

// Eq. (20) of a quadratic even about the walls near particle i, f = sum_k (x_k - w_k)^2 with w_k the nearer
// wall (exact Laplacian 6): on a full or mirrored lattice the first-order moment vanishes and the error is the
// eta bias, eta^2 <1/r^2> (test_operators.cpp, theory): observed 0.51% at every particle, as 1% bounds it in 2D.
TEST(Operators3d, LaplacianOfQuadraticsNextToEveryFaceEdgeAndCornerIsWithinTheEtaBias) {
  const auto real = cubic_lattice(kDx);
  const Cloud3 cloud(real, box(false, false), kDx);
  const auto nb = cloud.nb();
  double worst = 0.0, mean_interior = 0.0;
  int interior = 0;
  for (std::size_t i = 0; i < real.size(); ++i) {
    V wall;
    for (int k = 0; k < 3; ++k) wall[k] = real[i][k] < 0.5 * kL ? 0.0 : kL;
    auto f = [&](std::int32_t j) {
      const V d = real[cloud.points.parent[j]] - wall;
      return dot(d, d);
    };
    double lap = 0.0;
    for (auto k = cloud.list.begin(i); k < cloud.list.end(i); ++k)
      lap += laplacian_weight(nb, cloud.correction, i, k, kEta2) *
             (f(static_cast<std::int32_t>(i)) - f(cloud.list.index[k]));
    const double e = std::abs(lap - 6.0) / 6.0;
    worst = e <= worst ? worst : e;
    if (sides_near(real[i], cloud.kernel.support()) == 0) {
      mean_interior += e;
      ++interior;
    }
  }
  ASSERT_GT(interior, 100);
  std::cout << "3D lattice, Eq. (20) of even quadratics: max rel. error " << worst << ", interior mean "
            << mean_interior / interior << "\n";
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(mean_interior / interior, 1e-4) << "the eta bias is there: eta = 0 would make it exact";
}

// Across periodic seams a row holds copies of the far side's particles; a field given at each row entry by
// its own position (a local field, as test_operators.cpp's local quadratics) sees a full lattice there: the
// gradient of a linear field exact to rounding, and the Laplacian of |x - x_i|^2 within the eta bias, the same
// at the seam as in the middle.
TEST(Operators3d, OperatorsAcrossPeriodicSeamsAreThoseOfTheInterior) {
  Domain<3> d(kL, kL, kL);
  for (Side<3>& s : d.sides) s.kind = SideKind::periodic;
  const auto real = cubic_lattice(kDx);
  const Cloud3 cloud(real, d, kDx);
  const auto nb = cloud.nb();
  const V g{0.7, -1.3, 2.1};
  std::vector<double> f(real.size()), q(real.size());
  double lap_at_seam = 0.0, lap_inside = 0.0;
  for (std::size_t i = 0; i < real.size(); ++i) {
    const V xi = real[i];
    for (auto k = cloud.list.begin(i); k < cloud.list.end(i); ++k) {
      const auto j = cloud.list.index[k];
      const V dj = cloud.points.position[j] - xi;
      f[cloud.points.parent[j]] = dot(g, cloud.points.position[j]);
      q[cloud.points.parent[j]] = dot(dj, dj);
    }
    ASSERT_LT(norm(gradient(nb, cloud.correction, f, i) - g), 1e-10 * norm(g)) << "particle " << i;
    double lap = 0.0;
    for (auto k = cloud.list.begin(i); k < cloud.list.end(i); ++k)
      lap += laplacian_weight(nb, cloud.correction, i, k, kEta2) * (q[i] - q[cloud.points.parent[cloud.list.index[k]]]);
    EXPECT_NEAR(lap, 6.0, 0.01 * 6.0) << "particle " << i;
    if (i == 0) lap_at_seam = lap;  // the corner particle: images through every seam
    if (sides_near(xi, cloud.kernel.support()) == 0) lap_inside = lap;
  }
  EXPECT_NEAR(lap_at_seam, lap_inside, 1e-10);
}

// ---- The pressure Poisson equation on a 3D manufactured solution ------------------------------------------

// As test_pressure.cpp in 2D: on a lattice that fills a walled box the images continue it, so A = -L acts on
// the even extension of p and p = cos(pi x) cos(pi y) cos(pi z) (dp/dn = 0 on every side) is an eigenvector,
// A p = lambda_h p, lambda_h -> lambda = 3 pi^2. Solving A x = lambda p with the pinned row 0 gives
// (lambda / lambda_h)(p - p_k): second order in h as eta -> 0 (a negligible eta^2 = 1e-12 h^2 stands for it).
struct Manufactured3d {
  double error;
  SolveReport report;
};

Manufactured3d solve_manufactured_3d(double resolution, double eta2_over_h2) {
  const double h = 1.0 / resolution, pi = std::numbers::pi, lambda = 3.0 * pi * pi;
  const auto real = cubic_lattice(h);
  const Cloud3 cloud(real, box(false, false), h);
  const std::vector<double> rho(real.size(), 1.0);
  const auto pinned = static_cast<std::int32_t>(real.size() / 2);
  PressureSystem ppe;
  ppe.assemble(cloud.nb(), cloud.correction, rho, eta2_over_h2 * h * h, pinned);
  auto exact = [&](V x) { return std::cos(pi * x.x) * std::cos(pi * x.y) * std::cos(pi * x.z); };
  const auto n = static_cast<Eigen::Index>(real.size());
  Vector b(n), x = Vector::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = lambda * exact(real[i]);
  b[pinned] = 0.0;
  Manufactured3d out{0.0, make_linear_solver(LinearSolverKind::bicgstab_ilut, 1e-11, 5000)->solve(ppe.matrix(), b, x)};
  for (Eigen::Index i = 0; i < n; ++i)
    out.error = std::max(out.error, std::abs(x[i] - (exact(real[i]) - exact(real[pinned]))));
  return out;
}

// Observed: 6.2e-2 at dx = 1/8, 1.4e-2 at dx = 1/16 (order 2.1) as eta -> 0; 2.0e-2 at dx = 1/16 with the
// solver's eta^2 = 0.01 h^2, whose bias (0.51% of the Laplacian, above) is the floor the error tends to.
TEST(Pressure3d, ManufacturedSolutionConvergesAtSecondOrder) {
  const auto coarse = solve_manufactured_3d(8, 1e-12);
  const auto fine = solve_manufactured_3d(16, 1e-12);
  ASSERT_TRUE(coarse.report.converged && fine.report.converged);
  const double order = std::log2(coarse.error / fine.error);
  const auto with_eta = solve_manufactured_3d(16, 0.01);
  std::cout << "3D PPE, eta -> 0: error " << coarse.error << " (dx = 1/8), " << fine.error << " (dx = 1/16), order "
            << order << "; eta^2 = 0.01 h^2: " << with_eta.error << " (dx = 1/16, " << with_eta.report.iterations
            << " iterations)\n";
  EXPECT_LT(fine.error, 0.02);
  EXPECT_GT(order, 1.5);
  ASSERT_TRUE(with_eta.report.converged);
  EXPECT_LT(with_eta.error, 0.03);
  EXPECT_GT(with_eta.error, fine.error) << "the eta bias is there";
}

// The PPE's rows in 3D: they sum to zero but the pinned row (images fold into their parents: dp/dn = 0 at
// every kind of side, wall and periodic), the diagonal comes first and is positive, each column appears once.
TEST(Pressure3d, RowsSumToZeroOnEveryKindOfSide) {
  const auto real = cubic_lattice(0.125);
  const Cloud3 cloud(real, box(true, false), 0.125);
  std::vector<double> rho(real.size());
  for (std::size_t i = 0; i < real.size(); ++i) rho[i] = 1.0 + 0.5 * real[i].z;
  PressureSystem ppe;
  ppe.assemble(cloud.nb(), cloud.correction, rho, 0.01 * 0.125 * 0.125, 3);
  const CsrMatrix& A = ppe.matrix();
  ASSERT_EQ(A.rows(), static_cast<std::int32_t>(real.size()));
  for (std::int32_t r = 0; r < A.rows(); ++r) {
    double sum = 0.0;
    std::set<std::int32_t> columns;
    for (auto k = A.row_start[r]; k < A.row_start[r + 1]; ++k) {
      sum += A.value[k];
      EXPECT_TRUE(columns.insert(A.column[k]).second) << "row " << r;
      if (k > A.row_start[r]) {
        EXPECT_LE(A.value[k], 0.0);
      }
    }
    EXPECT_EQ(A.column[A.row_start[r]], r);
    EXPECT_GT(A.value[A.row_start[r]], 0.0);
    if (r != 3) {
      EXPECT_LT(std::abs(sum), 1e-10 * A.value[A.row_start[r]]) << "row " << r;
    }
  }
}

// ---- The viscous term and its implicit step in 3D ----------------------------------------------------------

// The nested form mu div(grad u + grad u^T) is exact for quadratic velocities where the support of the
// support is full (two supports from the walls): u = (x^2 + 3xy + z^2, 2y^2 - xy + yz, z^2 + xz - y^2) has
// lap u = (4, 4, 0) and grad div u = grad(2x + 7y + 3z) = (2, 7, 3).
TEST(Viscous3d, NestedFormIsExactForQuadraticVelocitiesInTheInterior) {
  const double dx = 1.0 / 12.0, length = 2.0;
  const auto real = cubic_lattice(dx, length);
  const Cloud3 cloud(real, Domain<3>(length, length, length), dx, 0.6);
  std::vector<V> u(real.size());
  for (std::size_t i = 0; i < real.size(); ++i) {
    const V p = real[i];
    u[i] = {p.x * p.x + 3.0 * p.x * p.y + p.z * p.z, 2.0 * p.y * p.y - p.x * p.y + p.y * p.z,
            p.z * p.z + p.x * p.z - p.y * p.y};
  }
  const double mu = 2.5;
  const V exact = mu * V{6.0, 11.0, 3.0};
  ViscousTerm term{ViscousOperator::nested, Blending::harmonic, 0.01 * dx * dx, WallBand::nested};
  ViscousWorkspace<3> w;
  std::vector<V> div_tau(real.size());
  term.apply(cloud.nb(), cloud.correction, u, std::vector<double>(real.size(), mu), w, div_tau);
  double worst = 0.0;
  int deep = 0;
  const double margin = 2.0 * cloud.kernel.support();
  for (std::size_t i = 0; i < real.size(); ++i) {
    const V p = real[i];
    if (std::min({p.x, p.y, p.z, length - p.x, length - p.y, length - p.z}) < margin) continue;
    ++deep;
    worst = std::max(worst, norm(div_tau[i] - exact) / norm(exact));
  }
  ASSERT_GT(deep, 200);
  std::cout << "3D nested term, quadratic u, lattice interior (" << deep << " particles): max relative error "
            << worst << "\n";
  EXPECT_LT(worst, 1e-9);
}

// The D-interleaved matrices of the implicit step against the operator they stand for, I - s V, applied to a
// random u as u - s (V(u) - V(0)) (V is affine with a moving wall): the pairwise step matrix (with a Dirichlet
// row, s = 0, that must read the identity), and the stiff block with every row (threshold 0) for both forms,
// the nested form's rows by the chain rule through grad u (linearised_row). A lid moving along x, a slip side,
// a periodic pair, and a stiff sphere of mu = 100 inside.
struct ImplicitCase3d {
  static constexpr double dx = 0.125;
  ImplicitCase3d() : real(cubic_lattice(dx)), cloud(real, domain(), dx), mu(real.size(), 1.0) {
    for (std::size_t i = 0; i < real.size(); ++i)
      if (norm(real[i] - V{0.5, 0.5, 0.5}) < 0.3) mu[i] = 100.0;
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> random(-1.0, 1.0);
    u.resize(real.size());
    for (auto& v : u) v = {random(gen), random(gen), random(gen)};
  }
  static Domain<3> domain() {
    Domain<3> d = box(false, true);
    d.sides[top_side].velocity = {0.5, 0.0, 0.0};
    d.sides[left_side].kind = SideKind::slip;
    return d;
  }
  // u_i - s_i (V(u) - V(0))_i for every particle.
  std::vector<V> backward_euler_product(const ViscousTerm& term, const std::vector<double>& scale) const {
    ViscousWorkspace<3> w;
    std::vector<V> Vu(real.size()), V0(real.size()), out(real.size());
    term.apply(cloud.nb(), cloud.correction, u, mu, w, Vu);
    term.apply(cloud.nb(), cloud.correction, std::vector<V>(real.size()), mu, w, V0);
    for (std::size_t i = 0; i < real.size(); ++i) out[i] = u[i] - scale[i] * (Vu[i] - V0[i]);
    return out;
  }
  std::vector<V> real;
  Cloud3 cloud;
  std::vector<double> mu;
  std::vector<V> u;
};

TEST(Viscous3d, PairwiseStepMatrixIsTheBackwardEulerOperator) {
  const ImplicitCase3d c;
  const std::size_t n = c.real.size();
  std::vector<double> scale(n, 0.01);
  scale[7] = 0.0;
  const ViscousTerm term{ViscousOperator::pairwise, Blending::harmonic, 0.01 * c.dx * c.dx};
  PairwiseStepMatrix<3> matrix;
  matrix.assemble(c.cloud.nb(), c.cloud.correction, term, c.mu, scale);
  const CsrMatrix& A = matrix.A;
  ASSERT_EQ(A.rows(), static_cast<std::int32_t>(3 * n));
  const auto expected = c.backward_euler_product(term, scale);
  double worst = 0.0, size = 0.0;
  for (std::size_t r = 0; r < 3 * n; ++r) {
    EXPECT_EQ(A.column[static_cast<std::size_t>(A.row_start[r])], static_cast<std::int32_t>(r)) << "diagonal first";
    double Au = 0.0;
    for (auto k = A.row_start[r]; k < A.row_start[r + 1]; ++k) {
      const auto col = static_cast<std::size_t>(A.column[static_cast<std::size_t>(k)]);
      Au += A.value[static_cast<std::size_t>(k)] * c.u[col / 3][static_cast<int>(col % 3)];
    }
    worst = std::max(worst, std::abs(Au - expected[r / 3][static_cast<int>(r % 3)]));
    size = std::max(size, norm(expected[r / 3]));
  }
  EXPECT_LT(worst, 1e-12 * size);
  for (std::size_t r = 21; r < 24; ++r)  // particle 7's Dirichlet rows: the identity
    for (auto k = A.row_start[r]; k < A.row_start[r + 1]; ++k)
      EXPECT_EQ(A.value[static_cast<std::size_t>(k)], k == A.row_start[r] ? 1.0 : 0.0);
}

TEST(Viscous3d, StiffBlockWithEveryRowIsTheBackwardEulerOperator) {
  const ImplicitCase3d c;
  const std::size_t n = c.real.size();
  const std::vector<double> scale(n, 0.01);
  for (const ViscousOperator form : {ViscousOperator::nested, ViscousOperator::pairwise}) {
    ViscousTerm term{form, Blending::harmonic, 0.01 * c.dx * c.dx};
    term.find_wall_band(c.cloud.nb());
    StiffBlock<3> block;
    block.assemble(c.cloud.nb(), c.cloud.correction, term, c.mu, scale, 0.0, n);
    ASSERT_TRUE(block.usable());
    ASSERT_EQ(block.members().size(), n);
    Eigen::VectorXd x(3 * n);
    for (std::size_t k = 0; k < n; ++k)
      for (int a = 0; a < 3; ++a) x[static_cast<Eigen::Index>(3 * k) + a] = c.u[static_cast<std::size_t>(block.members()[k])][a];
    const Eigen::VectorXd Ax = block.matrix() * x;
    const auto expected = c.backward_euler_product(term, scale);
    double worst = 0.0, size = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(block.members()[k]);
      const V got{Ax[static_cast<Eigen::Index>(3 * k)], Ax[static_cast<Eigen::Index>(3 * k + 1)],
                  Ax[static_cast<Eigen::Index>(3 * k + 2)]};
      worst = std::max(worst, norm(got - expected[i]));
      size = std::max(size, norm(expected[i]));
    }
    std::cout << (form == ViscousOperator::nested ? "3D nested" : "3D pairwise") << ": max |A u - (u - s V u)| = "
              << worst << " of " << size << "\n";
    EXPECT_LT(worst, 1e-12 * size);
  }
}

// Backward Euler in 3D solves its own equation, (I - s V) u* = b, to the tolerance: the residual computed here
// with V applied anew, for each preconditioner that needs no hypre. V is the linear part of the affine term
// (the moving lid's constant taken out, as Simulation::predict does).
// Observed: jacobi 169 iterations, stiff-block 8 (the mu = 100 sphere is what the stiff block takes).
TEST(Viscous3d, BackwardEulerSolvesItsEquation) {
  const ImplicitCase3d c;
  const std::size_t n = c.real.size();
  const std::vector<double> scale(n, 0.01);
  ViscousTerm term{ViscousOperator::nested, Blending::harmonic, 0.01 * c.dx * c.dx};
  term.find_wall_band(c.cloud.nb());  // the pairwise form next to the walls, as a run has it
  for (const ViscousPreconditioner pre : {ViscousPreconditioner::jacobi, ViscousPreconditioner::stiff_block}) {
    ImplicitViscosity<3> implicit(pre, make_operator_bicgstab(1e-10, 500), c.dx * c.dx, n);
    ViscousWorkspace<3> w;
    std::vector<V> wall_term(n);
    term.apply(c.cloud.nb(), c.cloud.correction, std::vector<V>(n), c.mu, w, wall_term);
    const ImplicitViscosity<3>::Term viscous = [&](std::vector<V>& v, std::vector<V>& Vv) {
      term.apply(c.cloud.nb(), c.cloud.correction, v, c.mu, w, Vv);
      for (std::size_t i = 0; i < n; ++i) Vv[i] -= wall_term[i];
    };
    implicit.prepare(c.cloud.nb(), c.cloud.correction, term, c.mu, scale);
    std::vector<V> u_star = c.u;  // the guess
    const ViscousSolveReport report = implicit.solve(viscous, scale, c.u, u_star);
    std::cout << "3D backward Euler, " << name_of(viscous_preconditioner_names, pre) << ": " << report.iterations
              << " iterations\n";
    ASSERT_TRUE(report.converged) << report.iterations << " iterations, residual " << report.residual;
    std::vector<V> Vu(n);
    viscous(u_star, Vu);
    double r2 = 0.0, b2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      r2 += norm2(c.u[i] - (u_star[i] - scale[i] * Vu[i]));
      b2 += norm2(c.u[i]);
    }
    EXPECT_LT(std::sqrt(r2 / b2), 1e-9) << report.iterations << " iterations";
  }
}

}  // namespace
}  // namespace isph
