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
#include "ranks.hpp"

namespace isph {
namespace {

using test::rank_of;
using test::ranks_of;
using test::box;
using test::Dimensions;
using test::sum_over_ranks;

// The cloud: uniform random points, or a lattice (many equal coordinates for RCB's cuts, and many pairs at
// exactly the radius, which the halo's strict rule leaves out on both sides of the comparison).
enum class Cloud { random, lattice };
template <int D>
constexpr double spacing = D == 2 ? 1.0 / 39 : 1.0 / 16;  // 78 x 39 = 3,042 and 16 x 24 x 12 = 4,608 points
// The halo's radius, about a quintic kernel's support: three spacings (exactly, on the lattice).
template <int D>
double support(Cloud kind) {
  return kind == Cloud::lattice ? 3.0 * spacing<D> : (D == 2 ? 0.08 : 0.2);
}

// The same cloud on every rank: position of particle id.
template <int D>
std::vector<Vec<D>> cloud(const Domain<D>& domain, Cloud kind) {
  std::vector<Vec<D>> points;
  if (kind == Cloud::random) {
    std::mt19937 random(26);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    points.resize(D == 2 ? 3000 : 4000);
    for (auto& p : points) p = make_vec<D>([&](int k) { return unit(random) * domain.length(k); });
    return points;
  }
  const auto n = make_vec<D>([&](int k) { return std::round(domain.length(k) / spacing<D>); });
  std::array<int, 3> i{};
  for (i[2] = 0; i[2] < (D == 3 ? n[D - 1] : 1); ++i[2])
    for (i[1] = 0; i[1] < n[1]; ++i[1])
      for (i[0] = 0; i[0] < n[0]; ++i[0])
        points.push_back(make_vec<D>([&](int k) { return (i[k] + 0.5) * spacing<D>; }));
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
  Cloud kind;
  std::vector<Vec<D>> points;
  ParticleSet<D> particles;
  std::vector<int> owner;
  double planned_imbalance = 0.0;
  std::int32_t size() const { return static_cast<std::int32_t>(points.size()); }  // N, over all ranks

  Distributed(Cloud kind_, PartitionMethod method = PartitionMethod::rcb)
      : kind(kind_), points(cloud(domain, kind)), particles(initial_share(points)) {
    Partitioner<D> partitioner(MPI_COMM_WORLD, method);
    partitioner.assign(particles.position, owner);
    planned_imbalance = imbalance(owner, MPI_COMM_WORLD);
    MigrationBuffers<D> buffers;
    migrate(particles, owner, buffers, MPI_COMM_WORLD);
  }
  // This rank's halo within the kernel support of the cloud, its copies appended to `particles`
  // (collective).
  Halo<D> halo() {
    Halo<D> h;
    h.build(particles, domain, support<D>(kind), MPI_COMM_WORLD);
    return h;
  }
};

// The copies of a halo built on `particles`: the particles after this rank's own.
template <int D>
ParticleSet<D> copies_of(const ParticleSet<D>& particles, const Halo<D>& halo) {
  ParticleSet<D> copies;
  const auto own = static_cast<std::ptrdiff_t>(halo.owned());
  for_each_field_pair(particles, copies,
                      [&](std::string_view, const auto& from, auto& to) { to.assign(from.begin() + own, from.end()); });
  return copies;
}

const char* name_of(Cloud kind) { return kind == Cloud::random ? "random" : "lattice"; }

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

// The volume of the box.
template <int D>
double box_volume(const Domain<D>& domain) {
  double v = 1.0;
  for (int k = 0; k < D; ++k) v *= domain.length(k);
  return v;
}
// The volume in which the bounding boxes of two ranks' particles overlap, summed over the pairs of ranks.
template <int D>
double overlap_of_boxes(const std::vector<Vec<D>>& positions) {
  std::array<double, 2 * D> box;
  for (int k = 0; k < D; ++k) {
    box[k] = 1e300;
    box[D + k] = -1e300;
    for (const Vec<D>& p : positions)
      box[k] = std::min(box[k], p[k]), box[D + k] = std::max(box[D + k], p[k]);
  }
  std::vector<double> boxes(2 * D * ranks_of());
  MPI_Allgather(box.data(), 2 * D, MPI_DOUBLE, boxes.data(), 2 * D, MPI_DOUBLE, MPI_COMM_WORLD);
  double overlap = 0.0;
  for (int a = 0; a < ranks_of(); ++a)
    for (int b = a + 1; b < ranks_of(); ++b) {
      double v = 1.0;
      for (int k = 0; k < D; ++k)
        v *= std::max(0.0, std::min(boxes[2 * D * a + D + k], boxes[2 * D * b + D + k]) -
                               std::max(boxes[2 * D * a + k], boxes[2 * D * b + k]));
      overlap += v;
    }
  return overlap;
}

template <class T>
class Distribution : public ::testing::Test {};
TYPED_TEST_SUITE(Distribution, Dimensions);

TYPED_TEST(Distribution, PartsAreBalancedAndHoldEveryParticle) {
  constexpr int D = TypeParam::value;
  for (const Cloud kind : {Cloud::random, Cloud::lattice})
    for (const auto& method : partition_method_names) {
      SCOPED_TRACE(name_of(kind));
      SCOPED_TRACE(method.name);
      Distributed<D> run(kind, method.value);
      long long outside = 0;  // owners that are no rank
      for (const int r : run.owner) outside += r < 0 || r >= ranks_of();
      EXPECT_EQ(sum_over_ranks(outside), 0);
      EXPECT_LT(run.planned_imbalance, 0.03);  // the parts as planned
      const double held = imbalance(run.particles.size(), MPI_COMM_WORLD);
      EXPECT_DOUBLE_EQ(held, run.planned_imbalance);  // and as held after the migration
      EXPECT_EQ(sum_over_ranks(static_cast<long long>(run.particles.size())), run.size());
      // The parts are compact: RCB's are boxes, whose bounding boxes overlap in no volume; the Hilbert
      // curve's runs are not boxes (their boxes overlap by 8-49 % of the volume here), but unlike particles
      // dealt out at random (about the whole volume for each pair of ranks) they overlap in well under the
      // volume.
      const double overlap = overlap_of_boxes(run.particles.position), volume = box_volume(run.domain);
      EXPECT_LT(overlap, (method.value == PartitionMethod::rcb ? 1e-9 : 0.75) * volume);
    }
}

TYPED_TEST(Distribution, MigrationLosesAndDuplicatesNothing) {
  constexpr int D = TypeParam::value;
  for (const Cloud kind : {Cloud::random, Cloud::lattice}) {
    SCOPED_TRACE(name_of(kind));
    Distributed<D> run(kind);
    // All ids on rank 0 are 0..N-1, each once.
    const Everything<D> all(run.particles);
    if (rank_of() == 0) {
      std::vector<std::int32_t> ids = all.id, expected(run.size());
      std::sort(ids.begin(), ids.end());
      std::iota(expected.begin(), expected.end(), 0);
      EXPECT_EQ(ids, expected);
    }
    // Each particle holds the fields of its id and sits on the rank the partition chose for it.
    EXPECT_EQ(sum_over_ranks(wrong_fields(run.particles, run.points)), 0);
    std::vector<int> owner_of(run.size(), -1), owner_by_id(run.size(), -1);  // the partition's, by id
    const ParticleSet<D> start = initial_share(run.points);
    for (std::size_t i = 0; i < start.size(); ++i) owner_of[start.id[i]] = run.owner[i];
    MPI_Allreduce(owner_of.data(), owner_by_id.data(), run.size(), MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    long long elsewhere = 0;
    for (const std::int32_t id : run.particles.id) elsewhere += owner_by_id[id] != rank_of();
    EXPECT_EQ(sum_over_ranks(elsewhere), 0);
  }
}

TYPED_TEST(Distribution, HaloIsExactlyTheParticlesWithinTheRadius) {
  constexpr int D = TypeParam::value;
  for (const Cloud kind : {Cloud::random, Cloud::lattice}) {
    SCOPED_TRACE(name_of(kind));
    Distributed<D> run(kind);
    const Everything<D> all(run.particles);
    const ParticleSet<D> own = run.particles;
    Halo<D> halo = run.halo();
    EXPECT_EQ(halo.owned(), own.size());
    EXPECT_EQ(run.particles.size(), own.size() + halo.size());
    EXPECT_EQ(sum_over_ranks(wrong_fields(run.particles, run.points)), 0);  // own particles untouched
    // The brute force: every particle of another rank within the radius of one of this rank's, by separation;
    // those found through a periodic side alone counted apart.
    const double r2 = support<D>(run.kind) * support<D>(run.kind);
    std::vector<std::int32_t> expected;
    long long across = 0;
    for (std::size_t j = 0; j < all.id.size(); ++j) {
      if (all.rank[j] == rank_of()) continue;
      bool within = false, direct = false;
      for (const Vec<D>& x : own.position) {
        within = within || norm2(run.domain.separation(all.position[j], x)) < r2;
        direct = direct || norm2(all.position[j] - x) < r2;
      }
      if (within) expected.push_back(all.id[j]);
      across += within && !direct;
    }
    ParticleSet<D> copies = copies_of(run.particles, halo);
    std::vector<std::int32_t> found = copies.id;
    std::sort(expected.begin(), expected.end());
    std::sort(found.begin(), found.end());
    std::vector<std::int32_t> differ;
    std::set_symmetric_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                                  std::back_inserter(differ));
    EXPECT_EQ(sum_over_ranks(static_cast<long long>(differ.size())), 0);
    EXPECT_EQ(sum_over_ranks(static_cast<long long>(found.size())), sum_over_ranks(expected.size()));
    EXPECT_GT(sum_over_ranks(across), 0);  // the periodic side was crossed
    // Every copy carries its particle's fields and sits in its owner's group.
    EXPECT_EQ(sum_over_ranks(wrong_fields(copies, run.points)), 0);
    std::vector<int> owner_by_id(run.size());
    for (std::size_t j = 0; j < all.id.size(); ++j) owner_by_id[all.id[j]] = all.rank[j];
    long long misplaced = 0;
    for (int r = 0; r < ranks_of(); ++r)
      for (int k = halo.plan().recv_offset[r]; k < halo.plan().recv_offset[r] + halo.plan().recv_count[r];
           ++k)
        misplaced += owner_by_id[copies.id[k]] != r;
    EXPECT_EQ(sum_over_ranks(misplaced), 0);
    // Dropped, the copies go and this rank's own particles are as before.
    halo.drop(run.particles);
    EXPECT_EQ(run.particles.id, own.id);
    EXPECT_EQ(sum_over_ranks(wrong_fields(run.particles, run.points)), 0);
  }
}

TYPED_TEST(Distribution, HaloRefreshCarriesChangedFields) {
  constexpr int D = TypeParam::value;
  for (const Cloud kind : {Cloud::random, Cloud::lattice}) {
    SCOPED_TRACE(name_of(kind));
    Distributed<D> run(kind);
    Halo<D> halo = run.halo();
    // The owners change pressure and velocity, and density, which is not refreshed.
    auto pressure_of = [](std::int32_t id) { return -2.0 * id; };
    auto velocity_of = [](std::int32_t id) { return filled<D>(0.5 * id); };
    for (std::size_t i = 0; i < halo.owned(); ++i) {
      run.particles.pressure[i] = pressure_of(run.particles.id[i]);
      run.particles.velocity[i] = velocity_of(run.particles.id[i]);
      run.particles.density[i] = -1.0;
    }
    const std::array<std::string_view, 2> fields{"pressure", "velocity"};
    halo.refresh(run.particles, fields, MPI_COMM_WORLD);
    const ParticleSet<D> copies = copies_of(run.particles, halo);
    long long stale = 0, touched = 0;
    for (std::size_t k = 0; k < copies.size(); ++k) {
      stale += copies.pressure[k] != pressure_of(copies.id[k]);
      stale += !same(copies.velocity[k], velocity_of(copies.id[k]));
      touched += copies.density[k] == -1.0;
    }
    EXPECT_GT(sum_over_ranks(static_cast<long long>(copies.size())), 0);
    EXPECT_EQ(sum_over_ranks(stale), 0);
    EXPECT_EQ(sum_over_ranks(touched), 0);
    // A field kept beside the particle set, one entry per own particle, gets the copies' entries after them.
    std::vector<std::int64_t> twice_id(halo.owned());
    for (std::size_t i = 0; i < halo.owned(); ++i) twice_id[i] = 2 * std::int64_t{run.particles.id[i]};
    halo.refresh(twice_id, MPI_COMM_WORLD);
    long long wrong = twice_id.size() != run.particles.size();
    for (std::size_t i = 0; i < twice_id.size() && !wrong; ++i) wrong += twice_id[i] != 2 * run.particles.id[i];
    EXPECT_EQ(sum_over_ranks(wrong), 0);
    // A name that is no field is refused on every rank before anything is sent.
    const std::array<std::string_view, 1> unknown{"presure"};
    EXPECT_THROW(halo.refresh(run.particles, unknown, MPI_COMM_WORLD), std::invalid_argument);
  }
}

}  // namespace
}  // namespace isph

int main(int argc, char** argv) { return isph::test::run_tests_on_ranks(argc, argv); }
