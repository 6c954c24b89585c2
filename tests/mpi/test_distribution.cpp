// The distribution layer on the ranks it is started on (CTest: mpiexec -np 2 and -np 3): a random cloud of N
// particles (ids 0..N-1) in a box with one periodic axis, handed out by id modulo the ranks (every rank's
// particles all over the box), partitioned by Zoltan, migrated, and its halos built and refreshed, in 2D and
// in 3D. Every check is reduced over the ranks, so rank 0, the only one that prints, sees every failure.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <vector>

#include "isph/distribution/halo.hpp"
#include "isph/distribution/migration.hpp"
#include "isph/distribution/partition.hpp"

namespace isph {
namespace {

int rank_of() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int ranks_of() {
  int n = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
long long sum_over_ranks(long long v) {
  long long s = 0;
  MPI_Allreduce(&v, &s, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return s;
}

// The box and its one periodic axis: 2D 2 x 1, periodic in x; 3D 1 x 1.5 x 0.75, periodic in y. Along the
// periodic (and longest) axis RCB cuts first, so the parts at its two ends meet across the periodic side.
template <int D>
Domain<D> box() {
  Domain<D> domain;
  int periodic = 0;
  if constexpr (D == 2) {
    domain = Domain<2>(2.0, 1.0);
  } else {
    domain = Domain<3>(1.0, 1.5, 0.75);
    periodic = 1;
  }
  domain.sides[low_side(periodic)].kind = domain.sides[high_side(periodic)].kind = SideKind::periodic;
  return domain;
}
template <int D>
constexpr std::int32_t cloud_size = D == 2 ? 3000 : 4000;
template <int D>
constexpr double support = D == 2 ? 0.08 : 0.2;  // about three spacings, a quintic kernel's support

// The same random cloud on every rank: position of particle id.
template <int D>
std::vector<Vec<D>> cloud(const Domain<D>& domain) {
  std::mt19937 random(26);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec<D>> points(cloud_size<D>);
  for (auto& p : points) p = make_vec<D>([&](int k) { return unit(random) * domain.length(k); });
  return points;
}

// The value each field of particle `id` is given (field = its place in the registry), so that a field that
// did not travel with its particle shows.
double stamp(int field, std::int32_t id) { return 1000.0 * field + id + 0.25; }
void set_stamp(double& x, double v) { x = v; }
void set_stamp(std::int32_t& x, double v) { x = static_cast<std::int32_t>(v); }
template <int D>
void set_stamp(Vec<D>& x, double v) {
  x = make_vec<D>([v](int k) { return v + 0.125 * k; });
}
template <class T>
T stamped(int field, std::int32_t id) {
  T x{};
  set_stamp(x, stamp(field, id));
  return x;
}
template <class T>
bool same(const T& a, const T& b) {
  if constexpr (std::is_arithmetic_v<T>)
    return a == b;
  else
    return norm2(a - b) == 0.0;
}

// f(field number, name, field) for the fields other than position and id, which say where and who.
template <int D, class F>
void for_each_stamped_field(ParticleSet<D>& particles, F&& f) {
  int number = 0;
  particles.for_each_field([&](std::string_view name, auto& field, bool) {
    ++number;
    if (name != "position" && name != "id") f(number, field);
  });
}

// This rank's share of the cloud before partitioning: ids rank, rank + ranks, ... with every field stamped.
template <int D>
ParticleSet<D> initial_share(const std::vector<Vec<D>>& points) {
  ParticleSet<D> particles;
  for (std::int32_t id = rank_of(); id < static_cast<std::int32_t>(points.size()); id += ranks_of()) {
    particles.position.push_back(points[id]);
    particles.id.push_back(id);
  }
  particles.resize(particles.id.size());
  for_each_stamped_field(particles, [&](int number, auto& field) {
    using T = typename std::remove_cvref_t<decltype(field)>::value_type;
    for (std::size_t i = 0; i < field.size(); ++i) field[i] = stamped<T>(number, particles.id[i]);
  });
  return particles;
}

// The particles of this rank whose position or a stamped field is not that of its id.
template <int D>
long long wrong_fields(ParticleSet<D>& particles, const std::vector<Vec<D>>& points) {
  long long wrong = 0;
  for (std::size_t i = 0; i < particles.size(); ++i)
    wrong += !same(particles.position[i], points[particles.id[i]]);
  for_each_stamped_field(particles, [&](int number, auto& field) {
    using T = typename std::remove_cvref_t<decltype(field)>::value_type;
    for (std::size_t i = 0; i < field.size(); ++i)
      wrong += !same(field[i], stamped<T>(number, particles.id[i]));
  });
  return wrong;
}

// The cloud partitioned and migrated: what each test starts from.
template <int D>
struct Distributed {
  Domain<D> domain = box<D>();
  std::vector<Vec<D>> points = cloud(domain);
  ParticleSet<D> particles = initial_share(points);
  std::vector<int> owner;
  double planned_imbalance = 0.0;

  explicit Distributed(PartitionMethod method = PartitionMethod::rcb) {
    Partitioner<D> partitioner(MPI_COMM_WORLD, method);
    partitioner.assign(particles.position, owner);
    planned_imbalance = imbalance(owner, MPI_COMM_WORLD);
    MigrationBuffers<D> buffers;
    migrate(particles, owner, buffers, MPI_COMM_WORLD);
  }
};

// Everything on every rank (the brute force's view): positions and ids of all particles, and who owns each.
template <int D>
struct Everything {
  std::vector<Vec<D>> position;
  std::vector<std::int32_t> id;
  std::vector<int> rank;

  explicit Everything(const ParticleSet<D>& particles) {
    const int ranks = ranks_of(), n = static_cast<int>(particles.size());
    std::vector<int> count(ranks), offset(ranks);
    MPI_Allgather(&n, 1, MPI_INT, count.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::exclusive_scan(count.begin(), count.end(), offset.begin(), 0);
    const int total = offset.back() + count.back();
    id.resize(total);
    MPI_Allgatherv(particles.id.data(), n, MPI_INT32_T, id.data(), count.data(), offset.data(), MPI_INT32_T,
                   MPI_COMM_WORLD);
    std::vector<double> xyz(static_cast<std::size_t>(total) * D), mine(static_cast<std::size_t>(n) * D);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < D; ++k) mine[i * D + k] = particles.position[i][k];
    for (int r = 0; r < ranks; ++r) count[r] *= D, offset[r] *= D;
    MPI_Allgatherv(mine.data(), n * D, MPI_DOUBLE, xyz.data(), count.data(), offset.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD);
    position.resize(total);
    rank.resize(total);
    for (int j = 0; j < total; ++j) position[j] = make_vec<D>([&](int k) { return xyz[j * D + k]; });
    for (int r = 0; r < ranks; ++r)
      for (int j = offset[r] / D; j < (offset[r] + count[r]) / D; ++j) rank[j] = r;
  }
};

template <class T>
class Distribution : public ::testing::Test {};
using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;
TYPED_TEST_SUITE(Distribution, Dimensions);

TYPED_TEST(Distribution, PartsAreBalancedAndHoldEveryParticle) {
  constexpr int D = TypeParam::value;
  for (const auto& method : partition_method_names) {
    SCOPED_TRACE(method.name);
    Distributed<D> run(method.value);
    long long outside = 0;  // owners that are no rank
    for (const int r : run.owner) outside += r < 0 || r >= ranks_of();
    EXPECT_EQ(sum_over_ranks(outside), 0);
    EXPECT_LT(run.planned_imbalance, 0.03);  // the parts as planned
    const double held = imbalance(run.particles.size(), MPI_COMM_WORLD);
    EXPECT_DOUBLE_EQ(held, run.planned_imbalance);  // and as held after the migration
    EXPECT_EQ(sum_over_ranks(static_cast<long long>(run.particles.size())), cloud_size<D>);
  }
}

TYPED_TEST(Distribution, MigrationLosesAndDuplicatesNothing) {
  constexpr int D = TypeParam::value;
  Distributed<D> run;
  // All ids on rank 0 are 0..N-1, each once.
  const Everything<D> all(run.particles);
  if (rank_of() == 0) {
    std::vector<std::int32_t> ids = all.id, expected(cloud_size<D>);
    std::sort(ids.begin(), ids.end());
    std::iota(expected.begin(), expected.end(), 0);
    EXPECT_EQ(ids, expected);
  }
  // Each particle holds the fields of its id and sits on the rank the partition chose for it.
  EXPECT_EQ(sum_over_ranks(wrong_fields(run.particles, run.points)), 0);
  std::vector<int> owner_of(cloud_size<D>, -1), owner_by_id(cloud_size<D>, -1);  // the partition's, by id
  const ParticleSet<D> start = initial_share(run.points);
  for (std::size_t i = 0; i < start.size(); ++i) owner_of[start.id[i]] = run.owner[i];
  MPI_Allreduce(owner_of.data(), owner_by_id.data(), cloud_size<D>, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  long long elsewhere = 0;
  for (const std::int32_t id : run.particles.id) elsewhere += owner_by_id[id] != rank_of();
  EXPECT_EQ(sum_over_ranks(elsewhere), 0);
}

TYPED_TEST(Distribution, HaloIsExactlyTheParticlesWithinTheRadius) {
  constexpr int D = TypeParam::value;
  Distributed<D> run;
  Halo<D> halo;
  halo.build(run.particles, run.domain, support<D>, MPI_COMM_WORLD);
  // The brute force: every particle of another rank within the radius of one of this rank's, by separation;
  // those found through a periodic side alone counted apart.
  const Everything<D> all(run.particles);
  const double r2 = support<D> * support<D>;
  std::vector<std::int32_t> expected;
  long long across = 0;
  for (std::size_t j = 0; j < all.id.size(); ++j) {
    if (all.rank[j] == rank_of()) continue;
    bool within = false, direct = false;
    for (const Vec<D>& own : run.particles.position) {
      within = within || norm2(run.domain.separation(all.position[j], own)) < r2;
      direct = direct || norm2(all.position[j] - own) < r2;
    }
    if (within) expected.push_back(all.id[j]);
    across += within && !direct;
  }
  std::vector<std::int32_t> found = halo.particles().id;
  std::sort(expected.begin(), expected.end());
  std::sort(found.begin(), found.end());
  std::vector<std::int32_t> differ;
  std::set_symmetric_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                                std::back_inserter(differ));
  EXPECT_EQ(sum_over_ranks(static_cast<long long>(differ.size())), 0);
  EXPECT_EQ(sum_over_ranks(static_cast<long long>(found.size())), sum_over_ranks(expected.size()));
  EXPECT_GT(sum_over_ranks(across), 0);  // the periodic side was crossed
  // Every copy carries its particle's fields and sits in its owner's group.
  ParticleSet<D> copies = halo.particles();
  EXPECT_EQ(sum_over_ranks(wrong_fields(copies, run.points)), 0);
  std::vector<int> owner_by_id(cloud_size<D>);
  for (std::size_t j = 0; j < all.id.size(); ++j) owner_by_id[all.id[j]] = all.rank[j];
  long long misplaced = 0;
  for (int r = 0; r < ranks_of(); ++r)
    for (int k = halo.plan().recv_offset[r]; k < halo.plan().recv_offset[r] + halo.plan().recv_count[r]; ++k)
      misplaced += owner_by_id[copies.id[k]] != r;
  EXPECT_EQ(sum_over_ranks(misplaced), 0);
}

TYPED_TEST(Distribution, HaloRefreshCarriesChangedFields) {
  constexpr int D = TypeParam::value;
  Distributed<D> run;
  Halo<D> halo;
  halo.build(run.particles, run.domain, support<D>, MPI_COMM_WORLD);
  // The owners change pressure and velocity, and density, which is not refreshed.
  auto pressure_of = [](std::int32_t id) { return -2.0 * id; };
  auto velocity_of = [](std::int32_t id) { return filled<D>(0.5 * id); };
  for (std::size_t i = 0; i < run.particles.size(); ++i) {
    run.particles.pressure[i] = pressure_of(run.particles.id[i]);
    run.particles.velocity[i] = velocity_of(run.particles.id[i]);
    run.particles.density[i] = -1.0;
  }
  const std::array<std::string_view, 2> fields{"pressure", "velocity"};
  halo.refresh(run.particles, fields, MPI_COMM_WORLD);
  const ParticleSet<D>& copies = halo.particles();
  long long stale = 0, touched = 0;
  for (std::size_t k = 0; k < copies.size(); ++k) {
    stale += copies.pressure[k] != pressure_of(copies.id[k]);
    stale += !same(copies.velocity[k], velocity_of(copies.id[k]));
    touched += copies.density[k] == -1.0;
  }
  EXPECT_GT(sum_over_ranks(static_cast<long long>(copies.size())), 0);
  EXPECT_EQ(sum_over_ranks(stale), 0);
  EXPECT_EQ(sum_over_ranks(touched), 0);
  // A name that is no field is refused on every rank before anything is sent.
  const std::array<std::string_view, 1> unknown{"presure"};
  EXPECT_THROW(halo.refresh(run.particles, unknown, MPI_COMM_WORLD), std::invalid_argument);
}

}  // namespace
}  // namespace isph

// MPI around GoogleTest; the ranks other than 0 print nothing, and the exit status is the worst rank's.
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (isph::rank_of() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  int worst = 0;
  MPI_Allreduce(&failed, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
