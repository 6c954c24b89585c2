// How large a run will be, and whether it fits (run_size.hpp).
#include "isph/stepping/run_size.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "isph/core/errors.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/particles/layout.hpp"

namespace isph {

namespace {

// Peak resident memory of C100 runs at d/dx = 12 to 48 (27k to 441k particles), fitted as a fixed part
// per process and a part per particle, each rounded up (docs/decisions.md has the measurements).
constexpr double process_bytes = 20.0 * 1024 * 1024;  // the program, its libraries, MPI
double bytes_per_particle(LinearSolverKind solver) {
  switch (solver) {
    case LinearSolverKind::bicgstab_amg:
      return 1900.0;
    case LinearSolverKind::bicgstab_ilut:
      return 6000.0;  // the incomplete factors
    case LinearSolverKind::bicgstab_jacobi:
      return 2300.0;
  }
  return 6000.0;
}
constexpr double implicit_viscosity_bytes = 250.0;  // per particle, with numerics.viscous_step = "implicit"

// A 3D particle has about four times the neighbours, and so the matrix rows and pairs, of a 2D one, with
// a more compact neighbour list (docs/decisions.md, "Three dimensions"): 6,262 bytes a particle measured in
// a 64k-particle 3D run with bicgstab-amg and checkpoints, against the 1,900 above. Every per-particle
// figure is scaled by it in 3D.
constexpr double bytes_3d_over_2d = 3.3;

// A rank of a distributed run takes more per particle it owns than one process does per particle: the
// halo's copies (each a whole particle), hypre's off-rank block and communication packages. Measured peaks on
// efd9ee0 (docs/performance.md): Taylor-Green at 1000^2, 1.90 GiB on one process, 1.07 GiB a rank on 2
// ranks and 0.55 GiB on 4 (1.13 and 1.16 times the one-process bytes over the ranks); Beltrami at 80^3, 1.90
// GiB and 1.07 GiB on 2 (1.13, its halo 12.5 % of a rank's particles); rounded up. A 3D part much smaller
// than 250,000 particles has a larger halo and takes more.
constexpr double distributed_over_one = 1.2;

// The rows of the pressure matrix: the points within a kernel support of reach r dx, and the diagonal.
template <int D>
double row_entries(double reach) {
  const double ball = D == 2 ? std::numbers::pi * reach * reach : 4.0 / 3.0 * std::numbers::pi * reach * reach * reach;
  return ball + 1.0;
}

constexpr double index_limit = std::numeric_limits<std::int32_t>::max();

// A "Key:   value kB" line of /proc/meminfo, in bytes.
std::optional<double> meminfo(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  std::string name, unit;
  double value = 0.0;
  while (in >> name >> value) {
    std::getline(in, unit);
    if (name == key + ":") return value * 1024.0;
  }
  return std::nullopt;
}

std::optional<double> number_in(const char* path) {
  std::ifstream in(path);
  double value = 0.0;
  if (in >> value) return value;  // "max" (no limit) reads as nothing
  return std::nullopt;
}

}  // namespace

std::string gib(double bytes) {
  const double g = bytes / bytes_per_gib;
  return g < 100.0 ? fmt::format("{:.3g} GiB", g) : fmt::format("{:.0f} GiB", g);
}

// 62,854 as "62,900", 2.59e9 as "2.59 billion".
std::string count_text(double n) {
  if (n >= 1e9) return fmt::format("{:.3g} billion", n / 1e9);
  if (n >= 1e6) return fmt::format("{:.3g} million", n / 1e6);
  const double unit = n >= 1000.0 ? std::pow(10.0, std::floor(std::log10(n)) - 2.0) : 1.0;
  const auto rounded = static_cast<long long>(std::round(n / unit) * unit);
  return rounded >= 1000 ? fmt::format("{},{:03}", rounded / 1000, rounded % 1000)
                         : fmt::format("{}", rounded);
}

template <int D>
RunSize estimate_run_size(const Model<D>& c, int ranks_of_run) {
  RunSize size;
  size.particles = layout_size_estimate(c);
  const double reach = kernel_support(c.numerics.kernel, c.h()) / c.dx();
  size.matrix_entries = size.particles * row_entries<D>(reach);
  double per_particle = bytes_per_particle(c.numerics.ppe_solver);
  if (c.numerics.viscous_step == ViscousStep::backward_euler) per_particle += implicit_viscosity_bytes;
  if constexpr (D == 3) per_particle *= bytes_3d_over_2d;
  if (ranks_of_run > 1) {  // one rank's share, the particles dealt out evenly
    size.ranks = ranks_of_run;
    size.bytes = process_bytes + distributed_over_one * size.particles * per_particle / ranks_of_run;
    return size;
  }
  size.bytes = process_bytes + size.particles * per_particle;
  return size;
}

std::optional<double> available_memory() {
  std::optional<double> free = meminfo("MemAvailable");
  std::optional<double> room;  // what the control group allows beyond what it holds
  if (const auto max = number_in("/sys/fs/cgroup/memory.max")) {
    room = *max - number_in("/sys/fs/cgroup/memory.current").value_or(0.0);
  } else if (const auto limit = number_in("/sys/fs/cgroup/memory/memory.limit_in_bytes")) {
    room = *limit - number_in("/sys/fs/cgroup/memory/memory.usage_in_bytes").value_or(0.0);
  }
  if (free && room) return std::min(*free, std::max(*room, 0.0));
  return free ? free : room;
}

namespace {
// "0.187 GiB of memory", or "0.05 GiB of memory a rank on 4 MPI ranks".
std::string memory_text(const RunSize& size) {
  return fmt::format("{} of memory{}", gib(size.bytes),
                     size.ranks > 1 ? fmt::format(" a rank on {} MPI ranks", size.ranks) : std::string());
}
}  // namespace

std::string describe(const RunSize& size) {
  return fmt::format("about {} particles and {}", count_text(size.particles), memory_text(size));
}

template <int D>
void check_run_size(const Model<D>& c, const RunSize& size, std::optional<double> available) {
  std::string box = fmt::format("{:g} x {:g}", c.domain.width, c.domain.height);
  if constexpr (D == 3) box += fmt::format(" x {:g}", c.domain.depth);
  const std::string the_case = fmt::format("the box {} at d/dx = {:g} makes about {} particles", box,
                                           c.numerics.resolution, count_text(size.particles));
  const double limit =
      c.numerics.memory_limit > 0.0 ? c.numerics.memory_limit * bytes_per_gib : available.value_or(0.0);
  if (limit > 0.0 && size.bytes > limit) {
    const std::string against = c.numerics.memory_limit > 0.0
                                    ? fmt::format("numerics.memory_limit = {:g} GiB", c.numerics.memory_limit)
                                    : fmt::format("the {} this machine has available", gib(limit));
    // The fewest ranks (a power of two) on which a rank would fit in as much memory: on machines of its own.
    int ranks = std::max(size.ranks, 1) * 2;
    while (ranks < (1 << 20) && estimate_run_size(c, ranks).bytes > limit) ranks *= 2;
    throw InputError(fmt::format(
        "{}, which need about {}, more than {} (check domain.width, domain.height and numerics.resolution; "
        "numerics.memory_limit, in GiB, sets the limit); on {} MPI ranks with as much memory each (mpirun -np "
        "{}, the ranks on machines of their own) a rank would need about {}",
        the_case, memory_text(size), against, ranks, ranks, gib(estimate_run_size(c, ranks).bytes)));
  }
  if (size.particles > index_limit || size.matrix_entries > index_limit)
    throw InputError(fmt::format(
        "{} and a pressure matrix of about {} entries, more than isph's 32-bit indices hold (2,147,483,647) "
        "(check domain.width, domain.height and numerics.resolution)",
        the_case, count_text(size.matrix_entries)));
}

template RunSize estimate_run_size(const Model<2>&, int);
template RunSize estimate_run_size(const Model<3>&, int);
template void check_run_size(const Model<2>&, const RunSize&, std::optional<double>);
template void check_run_size(const Model<3>&, const RunSize&, std::optional<double>);

}  // namespace isph
