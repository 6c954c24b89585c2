#pragma once
// What the multi-rank tests share: this rank and their count on MPI_COMM_WORLD, a sum over the ranks (every
// check is reduced, so that rank 0, the only one that prints, sees every rank's failures), the box their
// clouds fill, the dimensions they are typed on, and the main around GoogleTest.
#include <gtest/gtest.h>
#include <mpi.h>

#include <type_traits>

#include "isph/model/boundary.hpp"

namespace isph::test {

inline int rank_of() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int ranks_of() {
  int n = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
inline long long sum_over_ranks(long long v) {
  long long s = 0;
  MPI_Allreduce(&v, &s, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return s;
}
inline double max_over_ranks(double v) {
  double m = 0.0;
  MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}

// The box and its one periodic axis: 2D 2 x 1, periodic in x; 3D 1 x 1.5 x 0.75, periodic in y; still walls
// elsewhere. Along the periodic (and longest) axis RCB cuts first, so the parts at its two ends meet across
// the periodic side.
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

using Dimensions = ::testing::Types<std::integral_constant<int, 2>, std::integral_constant<int, 3>>;

// MPI around GoogleTest; the ranks other than 0 print nothing, and the exit status is the worst rank's.
inline int run_tests_on_ranks(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (rank_of() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  int worst = 0;
  MPI_Allreduce(&failed, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}

}  // namespace isph::test
