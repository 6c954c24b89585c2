#pragma once
// The size of a run before its set-up: about how many particles its layout makes and how much memory the
// run takes at its peak (a process's, or a rank's of a distributed run, from peak resident sizes measured
// on this code: docs/decisions.md), against the memory the machine has free. A case that
// would not fit, or that isph's 32-bit indices cannot hold, is refused before anything is allocated.
#include <optional>
#include <string>

#include "isph/model/model.hpp"

namespace isph {

struct RunSize {
  double particles = 0.0;
  double matrix_entries = 0.0;  // of the pressure matrix
  double bytes = 0.0;           // at the peak: the process's, or on ranks one rank's
  int ranks = 1;                // the MPI ranks the particles are spread over (mpirun -np)
};

// On one process, or for one of `ranks` MPI ranks of a distributed run.
template <int D>
RunSize estimate_run_size(const Model<D>& c, int ranks = 1);

// The memory this process could take now: MemAvailable of /proc/meminfo, or less where a control group
// (cgroup v2 memory.max, v1 memory.limit_in_bytes) allows less; nullopt where neither can be read.
std::optional<double> available_memory();

// InputError naming the estimate unless the run fits: its bytes within numerics.memory_limit GiB (0: within
// `available`, what this process may take, and no limit where that is unknown), its particles and matrix
// entries within 32-bit indices. A run too large says on how many MPI ranks, each with as much memory, it
// would fit.
template <int D>
void check_run_size(const Model<D>& c, const RunSize& size, std::optional<double> available);

inline constexpr double bytes_per_gib = 1024.0 * 1024.0 * 1024.0;

// "about 62,200 particles and 0.187 GiB of memory".
std::string describe(const RunSize& size);
// Bytes as "0.187 GiB", "6160 GiB"; a count to three figures, as "62,200" or "2.59 billion".
std::string gib(double bytes);
std::string count_text(double n);

}  // namespace isph
