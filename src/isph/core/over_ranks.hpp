#pragma once
// Sums and extrema of a value over the ranks of a distributed run, each rank giving its own particles' part
// (docs/decisions.md, "Particles over MPI ranks"). A run on one process has no such object: the functions
// below then return the value itself, so that its arithmetic is unchanged bit for bit.
#include <span>

namespace isph {

__extension__ typedef __int128 Int128;  // GCC's and clang's 128-bit integer (core/reproducible_sum.hpp)

class OverRanks {
 public:
  virtual ~OverRanks() = default;
  virtual double sum(double local) const = 0;
  virtual double max(double local) const = 0;
  virtual double min(double local) const = 0;
  // Each entry the largest over the ranks; each integer summed over the ranks (exact, so the same bits
  // whatever the order: core/reproducible_sum.hpp).
  virtual void max_in_place(std::span<double> values) const = 0;
  virtual void sum_in_place(std::span<Int128> values) const = 0;
};

inline double sum_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->sum(local) : local; }
inline double max_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->max(local) : local; }
inline double min_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->min(local) : local; }

}  // namespace isph
