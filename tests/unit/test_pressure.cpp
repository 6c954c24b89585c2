// The pressure Poisson equation (notes §7, §8; Eq. 15 discretised by Eq. 20): the Neumann property of folded
// images, the pinned row, and a manufactured solution solved by each linear solver.
//
// Theory. On a lattice that fills the box exactly, the mirror images continue the lattice, so A = -L acts on
// the even extension of p: a translation-invariant stencil for which p = cos(pi x/W) cos(pi y/H) (dp/dn = 0)
// is an exact eigenvector, A p = lambda_h p. With b = lambda p, lambda = pi^2 (1/W^2 + 1/H^2), and row k
// pinned to p_k = 0, the discrete solution is (lambda/lambda_h)(p - p_k): the error is |lambda/lambda_h - 1|
// times max|p - p_k| (about 1: the pin sits near the top centre, where p is about 0). With eta = 0,
// lambda_h - lambda = O((pi h/W)^2) (the kernel smoothing error): second order. With the solver's
// eta^2 = 0.01 h^2, eta/h is fixed, so lambda_h carries a resolution-independent relative bias of about
// -eta^2 <1/r^2> (0.65% for quadratics on this lattice, see test_operators): the error tends to that floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "isph/core/errors.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/pressure/ppe.hpp"
#include "support.hpp"

namespace isph {
namespace {

constexpr double kWidth = 1.0, kHeight = 1.5;
// "Without eta": eta = 0 exactly would make the self pair of every row 0/0 (r = 0 and r.gradW = 0), so a
// negligible eta^2 = 1e-12 h^2 (relative bias 1e-12) stands for it.
constexpr double kNoEta = 1e-12;

double exact_p(Vec2 x) {
  return std::cos(std::numbers::pi * x.x / kWidth) * std::cos(std::numbers::pi * x.y / kHeight);
}
const double kLambda =
    std::numbers::pi * std::numbers::pi * (1.0 / (kWidth * kWidth) + 1.0 / (kHeight * kHeight));

// The particle closest to the top centre, where Simulation pins the pressure.
std::int32_t top_centre(const test::Cloud& cloud) {
  std::int32_t best = 0;
  const Vec2 target{0.5 * kWidth, kHeight};
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (norm2(cloud.points.position[i] - target) < norm2(cloud.points.position[best] - target))
      best = static_cast<std::int32_t>(i);
  return best;
}

std::vector<Vec2> lattice(double resolution) {
  return test::layout_positions(test::box_case(kWidth, kHeight, resolution, Layout::lattice));
}

// Row sums of every row but the pinned one vanish (to rounding, relative to the diagonal), the pinned row is
// the identity row, and the matrix is an M-matrix pattern: positive diagonal, non-positive off-diagonals.
// Every row holds its diagonal first and each column once (the layout hypre works on in place).
void expect_neumann_rows(const CsrMatrix& A, std::int32_t pinned) {
  for (std::int32_t i = 0; i < A.rows(); ++i) {
    double sum = 0.0, off_max = -1e300;
    const std::int32_t first = A.row_start[i], last = A.row_start[i + 1];
    ASSERT_LT(first, last) << "row " << i << " is empty";
    ASSERT_EQ(A.column[first], i) << "row " << i << " does not start with its diagonal";
    std::vector<std::int32_t> columns(A.column.begin() + first, A.column.begin() + last);
    std::sort(columns.begin(), columns.end());
    EXPECT_EQ(std::adjacent_find(columns.begin(), columns.end()), columns.end()) << "row " << i;
    const double diagonal = A.value[first];
    for (std::int32_t k = first; k < last; ++k) {
      sum += A.value[k];
      if (k > first) off_max = std::max(off_max, A.value[k]);
    }
    if (i == pinned) {
      EXPECT_EQ(last - first, 1);
      EXPECT_EQ(diagonal, 1.0);
      continue;
    }
    ASSERT_GT(diagonal, 0.0) << "row " << i;
    EXPECT_LE(off_max, 0.0) << "row " << i;
    // ~50 terms of size <= diagonal: rounding 50 eps |diagonal| ~ 1e-14 |diagonal|.
    EXPECT_LE(std::abs(sum), 1e-12 * diagonal) << "row " << i << " does not sum to zero";
  }
}

TEST(PressureSystem, RowsSumToZeroExceptThePinnedOneOnALattice) {
  const test::Cloud cloud(lattice(16), kWidth, kHeight, 1.0 / 16);
  PressureSystem ppe;
  const std::vector<double> rho(cloud.size(), 1.0);
  const std::int32_t pinned = top_centre(cloud);
  ppe.assemble(cloud.nb(), cloud.correction, rho, 0.01 / (16.0 * 16.0), pinned);
  ASSERT_EQ(ppe.matrix().rows(), static_cast<std::int32_t>(cloud.size()));
  expect_neumann_rows(ppe.matrix(), pinned);
  // On one process every column is the own block's: the halo block has a row for each row and no entry.
  EXPECT_EQ(ppe.halo_block().rows(), ppe.matrix().rows());
  EXPECT_EQ(ppe.halo_block().non_zeros(), 0);
}

// A rank's rows whose columns mix its own unknowns (below its 3 rows) and the halo's copies (3 and up) go
// into the two blocks entry for entry, in order; a one-process solver refuses a halo block with entries.
TEST(CsrMatrix, SplitAtTheHaloKeepsEachRowsEntriesInOrder) {
  CsrMatrix rows;
  rows.row_start = {0, 3, 4, 7};
  rows.column = {0, 4, 2, 1, 2, 3, 5};
  rows.value = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0};
  CsrMatrix own, halo;
  split_at_halo(rows, own, halo);
  EXPECT_EQ(own.row_start, (std::vector<std::int32_t>{0, 2, 3, 4}));
  EXPECT_EQ(own.column, (std::vector<std::int32_t>{0, 2, 1, 2}));
  EXPECT_EQ(own.value, (std::vector<double>{1.0, 3.0, 4.0, 5.0}));
  EXPECT_EQ(halo.row_start, (std::vector<std::int32_t>{0, 1, 1, 3}));
  EXPECT_EQ(halo.column, (std::vector<std::int32_t>{4, 3, 5}));
  EXPECT_EQ(halo.value, (std::vector<double>{2.0, 6.0, 7.0}));
  Vector b = Vector::Ones(3), x = Vector::Zero(3);
  EXPECT_THROW(make_linear_solver(LinearSolverKind::bicgstab_jacobi, 1e-8, 10)->solve_blocks(own, halo, b, x),
               std::logic_error);
}

TEST(PressureSystem, RowsSumToZeroOnRingsWithVaryingDensity) {
  // Rings about an off-centre disk in a 4 x 4 box, rho from 1 to 1.5: every pair coefficient 2/(rho_i+rho_j)
  // differs and a is not symmetric, yet the folded images keep each row's sum at zero.
  const double resolution = 10.0;
  const auto positions = test::layout_positions(
      test::box_case(4.0, 4.0, resolution, Layout::rings, test::disk({1.6, 2.3}, 1.0)));
  const test::Cloud cloud(positions, 4.0, 4.0, 1.0 / resolution);
  const auto rho = test::sample(cloud.points, [](Vec2 x) { return 1.0 + 0.125 * x.x; });
  PressureSystem ppe;
  ppe.assemble(cloud.nb(), cloud.correction, rho, 0.01 / (resolution * resolution), 17);
  expect_neumann_rows(ppe.matrix(), 17);
  // Reassembling the same system (as every step does, storage reused) gives the same matrix.
  const CsrMatrix first = ppe.matrix();
  ppe.assemble(cloud.nb(), cloud.correction, rho, 0.01 / (resolution * resolution), 17);
  EXPECT_EQ(ppe.matrix().row_start, first.row_start);
  EXPECT_EQ(ppe.matrix().column, first.column);
  EXPECT_EQ(ppe.matrix().value, first.value);
}

struct Manufactured {
  double error;  // max |p_h - (p - p_k)| / max |p|
  SolveReport report;
};

// Solve A p = lambda p_exact (pinned row: 0) on a lattice of the given resolution with `solver`.
Manufactured solve_manufactured(LinearSolverKind kind, double resolution, double eta2_over_h2) {
  const double h = 1.0 / resolution;
  const test::Cloud cloud(lattice(resolution), kWidth, kHeight, h);
  const std::vector<double> rho(cloud.size(), 1.0);
  const std::int32_t pinned = top_centre(cloud);
  PressureSystem ppe;
  ppe.assemble(cloud.nb(), cloud.correction, rho, eta2_over_h2 * h * h, pinned);

  const auto p = test::sample(cloud.points, exact_p);
  Vector b(static_cast<Eigen::Index>(cloud.size())),
      x = Vector::Zero(static_cast<Eigen::Index>(cloud.size()));
  for (std::size_t i = 0; i < cloud.size(); ++i) b[static_cast<Eigen::Index>(i)] = kLambda * p[i];
  b[pinned] = 0.0;
  Manufactured out;
  out.report = make_linear_solver(kind, 1e-11, 5000)->solve(ppe.matrix(), b, x);
  out.error = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    out.error = std::max(out.error, std::abs(x[static_cast<Eigen::Index>(i)] - (p[i] - p[pinned])));
  return out;
}

struct SolverCase {
  const char* name;
  LinearSolverKind kind;
};
const SolverCase kSolvers[] = {{"ilut", LinearSolverKind::bicgstab_ilut},
                               {"amg", LinearSolverKind::bicgstab_amg},
                               {"jacobi", LinearSolverKind::bicgstab_jacobi}};

class ManufacturedPressure : public ::testing::TestWithParam<SolverCase> {
 protected:
  void SetUp() override {
    try {
      make_linear_solver(GetParam().kind, 1e-8, 10);
    } catch (const InputError& e) {
      GTEST_SKIP() << e.what();
    }
  }
};

// Observed (eta -> 0), every solver: error 7.0e-3 at dx = 1/16, 1.4e-3 at dx = 1/32, order 2.3.
TEST_P(ManufacturedPressure, ConvergesAtSecondOrderWithoutEta) {
  const Manufactured coarse = solve_manufactured(GetParam().kind, 16, kNoEta);
  const Manufactured fine = solve_manufactured(GetParam().kind, 32, kNoEta);
  ASSERT_TRUE(coarse.report.converged) << "residual " << coarse.report.residual;
  ASSERT_TRUE(fine.report.converged) << "residual " << fine.report.residual;
  const double order = std::log2(coarse.error / fine.error);
  std::cout << "[ " << GetParam().name << " ] eta -> 0: error " << coarse.error << " (dx = 1/16, "
            << coarse.report.iterations << " it), " << fine.error << " (dx = 1/32, " << fine.report.iterations
            << " it), order " << order << "\n";
  EXPECT_LT(coarse.error, 0.03) << "a few percent of max |p| = 1";
  EXPECT_GT(order, 1.5) << "second order expected";
}

// With the solver's eta^2 = 0.01 h^2 (Simulation's value). Observed, every solver: 1.45% at dx = 1/16, 0.86%
// at dx = 1/32: the error falls, but towards a floor of ~0.7% (the eta bias of lambda_h: the difference to
// the eta -> 0 error stays 0.75%, 0.72%), so the observed order drops to 0.75 and tends to 0.
TEST_P(ManufacturedPressure, SolverEtaKeepsTheErrorWithinAFewPercent) {
  const Manufactured coarse = solve_manufactured(GetParam().kind, 16, 0.01);
  const Manufactured fine = solve_manufactured(GetParam().kind, 32, 0.01);
  ASSERT_TRUE(coarse.report.converged) << "residual " << coarse.report.residual;
  ASSERT_TRUE(fine.report.converged) << "residual " << fine.report.residual;
  const double floor = fine.error - solve_manufactured(GetParam().kind, 32, kNoEta).error;
  std::cout << "[ " << GetParam().name << " ] eta^2 = 0.01 h^2: error " << coarse.error << " (dx = 1/16), "
            << fine.error << " (dx = 1/32); the part due to eta at dx = 1/32: " << floor << "\n";
  EXPECT_LT(coarse.error, 0.03) << "a few percent of max |p| = 1";
  EXPECT_LT(fine.error, coarse.error);
  EXPECT_GT(floor, 0.004) << "eta/h is fixed: its ~1% bias of the Laplacian cannot refine away";
  EXPECT_LT(floor, 0.015);
}

// |b - A x| / |b| computed here from the compressed rows, independently of the solver.
double relative_residual(const CsrMatrix& A, const Vector& b, const Vector& x) {
  double r2 = 0.0;
  for (std::int32_t i = 0; i < A.rows(); ++i) {
    double r = b[i];
    for (std::int32_t k = A.row_start[i]; k < A.row_start[i + 1]; ++k) r -= A.value[k] * x[A.column[k]];
    r2 += r * r;
  }
  return std::sqrt(r2) / b.norm();
}

// A run hands one solver a new matrix of the same size every step, in storage that is overwritten (and
// reallocated when it grows). Here the second matrix comes from the lattice with every particle moved by up
// to a quarter spacing: other pairs, another number of non-zeros; the AMG solver keeps its hierarchy.
TEST_P(ManufacturedPressure, OneSolverFollowsTheMatrixFromStepToStep) {
  const double resolution = 16.0, h = 1.0 / resolution;
  std::vector<Vec2> moved = lattice(resolution);
  const auto offsets = test::random_points(moved.size(), {-0.25 * h, -0.25 * h}, {0.25 * h, 0.25 * h}, 5);
  for (std::size_t i = 0; i < moved.size(); ++i) moved[i] += offsets[i];
  const test::Cloud first(lattice(resolution), kWidth, kHeight, h), second(moved, kWidth, kHeight, h);
  ASSERT_EQ(first.size(), second.size());

  PressureSystem ppe;
  auto solver = make_linear_solver(GetParam().kind, 1e-8, 5000);
  std::vector<std::int32_t> non_zeros;
  for (const test::Cloud* cloud : {&first, &second}) {
    const std::vector<double> rho(cloud->size(), 1.0);
    const std::int32_t pinned = top_centre(*cloud);
    ppe.assemble(cloud->nb(), cloud->correction, rho, 0.01 * h * h, pinned);
    non_zeros.push_back(ppe.matrix().non_zeros());
    const auto p = test::sample(cloud->points, exact_p);
    Vector b(static_cast<Eigen::Index>(cloud->size())), x = Vector::Zero(b.size());
    for (std::size_t i = 0; i < cloud->size(); ++i) b[static_cast<Eigen::Index>(i)] = kLambda * p[i];
    b[pinned] = 0.0;
    const SolveReport report = solver->solve(ppe.matrix(), b, x);
    ASSERT_TRUE(report.converged) << "residual " << report.residual;
    EXPECT_LT(relative_residual(ppe.matrix(), b, x), 2e-8);
  }
  EXPECT_NE(non_zeros[0], non_zeros[1]);
}

INSTANTIATE_TEST_SUITE_P(Solvers, ManufacturedPressure, ::testing::ValuesIn(kSolvers),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace isph
