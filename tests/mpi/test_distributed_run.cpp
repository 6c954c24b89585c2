// Whole steps of a fluid, with or without bodies, on the ranks it is started on (CTest: mpiexec -np 2 and
// -np 3): the same case stepped by this process alone (the one-process Simulation, on every rank) and by all
// ranks together (one Simulation per rank with its MpiExchange: migration, halo, the pressure rows on every
// rank, the bodies' sums over the ranks). After the steps each particle's position, velocity and pressure,
// found by id, the bodies' states and the step records must be the one-process run's to the effect of the
// pressure tolerance; every particle is some rank's, once; every rank holds the same body states bit for
// bit, and each body's particles are spread over more than one rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/distribution/mpi_exchange.hpp"
#include "isph/stepping/simulation.hpp"
#include "ranks.hpp"

namespace isph {
namespace {

using test::max_over_ranks;
using test::rank_of;
using test::ranks_of;

struct Flow {
  const char* name;  // cases/<name>.toml
  std::vector<std::string> overrides;
  int steps;
};

template <int D>
Model<D> model_of(const Flow& flow, std::vector<std::string> more = {}) {
  std::vector<std::string> overrides = flow.overrides;
  overrides.push_back("output.checkpoints=false");
  overrides.insert(overrides.end(), more.begin(), more.end());
  return read_case_file<D>(std::string(ISPH_SOURCE_DIR) + "/cases/" + flow.name + ".toml", overrides);
}

// How far one run is from another after the same steps, each particle found by id: the largest distance
// (in dx), velocity difference (of the reference's largest speed) and pressure difference (of its largest
// |p|), over the particles `run` steps; of the bodies, the distance of their centres (in dx) and the
// difference of their velocities U + omega x r at the distance r of a particle from the centre (of the
// reference's largest speed); and of the last step records, the time and the kinetic energy.
struct Departure {
  double position = 0.0, velocity = 0.0, pressure = 0.0, body_position = 0.0, body_velocity = 0.0, time = 0.0,
         kinetic_energy = 0.0;
};

// The farthest of body b's particles from its centre, in the reference run.
template <int D>
double max_body_radius(const Simulation<D>& reference, std::size_t b) {
  const RigidBody<D>& body = reference.bodies()[b];
  double r = 0.0;
  for (const auto j : body.members)
    r = std::max(r, norm(reference.model().domain.separation(reference.particles().position[j], body.state.centre)));
  return r;
}

inline double norm_of(double omega) { return std::abs(omega); }
inline double norm_of(Vec3 omega) { return norm(omega); }

template <int D>
Departure departure(const Simulation<D>& run, const StepRecord<D>& run_record, const Simulation<D>& reference,
                    const StepRecord<D>& reference_record) {
  const ParticleSet<D>& ref = reference.particles();
  std::vector<std::size_t> index_of(ref.size());
  double u_max = 0.0, p_max = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    index_of[ref.id[i]] = i;
    u_max = std::max(u_max, norm(ref.velocity[i]));
    p_max = std::max(p_max, std::abs(ref.pressure[i]));
  }
  const ParticleSet<D>& mine = run.particles();
  const Domain<D>& domain = reference.model().domain;
  Departure d;
  for (std::size_t i = 0; i < run.own(); ++i) {
    const std::size_t j = index_of[mine.id[i]];
    d.position = std::max(d.position, norm(domain.separation(mine.position[i], ref.position[j])));
    d.velocity = std::max(d.velocity, norm(mine.velocity[i] - ref.velocity[j]));
    d.pressure = std::max(d.pressure, std::abs(mine.pressure[i] - ref.pressure[j]));
  }
  for (std::size_t b = 0; b < run.bodies().size(); ++b) {
    const BodyState<D>& s = run.bodies()[b].state;
    const BodyState<D>& r = reference.bodies()[b].state;
    const double reach = max_body_radius(reference, b);
    d.body_position = std::max(d.body_position, norm(domain.separation(s.centre, r.centre)));
    d.body_velocity = std::max(d.body_velocity, norm(s.velocity - r.velocity) + reach * norm_of(s.omega - r.omega));
  }
  d.body_position /= reference.model().dx();
  d.body_velocity /= u_max;
  d.position = max_over_ranks(d.position) / reference.model().dx();
  d.velocity = max_over_ranks(d.velocity) / u_max;
  d.pressure = max_over_ranks(d.pressure) / p_max;
  d.time = std::abs(run_record.t / reference_record.t - 1.0);
  d.kinetic_energy = std::abs(run_record.kinetic_energy / reference_record.kinetic_energy - 1.0);
  return d;
}

std::string text(const Departure& d) {
  char line[200];
  std::snprintf(line, sizeof line,
                "position %.1e dx, velocity %.1e, pressure %.1e, bodies %.1e dx and %.1e, time %.1e, kinetic "
                "energy %.1e",
                d.position, d.velocity, d.pressure, d.body_position, d.body_velocity, d.time, d.kinetic_energy);
  return line;
}

// The flow stepped by this process alone and by all ranks together; the distributed run must hold every
// particle once and depart from the one-process run by no more than the pressure tolerance allows. Its solve
// (another preconditioner, another partition) stops anywhere below the relative residual 1e-8 of
// numerics.ppe_tolerance, so its pressure may differ by about that much a step: the bounds are 1e-5 of the
// largest |p| and dx, 1e-6 of the largest speed, 1e-8 in time and kinetic energy, ten times what 2 and 3
// ranks gave at the most (Taylor-Green: 2e-7, 1e-6 dx, 1e-7, 2e-10, 4e-10). Where a rounding-level change
// decides something discrete the bound is ten times the departure of a one-process run solved to 1e-10
// from the one solved to 1e-8 instead: on couette_3d's lattice, translated as a whole, pairs stay at the
// kernel support's edge, where the shifting term does not vanish, and a last-bit change of a position takes
// one in or out of a row (1.3e-4 dx at step 4 by either change, 1e-3 dx by step 10; its pressure, 1e-3 of
// the speed squared, is noise).
template <int D>
void expect_rank_independent(const Flow& flow) {
  const Model<D> model = model_of<D>(flow);
  Simulation<D> one(model),
      finer(model_of<D>(flow, {"numerics.ppe_tolerance=1e-10", "numerics.viscous_tolerance=1e-10"}));
  Simulation<D> part(model, std::make_unique<MpiExchange<D>>(MPI_COMM_WORLD, model.domain));
  StepRecord<D> one_record, finer_record, part_record;
  for (int s = 0; s < flow.steps; ++s) {
    one_record = one.advance();
    finer_record = finer.advance();
    part_record = part.advance();
  }
  // Every particle is one rank's, once.
  std::vector<int> held(one.particles().size(), 0);
  for (std::size_t i = 0; i < part.own(); ++i) ++held[part.particles().id[i]];
  MPI_Allreduce(MPI_IN_PLACE, held.data(), static_cast<int>(held.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(std::count(held.begin(), held.end(), 1), static_cast<std::ptrdiff_t>(held.size()));
  const auto [least, most] = part.ranks()->owned_range();
  EXPECT_GT(least, 0u);
  // A body's particles on more than one rank (its sums are then sums over the ranks), and every rank's
  // body states the same bits as rank 0's.
  long long spread = 0;
  for (const auto& body : part.bodies()) {
    const long long holders = test::sum_over_ranks(body.members.empty() ? 0 : 1);
    if (rank_of() == 0) std::printf("  body on %lld ranks\n", holders);
    spread += holders > 1 ? 1 : 0;
    BodyState<D> lead = body.state;
    MPI_Bcast(&lead, sizeof lead, MPI_BYTE, 0, MPI_COMM_WORLD);
    const int differs = std::memcmp(&lead, &body.state, sizeof lead) != 0 ? 1 : 0;
    EXPECT_EQ(test::sum_over_ranks(differs), 0) << "the ranks' body states differ";
  }
  if (!part.bodies().empty()) {
    EXPECT_GT(spread, 0) << "no body on more than one rank";
  }

  const Departure ranks = departure(part, part_record, one, one_record);
  const Departure tolerance = departure(finer, finer_record, one, one_record);
  if (rank_of() == 0)
    std::printf("[ %s, %d steps, %d ranks (own particles %zu-%zu) ]\n  ranks from one process: %s\n"
                "  1e-10 from 1e-8 on one process: %s\n",
                flow.name, flow.steps, ranks_of(), least, most, text(ranks).c_str(), text(tolerance).c_str());
  auto bound = [](double fixed, double effect) { return std::max(fixed, 10.0 * effect); };
  EXPECT_LE(ranks.position, bound(1e-5, tolerance.position));
  EXPECT_LE(ranks.velocity, bound(1e-6, tolerance.velocity));
  EXPECT_LE(ranks.pressure, bound(1e-5, tolerance.pressure));
  EXPECT_LE(ranks.body_position, bound(1e-5, tolerance.body_position));
  EXPECT_LE(ranks.body_velocity, bound(1e-6, tolerance.body_velocity));
  EXPECT_LE(ranks.time, bound(1e-8, tolerance.time));
  EXPECT_LE(ranks.kinetic_energy, bound(1e-8, tolerance.kinetic_energy));
}

// What a step computes before its first linear solve is the same bits on any partition (the particles'
// neighbours in an order of their ids, the bodies' sums reproducible): after one step of a distributed run
// on this rank alone and on all ranks, each particle's row of the pressure equation, found by id, has the same
// diagonal, the same off-diagonal values and the same right-hand side -div u* / dt (u* with the viscous
// term, the body force, the colour's blending and the rigid projection in it), bit for bit.
template <int D>
void expect_the_same_bits_on_any_partition(const Flow& flow) {
  const Model<D> model = model_of<D>(flow);
  Simulation<D> alone(model, std::make_unique<MpiExchange<D>>(MPI_COMM_SELF, model.domain));
  Simulation<D> part(model, std::make_unique<MpiExchange<D>>(MPI_COMM_WORLD, model.domain));
  alone.advance();
  part.advance();
  auto rows_by_id = [](const Simulation<D>& s) {
    std::map<std::int32_t, std::vector<double>> rows;
    const CsrMatrix& A = s.pressure_system().matrix();
    const CsrMatrix& halo = s.pressure_system().halo_block();
    auto values = [](const CsrMatrix& block, std::size_t i, int skip) {
      return std::vector<double>(block.value.begin() + block.row_start[i] + skip,
                                 block.value.begin() + block.row_start[i + 1]);
    };
    for (std::size_t i = 0; i < s.own(); ++i) {
      std::vector<double> row = {s.pressure_source()[static_cast<Eigen::Index>(i)], A.value[A.row_start[i]]};
      std::vector<double> others = values(A, i, 1), to_copies = values(halo, i, 0);  // the diagonal apart
      others.insert(others.end(), to_copies.begin(), to_copies.end());
      std::sort(others.begin(), others.end());
      row.insert(row.end(), others.begin(), others.end());
      rows[s.particles().id[i]] = row;
    }
    return rows;
  };
  const auto reference = rows_by_id(alone), mine = rows_by_id(part);
  long long differing = 0;
  for (const auto& [id, row] : mine) differing += reference.at(id) == row ? 0 : 1;
  differing = test::sum_over_ranks(differing);
  if (rank_of() == 0)
    std::printf("[ %s, %d ranks ] rows of the first step's pressure equation not bit for bit: %lld\n", flow.name,
                ranks_of(), differing);
  EXPECT_EQ(differing, 0);
}

TEST(DistributedRun, TheFirstStepIsTheSameBitsOnAnyPartition) {
  expect_the_same_bits_on_any_partition<2>({"verification/taylor_green", {"numerics.resolution=24"}, 1});
  expect_the_same_bits_on_any_partition<2>({"paper/C100",
                                            {"numerics.resolution=8", "domain.width=4", "domain.height=6",
                                             "bodies.0.diameter=2.2", "bodies.0.center=[2.0, 3.2]"},
                                            1});
  expect_the_same_bits_on_any_partition<3>({"verification/couette_3d", {"numerics.resolution=16"}, 1});
  expect_the_same_bits_on_any_partition<3>({"examples/two_spheres_drafting",
                                            {"numerics.resolution=4", "domain.width=3.5", "domain.height=5",
                                             "domain.depth=3", "bodies.0.center=[1.0, 2.5, 1.5]",
                                             "bodies.1.center=[2.2, 3.3, 1.5]"},
                                            1});
}

TEST(DistributedRun, TaylorGreenIn2dPeriodicWithShifting) {
  // Regrouped every 5 steps (migration and reordering), as a run does every reorder_interval steps.
  expect_rank_independent<2>({"verification/taylor_green", {"numerics.resolution=24", "numerics.reorder_interval=5"}, 20});
}

TEST(DistributedRun, TaylorGreenWithTheIncrementalProjection) {
  expect_rank_independent<2>({"verification/taylor_green",
                              {"numerics.resolution=24", "numerics.reorder_interval=5",
                               "numerics.projection=\"incremental\""},
                              20});
}

TEST(DistributedRun, PoiseuilleIn2dBetweenWallsWithTheNestedViscousForm) {
  expect_rank_independent<2>({"verification/poiseuille", {"numerics.resolution=16", "numerics.viscous_operator=\"nested\""}, 20});
}

TEST(DistributedRun, CouetteIn3dBetweenMovingWalls) {
  expect_rank_independent<3>({"verification/couette_3d", {"numerics.resolution=16"}, 10});
}

TEST(DistributedRun, BeltramiIn3dTriplyPeriodic) {
  expect_rank_independent<3>({"verification/beltrami", {"numerics.resolution=12", "numerics.reorder_interval=3"}, 10});
}

// The paper's disk (C100: M = 100, WHM, the nested viscous form), in a box of 4 x 6 and 2.2 across so that
// the parts of 2 and 3 ranks (cut along y near 3, or near 2 and 4) cut through it as it settles from rest.
TEST(DistributedRun, SettlingDiskIn2dAcrossTheParts) {
  expect_rank_independent<2>({"paper/C100",
                              {"numerics.resolution=8", "numerics.reorder_interval=5",
                               "domain.width=4", "domain.height=6", "bodies.0.diameter=2.2",
                               "bodies.0.center=[2.0, 3.2]"},
                              30});
}

// Two spheres side by side, 0.44 apart (1.8 dx, in the spring-dashpot contact's range), one across the
// cut of 2 ranks (y near 2.5), the other across a cut of 3 (near 3.3): contact and the bodies' sums over the
// ranks.
TEST(DistributedRun, TwoSpheresIn3dInContactRange) {
  expect_rank_independent<3>({"examples/two_spheres_drafting",
                              {"numerics.resolution=4", "numerics.reorder_interval=5", "domain.width=3.5",
                               "domain.height=5", "domain.depth=3", "bodies.0.center=[1.0, 2.5, 1.5]",
                               "bodies.1.center=[2.2, 3.3, 1.5]"},
                              10});
}

// C300 (M = 300, the implicit viscous step with the stiff-block preconditioner) in C100's small box: the
// viscous solve over the ranks, each rank's stiff block its own rows of the disk.
TEST(DistributedRun, SettlingDiskWithTheImplicitViscousStep) {
  expect_rank_independent<2>({"paper/C300",
                              {"numerics.resolution=8", "numerics.reorder_interval=5",
                               "domain.width=4", "domain.height=6", "bodies.0.diameter=2.2",
                               "bodies.0.center=[2.0, 3.2]"},
                              30});
}

// The two spheres of TwoSpheresIn3dInContactRange with the implicit viscous step and the Jacobi
// preconditioner.
TEST(DistributedRun, TwoSpheresIn3dWithTheImplicitViscousStep) {
  expect_rank_independent<3>({"examples/two_spheres_drafting",
                              {"numerics.resolution=4", "numerics.reorder_interval=5", "domain.width=3.5",
                               "domain.height=5", "domain.depth=3", "bodies.0.center=[1.0, 2.5, 1.5]",
                               "bodies.1.center=[2.2, 3.3, 1.5]", "numerics.viscous_step=\"implicit\"",
                               "numerics.viscous_preconditioner=\"jacobi\""},
                              10});
}

// C300's disk with the implicit step preconditioned by one BoomerAMG V-cycle over all ranks' rows.
TEST(DistributedRun, SettlingDiskWithTheImplicitStepsAmgOverTheRanks) {
  expect_rank_independent<2>({"paper/C300",
                              {"numerics.resolution=8", "numerics.reorder_interval=5", "domain.width=4",
                               "domain.height=6", "bodies.0.diameter=2.2", "bodies.0.center=[2.0, 3.2]",
                               "numerics.viscous_preconditioner=\"amg\""},
                              30});
}

}  // namespace
}  // namespace isph

int main(int argc, char** argv) { return isph::test::run_tests_on_ranks(argc, argv); }
