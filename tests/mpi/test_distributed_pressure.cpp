// The pressure Poisson equation of a cloud distributed over the ranks it is started on (CTest: mpiexec -np 2
// and -np 3), in 2D and 3D: a jittered lattice with a heavy ball in a box of walls with one periodic axis.
// Each rank assembles the rows of its own particles alone, its neighbours found among its own particles and
// its halo's copies (and their wall images and periodic copies), the copies' number density refreshed from
// their owners; the rows, renumbered globally, must equal those of the whole cloud assembled on one rank,
// row for row, and BiCGSTAB + BoomerAMG on the ranks' rows must solve the one-rank system.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string_view>
#include <type_traits>
#include <vector>

#include "isph/boundaries/walls.hpp"
#include "isph/distribution/row_numbering.hpp"
#include "isph/distribution/halo.hpp"
#include "isph/distribution/migration.hpp"
#include "isph/distribution/partition.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/operators/operators.hpp"
#include "isph/pressure/hypre_system.hpp"
#include "isph/pressure/ppe.hpp"
#include "ranks.hpp"

namespace isph {
namespace {

using test::box;
using test::Dimensions;
using test::max_over_ranks;
using test::rank_of;
using test::ranks_of;
using test::sum_over_ranks;

// The box (test::box: walls but for one periodic axis); dx = 1/24 (2D, 48 x 24 = 1,152 particles) and 1/12
// (3D, 12 x 18 x 9 = 1,944); the quintic kernel with h = dx.
template <int D>
constexpr double dx = D == 2 ? 1.0 / 24 : 1.0 / 12;

// The same cloud on every rank, particle `id` at points[id]: the lattice, each point moved by up to 0.2 dx
// along each axis (the corrected operators' tensors then differ from row to row).
template <int D>
std::vector<Vec<D>> cloud(const Domain<D>& domain) {
  std::mt19937 random(29);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const auto n = make_vec<D>([&](int k) { return std::round(domain.length(k) / dx<D>); });
  std::vector<Vec<D>> points;
  std::array<int, 3> i{};
  for (i[2] = 0; i[2] < (D == 3 ? n[D - 1] : 1); ++i[2])
    for (i[1] = 0; i[1] < n[1]; ++i[1])
      for (i[0] = 0; i[0] < n[0]; ++i[0])
        points.push_back(make_vec<D>([&](int k) { return (i[k] + 0.5 + jitter(random)) * dx<D>; }));
  return points;
}
// The density: 1.25 in a ball of radius 0.3 about the middle of the box, 1 around it (the pair coefficient
// 2 / (rho_i + rho_j) of Eq. 20 then varies across its surface).
template <int D>
double density_at(const Domain<D>& domain, Vec<D> x) {
  const Vec<D> middle = make_vec<D>([&](int k) { return 0.5 * domain.length(k); });
  return norm(x - middle) < 0.3 ? 1.25 : 1.0;
}
// The pressure of the manufactured solution: smooth, and not constant along any axis.
template <int D>
double pressure_at(Vec<D> x) {
  double p = 1.0;
  for (int k = 0; k < D; ++k) p += std::sin((k + 1.0) * x[k] + 0.3 * k);
  return p;
}

// What the PPE of a set of points needs: their images, the neighbour rows of the first `rows` of them, the
// number density of those rows, the volumes and the corrective tensors, as the solver's step makes them.
template <int D>
struct Operators {
  Kernel<D> kernel{KernelKind::quintic, dx<D>};
  Points<D> points;
  CellGrid<D> grid;
  NeighbourList<D> list;
  std::vector<double> volumes;
  Correction<D> correction;

  Neighbourhood<D> nb(const std::vector<double>& psi) const { return {list, points, psi, volumes}; }
  // The neighbours of the first `rows` of `x`, and their number densities in psi[0, rows).
  void find_neighbours(const Domain<D>& domain, const std::vector<Vec<D>>& x, std::size_t rows,
                       std::vector<double>& psi) {
    const double s = kernel.support();
    points.reset(x);
    MirrorBox<D>(domain).add_images(points, s);
    grid.reset(filled<D>(-s), make_vec<D>([&](int k) { return domain.length(k) + s; }), s);
    list.build(points, kernel, grid, rows);
    psi.resize(x.size());
    const Neighbourhood<D> near = nb(psi);
    for (std::size_t i = 0; i < rows; ++i) psi[i] = number_density(near, i);
  }
  // With every point's psi known: the volumes, the tensors, and the rows of A = -L(1/rho).
  void assemble(const std::vector<double>& psi, const std::vector<double>& rho, std::int32_t pinned,
                PressureSystem& ppe) {
    point_volumes(points, psi, volumes);
    compute_correction(nb(psi), 1e-3, correction);
    ppe.assemble(nb(psi), correction, rho, 0.01 * dx<D> * dx<D>, pinned);
  }
};

// The whole cloud on this rank alone: particle id is row id.
template <int D>
struct OneRank {
  Domain<D> domain = box<D>();
  std::vector<Vec<D>> points = cloud(domain);
  Operators<D> operators;
  std::vector<double> psi, rho;
  PressureSystem ppe;

  OneRank() {
    for (const Vec<D>& x : points) rho.push_back(density_at(domain, x));
    operators.find_neighbours(domain, points, points.size(), psi);
    operators.assemble(psi, rho, 0, ppe);  // particle 0 pinned
  }
  const CsrMatrix& A() const { return ppe.matrix(); }
};

// The cloud handed out by id modulo the ranks, partitioned by Zoltan, migrated, given its halo, and its own
// rows assembled and numbered globally.
template <int D>
struct Distributed {
  Domain<D> domain = box<D>();
  ParticleSet<D> particles;  // own, then the halo's copies
  Halo<D> halo;
  GlobalRows rows;
  Operators<D> operators;
  PressureSystem ppe;
  std::vector<std::int32_t> own_column, halo_column;  // the rows' columns in the two blocks, global
  std::vector<std::int32_t> id_of_row;  // the particle of each global row

  explicit Distributed(const std::vector<Vec<D>>& points) {
    for (std::int32_t id = rank_of(); id < static_cast<std::int32_t>(points.size()); id += ranks_of()) {
      particles.position.push_back(points[id]);
      particles.id.push_back(id);
    }
    particles.resize(particles.id.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
      particles.density[i] = density_at(domain, particles.position[i]);
    std::vector<int> owner;
    Partitioner<D>(MPI_COMM_WORLD).assign(particles.position, owner);
    MigrationBuffers<D> buffers;
    migrate(particles, owner, buffers, MPI_COMM_WORLD);

    halo.build(particles, domain, operators.kernel.support(), MPI_COMM_WORLD);
    number_rows(halo, MPI_COMM_WORLD, rows);
    operators.find_neighbours(domain, particles.position, halo.owned(), particles.number_density);
    const std::array<std::string_view, 1> psi{"number_density"};
    halo.refresh(particles, psi, MPI_COMM_WORLD);  // the copies' rows are not this rank's: their owners' psi
    const auto own = static_cast<std::int32_t>(halo.owned());
    const auto zero = std::find(particles.id.begin(), particles.id.begin() + own, 0) - particles.id.begin();
    operators.assemble(particles.number_density, particles.density, zero < own ? std::int32_t(zero) : -1, ppe);
    global_columns(ppe.matrix(), rows, own_column);
    global_columns(ppe.halo_block(), rows, halo_column);

    id_of_row.resize(rows.total);
    std::vector<int> count(ranks_of()), first(ranks_of());
    MPI_Allgather(&rows.count, 1, MPI_INT, count.data(), 1, MPI_INT, MPI_COMM_WORLD);
    MPI_Allgather(&rows.first, 1, MPI_INT, first.data(), 1, MPI_INT, MPI_COMM_WORLD);
    MPI_Allgatherv(particles.id.data(), rows.count, MPI_INT32_T, id_of_row.data(), count.data(), first.data(),
                   MPI_INT32_T, MPI_COMM_WORLD);
  }
  std::size_t own() const { return halo.owned(); }
};

// Row i of A as (column, value) pairs sorted by column, the columns mapped by `name`.
template <class Name>
std::vector<std::pair<std::int32_t, double>> entries(const CsrMatrix& A, std::size_t i,
                                                     const std::int32_t* column, Name&& name) {
  std::vector<std::pair<std::int32_t, double>> row;
  for (auto k = A.row_start[i]; k < A.row_start[i + 1]; ++k) row.emplace_back(name(column[k]), A.value[k]);
  std::sort(row.begin(), row.end());
  return row;
}

// Own row i of a rank, its two blocks together, by particle id.
template <int D>
std::vector<std::pair<std::int32_t, double>> entries(const Distributed<D>& part, std::size_t i) {
  const auto id = [&](std::int32_t g) { return part.id_of_row[g]; };
  auto row = entries(part.ppe.matrix(), i, part.own_column.data(), id);
  const auto halo = entries(part.ppe.halo_block(), i, part.halo_column.data(), id);
  row.insert(row.end(), halo.begin(), halo.end());
  std::sort(row.begin(), row.end());
  return row;
}

template <class T>
class DistributedPressure : public ::testing::Test {};
TYPED_TEST_SUITE(DistributedPressure, Dimensions);

TYPED_TEST(DistributedPressure, RanksRowsAreTheOneRankMatrixRowForRow) {
  constexpr int D = TypeParam::value;
  const OneRank<D> whole;
  Distributed<D> part(whole.points);
  EXPECT_EQ(part.rows.total, static_cast<std::int32_t>(whole.points.size()));
  ASSERT_EQ(part.ppe.matrix().rows(), part.rows.count);
  ASSERT_EQ(part.ppe.halo_block().rows(), part.rows.count);
  EXPECT_GT(sum_over_ranks(static_cast<long long>(part.halo.size())), 0);
  EXPECT_GT(sum_over_ranks(static_cast<long long>(part.ppe.halo_block().non_zeros())), 0);
  // Every own row: the same particles as columns (the global rows named by their particles), its own block
  // the own particles' columns with the diagonal first, its halo block the copies', and the same values to
  // rounding: psi and the tensors are sums over the same neighbours taken in
  // another order (the rank's cell grid), ~100 terms: at most 1e-15 of the diagonal measured, on 2 and 3
  // ranks.
  long long rows_differ = 0, misplaced_diagonal = 0, misplaced_columns = 0;
  double worst = 0.0;
  const auto& A = part.ppe.matrix();
  const auto& halo = part.ppe.halo_block();
  const auto own = static_cast<std::int32_t>(part.own());
  for (std::size_t i = 0; i < part.own(); ++i) {
    const std::int32_t id = part.particles.id[i];
    misplaced_diagonal += part.id_of_row[part.own_column[A.row_start[i]]] != id;
    for (auto k = A.row_start[i]; k < A.row_start[i + 1]; ++k) misplaced_columns += A.column[k] >= own;
    for (auto k = halo.row_start[i]; k < halo.row_start[i + 1]; ++k)
      misplaced_columns += halo.column[k] < own;
    const auto mine = entries(part, i);
    const auto one = entries(whole.A(), id, whole.A().column.data(), [](std::int32_t j) { return j; });
    if (mine.size() != one.size()) {
      ++rows_differ;
      continue;
    }
    const double diagonal = whole.A().value[whole.A().row_start[id]];
    for (std::size_t k = 0; k < mine.size(); ++k) {
      rows_differ += mine[k].first != one[k].first;
      worst = std::max(worst, std::abs(mine[k].second - one[k].second) / diagonal);
    }
  }
  EXPECT_EQ(sum_over_ranks(rows_differ), 0);
  EXPECT_EQ(sum_over_ranks(misplaced_diagonal), 0);
  EXPECT_EQ(sum_over_ranks(misplaced_columns), 0);
  EXPECT_LT(max_over_ranks(worst), 1e-14);
  // The rows of every rank together are every row once.
  std::vector<std::int32_t> ids = part.id_of_row;
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
}

TYPED_TEST(DistributedPressure, RanksRowsSolveTheOneRankSystem) {
  constexpr int D = TypeParam::value;
  const OneRank<D> whole;
  Distributed<D> part(whole.points);
  // b = A p for the manufactured p (the pinned row's b is p there), so that p solves A x = b exactly.
  const CsrMatrix& A = whole.A();
  const std::size_t n = whole.points.size();
  std::vector<double> p(n), b(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) p[j] = pressure_at(whole.points[j]);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = A.row_start[i]; k < A.row_start[i + 1]; ++k) b[i] += A.value[k] * p[A.column[k]];

  HypreSystem system(MPI_COMM_WORLD, part.rows.total, part.rows.first, part.rows.count);
  system.set_rows(part.ppe.matrix(), part.ppe.halo_block(), part.halo_column.data());
  for (std::size_t i = 0; i < part.own(); ++i) {
    system.b()[i] = b[part.particles.id[i]];
    system.x()[i] = 0.0;
  }
  const double tolerance = 1e-10;
  system.rebuild_hierarchy(tolerance, 200, AmgSmoother::l1_gauss_seidel);
  const SolveReport report = system.solve(tolerance);
  EXPECT_TRUE(report.converged) << report.iterations << " iterations, residual " << report.residual;
  EXPECT_LT(report.iterations, 30);
  // The ranks' solution gathered by particle, against the one-rank matrix: its residual is the solve's, and
  // it is the manufactured pressure to about the tolerance (1e-10 to 2e-10 of max |p| measured, 5-6
  // iterations).
  std::vector<double> mine(n, 0.0), x(n, 0.0);
  for (std::size_t i = 0; i < part.own(); ++i) mine[part.particles.id[i]] = system.x()[i];
  MPI_Allreduce(mine.data(), x.data(), static_cast<int>(n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  double r2 = 0.0, b2 = 0.0, error = 0.0, p_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double Ax = 0.0;
    for (auto k = A.row_start[i]; k < A.row_start[i + 1]; ++k) Ax += A.value[k] * x[A.column[k]];
    r2 += (b[i] - Ax) * (b[i] - Ax);
    b2 += b[i] * b[i];
    error = std::max(error, std::abs(x[i] - p[i]));
    p_max = std::max(p_max, std::abs(p[i]));
  }
  EXPECT_LT(std::sqrt(r2 / b2), 1.01 * tolerance);
  EXPECT_LT(error / p_max, 1e-8);
}

}  // namespace
}  // namespace isph

int main(int argc, char** argv) { return isph::test::run_tests_on_ranks(argc, argv); }
