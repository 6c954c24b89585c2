#pragma once
// Sums and extrema of a value over the ranks of a distributed run, each rank giving its own particles' part
// (docs/decisions.md, "Particles over MPI ranks"). A run on one process has no such object: the functions
// below then return the value itself, so that its arithmetic is unchanged bit for bit.
namespace isph {

class OverRanks {
 public:
  virtual ~OverRanks() = default;
  virtual double sum(double local) const = 0;
  virtual double max(double local) const = 0;
  virtual double min(double local) const = 0;
};

inline double sum_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->sum(local) : local; }
inline double max_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->max(local) : local; }
inline double min_over_ranks(const OverRanks* ranks, double local) { return ranks ? ranks->min(local) : local; }

}  // namespace isph
