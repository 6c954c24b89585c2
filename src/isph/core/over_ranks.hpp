#pragma once
// Sums and extrema of a value over the ranks of a distributed run, each rank giving its own particles' part
// (docs/decisions.md, "Particles over MPI ranks"). A run on one process has no such object: the functions
// below then return the value itself, so that its arithmetic is unchanged bit for bit.
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

namespace isph {

class OverRanks {
 public:
  virtual ~OverRanks() = default;
  virtual double sum(double local) const = 0;
  virtual double max(double local) const = 0;
  virtual double min(double local) const = 0;
  // Each entry summed over the ranks, the same bits on every rank: the ranks' values gathered and added in
  // rank order (a reduction may combine them in another order on each rank).
  virtual void sum_in_rank_order(std::span<double> values) const = 0;
};

inline double sum_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->sum(local) : local; }
inline double max_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->max(local) : local; }
inline double min_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->min(local) : local; }

// Partial sums of values made of doubles alone (a body's sums over its particles: doubles, Vec<D>, Mat<D>),
// each summed over the ranks in rank order, in place.
template <class Sums>
void sum_in_rank_order(const OverRanks* ranks, std::vector<Sums>& partials) {
  static_assert(std::is_trivially_copyable_v<Sums> && sizeof(Sums) % sizeof(double) == 0);
  if (!ranks || partials.empty()) return;
  std::vector<double> values(partials.size() * (sizeof(Sums) / sizeof(double)));
  std::memcpy(values.data(), partials.data(), values.size() * sizeof(double));
  ranks->sum_in_rank_order(values);
  std::memcpy(static_cast<void*>(partials.data()), values.data(),
              values.size() * sizeof(double));  // trivially copyable
}

}  // namespace isph
